#pragma once
// Clean-up of a labelled image before meshing, as real segmentations need it (VTK's image
// filters do the connected components and resampling):
// 1. keep the largest connected component of each label (the rest becomes background);
// 2. fill holes: background not connected to the image's border becomes myocardium;
// 3. seal leaks: a blood pool may touch the outside only at its valve openings, the two
//    largest patches of pool voxels face-adjacent to the background; smaller patches (a wall
//    thinner than a voxel, common next to the aortic root) are turned into myocardium.
#include <string>

#include "heart/image/image.h"
#include "heart/mesh/heart_surfaces.h"

namespace heart {

struct PreprocessReport {
  std::size_t removed_fragment_voxels = 0;  // outside each label's largest component
  std::size_t filled_hole_voxels = 0;
  int sealed_leaks = 0;  // contact patches sealed
  std::size_t sealed_voxels = 0;
  bool has_lv = false, has_rv = false;
};

// InputError (naming source) if the myocardium label is absent or a pool never touches it.
PreprocessReport preprocess_labels(Image& image, const HeartLabels& labels,
                                   const std::string& source);

// Nearest-neighbour resampling to an isotropic grid of `spacing` (same origin and direction).
Image resample_labels(const Image& image, double spacing);

}  // namespace heart
