#pragma once
// Truncated ellipsoids in the parametrisation of Land et al. 2015: apex towards -z, base plane
// z = base_z, x = r_s sin(mu) cos(theta), y = r_s sin(mu) sin(theta), z = r_l cos(mu),
// mu in [-pi, -acos(base_z / r_l)]. Lengths in metres.
#include <Eigen/Core>

#include "heart/mesh/mesh.h"

namespace heart::phantom {

struct TruncatedEllipsoid {
  double r_short = 0, r_long = 0, base_z = 0;
};

// Volume enclosed by the ellipsoid below the base plane (exact, smooth surface).
double enclosed_volume(const TruncatedEllipsoid& e);

// Triangulated surface of the ellipsoid below its base: an apex fan, then rings of
// `circumferential` points on `longitudinal` levels, the last one exactly in the base plane.
// Normals point outward (away from the long axis). Open at the base.
SurfaceMesh ellipsoid_surface(const TruncatedEllipsoid& e, int circumferential, int longitudinal);

// The layers between endo and epi interpolate the radii and the base height linearly, so that
// a base higher on the endocardium than on the epicardium gives a conical base.
struct Shell {
  TruncatedEllipsoid endo, epi;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // translation of the whole shell
};

struct ShellMesh {
  TetMesh mesh;
  std::vector<Triangle> endo, epi, base;  // boundary faces, normals out of the myocardium
};

// Tetrahedral mesh of the wall between endo and epi: `transmural` layers of prisms between
// interpolated ellipsoids, each prism split into three tetrahedra by the lowest-index rule
// (Dompierre et al. 1999), which keeps neighbouring splits conforming. Every layer is then
// split alike, so the tetrahedra lean the same way through the whole wall; `mirrored` splits
// every other layer with the vertex order within the layer reversed (also conforming: any
// vertex order is), which takes the other diagonal of every quadrilateral face, so that the
// tetrahedra lean alternately.
ShellMesh ellipsoid_shell(const Shell& shell, int circumferential, int longitudinal, int transmural,
                          bool mirrored = false);

}  // namespace heart::phantom
