#pragma once
// Image files: MetaImage (.mha, .mhd + raw, optionally zlib-compressed) and NIfTI-1/2
// (.nii, .nii.gz) through its sform/qform (RAS in the file, LPS in memory). Geometry is in
// metres in memory; voxel values are returned as stored (displacement fields stay in the
// file's unit: see heart/image/displacement_field.h).
#include <filesystem>

#include "heart/image/image.h"

namespace heart::io {

Image read_image(const std::filesystem::path& path);
// By extension: .mha (compressed) or .nii / .nii.gz.
void write_image(const std::filesystem::path& path, const Image& image);

}  // namespace heart::io
