#pragma once
// The hyperelastic solid on quadratic (10-node) tetrahedra with one mean dilatation per
// element: a P2-P0 mixed element with its pressure condensed in the element.
//
//   Pi = sum_e [ sum_q w_q (W_bar(C_bar_q) + T_a e_1D,q) + V_e U(v_e / V_e) ],
//   v_e = sum_q w_q J_q,
//
// on the 4-point (degree 2) rule of each cell. The isochoric law sees C_bar = J^-2/3 C at each
// point, so that the element's only volume constraint is its mean dilatation v_e / V_e (the
// mean-dilatation form of Nagtegaal et al. 1974 and Simo, Taylor and Pister 1985, here with
// P2 displacements). That is one constraint per cell against about 4.5 displacement dofs per
// cell, so it does not lock, and the pressure is condensed per cell: the tangent keeps the
// quadratic element's own pattern, symmetric, without the 2-ring fill of the nodal-pressure
// linear tetrahedron. Quadratic displacements also bend without the linear tetrahedron's
// shear stiffness. Active stress as in heart/mech/solid.h: S_a = T_a f0 (x) f0, T_a per cell,
// f0 per cell or per point. The tangent's pressure (the p of p d2v_e/dx2) is by default the
// mixed Newton iterate U'(v_lin / V_e), v_lin linearised at the last tangent's state, as the
// linear solid's (heart/mech/solid.h).
#include <memory>
#include <vector>

#include "heart/mech/material.h"
#include "heart/mech/solid_body.h"
#include "heart/mesh/quadratic_mesh.h"

namespace heart::mech {

class QuadraticSolid final : public SolidBody {
 public:
  // frames (rows fibre, sheet, normal), for laws with needs_frame() and for the active
  // tension: one per cell, or one per point of the 4-point rule at 4 c + q (fibre_frames with
  // FibreSampling::points). InputError for an inverted or degenerate cell or a bad K.
  QuadraticSolid(const QuadraticMesh& mesh, std::shared_ptr<const IsochoricLaw> law,
                 std::vector<Eigen::Matrix3d> frames, double bulk_modulus,
                 PressureIterate pressure = PressureIterate::mixed,
                 VolumetricForm volumetric = VolumetricForm::quadratic);

  int nodes() const override { return static_cast<int>(mesh_.points.cols()); }
  const Points& reference() const override { return mesh_.points; }
  void add_pattern(BlockPattern& pattern) const override;
  double evaluate(const Points& x, Eigen::VectorXd* force, BlockMatrix* K,
                  double active_scale = 1) const override;
  bool conservative() const override { return true; }
  void reset_linearisation() const override { linearisation_.reset(); }
  int inverted_cell() const override { return inverted_cell_; }
  Eigen::Vector3d cell_centre(int cell) const override;

  void set_active_tension(std::vector<double> Ta);  // per cell, Pa
  const QuadraticMesh& mesh() const { return mesh_; }

 private:
  const QuadraticMesh& mesh_;
  std::shared_ptr<const IsochoricLaw> law_;
  std::vector<Eigen::Matrix3d> frames_;
  int frames_per_cell_ = 1;  // 4: at the quadrature points
  double bulk_modulus_;
  std::vector<Eigen::Matrix<double, 4, 3>> grad_;  // rows: gradients of the barycentric coords
  std::vector<double> volume_;                     // V_e
  std::vector<double> active_;                     // T_a per cell
  mutable std::vector<int> blocks_;                // per cell, its 100 block indices
  mutable std::uint64_t cached_for_ = 0;
  mutable int inverted_cell_ = -1;
  PressureIterate pressure_;
  VolumetricForm volumetric_;
  mutable VolumeLinearisation<10> linearisation_;  // the last tangent's, for the mixed iterate
  // Per-cell forces and tangents of one chunk of cells, between evaluation and scatter.
  using Vec30 = Eigen::Matrix<double, 30, 1>;
  using Mat30 = Eigen::Matrix<double, 30, 30>;
  mutable std::vector<Vec30> cell_force_;
  mutable std::vector<Mat30> cell_tangent_;
};

}  // namespace heart::mech
