#pragma once
// Tetrahedral meshing of the myocardium of a labelled image with CGAL Mesh_3: the zero level
// set of its lightly smoothed signed distance (a gray-image domain), seeded from the image's
// components, with the label found across each boundary face. Sequential, seeded, no time limits:
// the same image gives the same mesh.
#include <vector>

#include "heart/image/image.h"
#include "heart/mesh/mesh.h"

namespace heart {

struct MeshingCriteria {
  double facet_angle_deg = 25;
  double facet_size = 3e-3;        // m
  double facet_distance = 0.5e-3;  // m
  double cell_radius_edge_ratio = 3;
  double cell_size = 3e-3;  // m
  bool perturb = true, exude = true, lloyd = false, odt = false;
  bool manifold = true;  // refine until the myocardium's boundary is a manifold
  // Facet and cell sizes bounded by the local wall thickness (so thin walls stay closed).
  bool thin_wall_sizing = true;
  // Balls (physical centre, m, and radius) where every size is halved: where an earlier mesh
  // perforated a thin wall.
  struct Ball {
    Eigen::Vector3d centre;
    double radius;
  };
  std::vector<Ball> finer;
  // m, Gaussian standard deviation on the myocardium's signed distance (clipped so that no
  // voxel changes side); negative: automatic, half the largest voxel spacing.
  double smoothing = -1;
};

struct LabelledMesh {
  TetMesh mesh;                         // myocardium only; cell array region (the label)
  std::vector<Triangle> boundary;       // faces of the myocardium, normals outward
  std::vector<int> label_across;        // label on the other side of each face (0 outside)
  std::size_t pinch_tets_removed = 0;   // where two parts touched along an edge only
  std::size_t island_tets_removed = 0;  // in pieces face-disconnected from the largest
};

// The image's direction matrix must be orthonormal (a rotation or reflection); CGAL meshes in
// the grid's frame, the result is mapped to the physical LPS frame.
LabelledMesh mesh_labelled_image(const Image& image, int myocardium_label,
                                 const MeshingCriteria& criteria);

}  // namespace heart
