#pragma once
// Displacement fields from image registration, in ITK's convention: a 3-component image on the
// fixed (end-diastolic) image's grid, vectors in the LPS frame and in mm, pulling back:
// a point p of the fixed image maps to p' = p + u(p) in the moving frame. Some tools write
// RAS vectors instead; say so with VectorFrame::RAS.
#include <optional>
#include <string>

#include "heart/image/image.h"
#include "heart/mesh/mesh.h"

namespace heart {

enum class VectorFrame { LPS, RAS };

class DisplacementField {
 public:
  // InputError (naming source) unless the image has 3 components.
  DisplacementField(Image image, VectorFrame frame, std::string source);

  // Trilinear interpolation (exact for affine fields); nullopt outside the grid.
  std::optional<Eigen::Vector3d> at(const Eigen::Vector3d& p) const;
  const std::string& source() const { return source_; }
  const Image& image() const { return image_; }

 private:
  Image image_;  // values in metres, LPS
  std::string source_;
};

// p + u(p) for every column of points; InputError naming the field and the first point
// outside its grid.
Points warp_points(const DisplacementField& field, const Points& points);

}  // namespace heart
