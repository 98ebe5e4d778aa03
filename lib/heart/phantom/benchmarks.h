#pragma once
// Benchmark geometries the project verifies against.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart::phantom {

struct TaggedMesh {
  TetMesh mesh;
  SurfaceMesh surfaces;  // cell tag (1 endocardium, 3 epicardium, 4 base), point mesh_point_id
};

// Land et al. 2015, problems 2 and 3: the truncated ellipsoid (endocardium r_s 7, r_l 17 mm;
// epicardium r_s 10, r_l 20 mm; base plane z = 5 mm). `resolution` N gives N transmural
// layers, 20 N cells around and 10 N from apex to base (60 N^2 (20 N - 1) tetrahedra);
// `layers` > 0 sets the transmural layers apart from the surface resolution (to study the
// element's behaviour through the wall alone); `mirrored` alternates the prisms' split from
// layer to layer (ellipsoid_shell).
// The cell array `fibre` is problem 3's: with the cell centre at (t, u, v) of the ellipsoidal
// coordinates x = r_s(t) sin u cos v, y = r_s(t) sin u sin v, z = r_l(t) cos u (r_s = 7 + 3t,
// r_l = 17 + 3t mm, t = 0 endocardium, 1 epicardium), f = cos(a) c + sin(a) m with
// c = z x r / |z x r| circumferential, m the meridian tangent towards the base and the helix
// angle a = endo_angle + t (epi_angle - endo_angle): atan2(f.m, f.c) = a, the convention of
// heart-fibres (positive: right-handed about the apex-to-base axis). The cell array
// `fibre_points` (12 components) is the same field at the 4 points of the quadratic cell's
// rule (heart/mesh/tet_quadrature.h), for `fibres: points`.
TaggedMesh land_ellipsoid(int resolution, int layers = 0, bool mirrored = false,
                          double endo_angle_deg = 90, double epi_angle_deg = -90);

// Arostica et al. 2025, the monoventricular problem of the cardiac elastodynamics benchmark,
// in the benchmark's frame: the long axis x, the apex towards -x (endocardium r_s 25, r_l 90 mm
// truncated at mu = -acos(5/17), x = 26.47 mm; epicardium r_s 35, r_l 97 mm truncated at
// -acos(5/20), x = 24.25 mm; the base the cone between the two rims). `resolution` N gives
// 2 N transmural layers, 24 N cells around and 12 N from apex to base (3312, 27072 and 92016
// tetrahedra at N = 1, 2, 3).
// Fibres (cell arrays `fibre`, `sheet`, and `fibre_points`, `sheet_points` at the points of
// the quadratic cell's rule) as the benchmark defines them: t the Laplace solution (0 on the
// endocardium, 1 on the epicardium), r_s(t), r_l(t) linear in t, (mu, theta) the prolate
// coordinates of the point, e_mu and e_theta their unit tangents, the helix angle
// alpha = -60 + 120 t deg, f = sin(alpha) e_mu + cos(alpha) e_theta; the transmural
// s0 = e_mu x e_theta and `sheet` = f x s0, the in-wall cross-fibre direction that the law's
// second family takes (the benchmark's n0). Surface tags 1 endocardium, 3 epicardium, 4 base.
TaggedMesh arostica_ellipsoid(int resolution);
// The same benchmark on a mesh of the ellipsoid made elsewhere (Gmsh: the cohort's codes ran on
// the benchmark toolkit's, samples/verification/arostica_ellipsoid.geo makes one the same way):
// the tetrahedra (turned positive) with every boundary face among `triangles`, tagged 1, 3 or 4
// as above; the same fibres. InputError naming `source` for a tag outside those, a face that
// is not on the boundary, or a boundary face without a tag.
TaggedMesh arostica_ellipsoid(TetMesh mesh, const std::vector<Triangle>& triangles,
                              const std::vector<int>& tags, const std::string& source);

// Land et al. 2015, problem 1: the beam [0, 10] x [0, 1] x [0, 1] mm as a slab of `spacing`
// with fibres along x. Surface tags: 1 the clamped face x = 0, 2 the pressurised bottom face
// z = 0, 3 the rest of the boundary.
TaggedMesh land_beam(double spacing);

// A box [0, size] (metres) of cubes of `spacing`, each split into six tetrahedra around its
// main diagonal (conforming), with a uniform cell array `fibre`.
TetMesh slab(const Eigen::Vector3d& size, double spacing, const Eigen::Vector3d& fibre);

}  // namespace heart::phantom
