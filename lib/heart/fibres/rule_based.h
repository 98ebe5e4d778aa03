#pragma once
// Rule-based fibres (paper, section 2.1: helix angle from -70 deg at the epicardium to +70 deg
// at the endocardium), after Bayer et al. 2012.
//
// Transmural coordinate e (cell array `transmural`, 0 endocardium .. 1 epicardium), from
// three Laplace potentials: phi_lv (1 on the LV endocardium, 0 on the RV endocardium and the
// epicardium), phi_rv (likewise for the RV) and phi_epi (1 on the epicardium, 0 on both
// endocardia). In the LV wall, septum included, e = 1 - phi_lv: the septum runs from the LV
// endocardium (e = 0) to the RV endocardium (e = 1), as a continuation of the LV wall. In the
// RV free wall, the cells where phi_rv > phi_lv and phi_epi > phi_lv (at the cell centre),
// e = 1 - phi_rv. The helix angle is linear in e (not in wall distance):
// alpha = endo + (epi - endo) e.
//
// Convention (fixed by a test): u is the long axis from apex to base, r the outward
// transmural direction (grad e), c = u x r the circumferential direction; the fibre is
// f = cos(alpha) c + sin(alpha) u_perp with u_perp the part of u normal to r, so that the
// helix angle atan2(f.u, f.c) is alpha: -70 deg at the epicardium is a left-handed helix
// about u, +70 deg at the endocardium a right-handed one.
#include <vector>

#include "heart/mesh/mesh.h"

namespace heart {

struct FibreOptions {
  double endo_angle = 70, epi_angle = -70;  // degrees
};

struct FibreField {
  std::vector<Eigen::Vector3d> fibre;  // unit, per cell
  std::vector<double> transmural;      // per cell
  Eigen::Vector3d long_axis, apex;
};

// surfaces: tag 1 LV endocardium, 2 RV endocardium (optional), 3 epicardium; point
// mesh_point_id and valve (the LV's rings give the base end of the long axis). InputError naming
// source when a needed tag is missing.
FibreField rule_based_fibres(const TetMesh& mesh, const SurfaceMesh& surfaces,
                             const FibreOptions& options, const std::string& source);

}  // namespace heart
