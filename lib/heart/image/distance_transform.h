#pragma once
// Exact Euclidean distance transforms of voxel masks on anisotropic grids (Felzenszwalb and
// Huttenlocher 2012: one lower envelope of parabolas per grid line and axis, linear in the
// voxels). Written here rather than taken from VTK: vtkImageEuclideanDistance (Saito) is
// O(n^4) on an n^3 grid in the worst case, and shape-based interpolation of an 8 mm stack
// needs four of them per image. Distances are between voxel centres, in metres.
#include <Eigen/Core>

#include <array>
#include <vector>

namespace heart {

// Squared distance from each voxel centre to the nearest centre where mask is set; +inf
// everywhere if the mask is empty.
std::vector<float> squared_distance_to(const std::vector<unsigned char>& mask,
                                       const std::array<int, 3>& size,
                                       const Eigen::Vector3d& spacing);

// phi = d(outside) - d(inside), positive inside the mask: an inside voxel next to an outside
// one has +h, the outside one -h, so the linear interpolant's zero is the face between them
// (where the mask's own boundary is). Clamped to +-limit (and so where a set is empty).
std::vector<float> signed_distance(const std::vector<unsigned char>& mask,
                                   const std::array<int, 3>& size, const Eigen::Vector3d& spacing,
                                   double limit);

}  // namespace heart

namespace heart {

// Local thickness of a mask (Hildebrand and Ruegsegger 1997): at each voxel, the diameter of
// the largest ball inside the mask that covers it, from the balls of radius d(outside) at
// every inside voxel, 2 d - h/2 (h the smallest spacing: d runs to the nearest outside
// centre, half a voxel beyond the boundary). Voxels outside the mask take the least value of
// their face neighbours inside, so that points on the boundary find the wall they bound;
// +inf elsewhere. `distance` is signed_distance's field. Balls are painted up to `cap`
// (larger ones count as cap): only thin parts are wanted, and big balls cost their volume.
std::vector<float> local_thickness(const std::vector<unsigned char>& mask,
                                   const std::vector<float>& distance,
                                   const std::array<int, 3>& size, const Eigen::Vector3d& spacing,
                                   double cap);

}  // namespace heart
