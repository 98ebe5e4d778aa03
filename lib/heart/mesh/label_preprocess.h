#pragma once
// Clean-up of a labelled image before meshing, as real segmentations need it (VTK's image
// filters do the connected components and resampling):
// 1. keep the largest connected component of each label (the rest becomes background), and
//    with --rv-wall, grow an RV free wall out of the background around the RV pool;
// 2. fill holes: background not connected to the image's border becomes myocardium;
// 3. seal leaks: a blood pool may touch the outside only at its valve openings, the two
//    largest patches of pool voxels face-adjacent to the background; smaller patches (a wall
//    thinner than a voxel, common next to the aortic root) are turned into myocardium;
// 4. thicken walls of one voxel (a 2.5 mm RV free wall at 1.5 mm): they grow outward to two,
//    so that the meshed surface can keep them closed; the cavities are not touched.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "heart/image/image.h"
#include "heart/mesh/heart_surfaces.h"

namespace heart {

struct PreprocessReport {
  std::size_t removed_fragment_voxels = 0;  // outside each label's largest component
  std::size_t filled_hole_voxels = 0;
  int sealed_leaks = 0;  // contact patches sealed
  std::size_t sealed_voxels = 0;
  std::size_t thickened_voxels = 0;
  std::size_t rv_wall_voxels = 0;  // background made the synthetic RV free wall  // background made
                                   // myocardium to thicken thin walls
  bool has_lv = false, has_rv = false;
};

// InputError (naming source) if the myocardium label is absent or a pool never touches it.
// rv_wall > 0 (m): synthesise the RV free wall that thick (labels without RV myocardium).
PreprocessReport preprocess_labels(Image& image, const HeartLabels& labels,
                                   const std::string& source, double rv_wall = 0);

// Shape-based resampling to an isotropic grid of `spacing` (same origin and direction): each
// label's signed distance interpolated, the largest wins.
// slice_shift (voxel units, per slice k; empty for none): where slice k's content is to be
// read from, as slice_misalignment finds it.
Image resample_labels(const Image& image, double spacing,
                      const std::vector<Eigen::Vector2d>& slice_shift = {});

// In-plane misalignment of the slices (k) of a stack, as breath-holds leave it: the offset of
// each slice's LV-pool centroid from a quadratic through them all (so a tilted or gently
// curved long axis is kept), in voxel units. Zero where too little pool is seen.
std::vector<Eigen::Vector2d> slice_misalignment(const Image& image, int lv_label);

}  // namespace heart
