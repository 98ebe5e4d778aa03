#pragma once
// The hyperelastic solid on linear tetrahedra (total Lagrangian): the passive isochoric law per
// element, an active fibre stress, and the volumetric energy U(J) in one of two treatments:
//
//  - nodal (the default): the average-nodal-pressure tetrahedron of Bonet and Burton 1998.
//    Node n has the volumes V_n = sum_e V_e / 4 (reference) and v_n = sum_e v_e / 4 (current),
//    J_n = v_n / V_n, and the volumetric energy is sum_n V_n U(J_n). One volume constraint per
//    node instead of per element: linear tetrahedra do not lock. The tangent couples each
//    node's whole patch (2-ring neighbourhoods), which adds fill.
//  - element: plain P1 with sum_e V_e U(J_e), as in the paper; locks for large K, and is kept
//    so that the paper's behaviour can be reproduced.
//
// Active stress: S_a = T_a f0 (x) f0 (second Piola-Kirchhoff, energy T_a/2 (I4f - 1), as
// FEniCS pulse writes it for the Land et al. 2015 benchmark), with T_a per cell.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "heart/mech/block_matrix.h"
#include "heart/mech/material.h"
#include "heart/mech/solid_body.h"
#include "heart/mesh/mesh.h"

namespace heart::mech {

enum class VolumeTreatment { nodal, element };

// An active fibre stress law: per cell, the second Piola-Kirchhoff stress sigma f0 (x) f0 as a
// function of the fibre strain e_1D = (f0' C f0 - 1)/2, with dsigma/de_1D (the BCS law's
// backward Euler step, say). It has no energy in closed form, so a solid with one is not
// conservative for the line search.
class FibreStress {
 public:
  virtual ~FibreStress() = default;
  virtual void stress(int cell, double e1d, double& sigma, double& dsigma) const = 0;
};

struct SolidOptions {
  VolumeTreatment volume = VolumeTreatment::nodal;
  double bulk_modulus = 0;  // K of U(J), Pa
  // nodal only: the share of the volumetric energy kept per element, which stiffens the
  // nodal-pressure tetrahedron's soft modes (0: pure Bonet-Burton).
  double element_fraction = 0;
  PressureIterate pressure = PressureIterate::mixed;
  VolumetricForm volumetric = VolumetricForm::quadratic;  // U(J): heart/mech/material.h
};

// Where a solid takes its fibres: one per cell (the cell array `fibre`), or one per point of
// the 4-point rule (`fibre_points`, 12 components: the fibre at point q of
// heart/mesh/tet_quadrature.h in components 3q..3q+2), for the quadratic solid.
enum class FibreSampling { cells, points };

// Frames with the fibre (normalised) as their first row, the sheet (the cell array `sheet`, or
// `sheet_points`, made orthogonal to the fibre) as the second and their cross product as the
// third; without a sheet array, any orthonormal completion (the transversely isotropic laws and
// the fibre stress need no more). Per cell, or per point at 4 c + q. InputError naming
// `source` for a missing array (the sheet's only if need_sheet), a zero fibre or a sheet along
// the fibre.
std::vector<Eigen::Matrix3d> fibre_frames(const TetMesh& mesh, const std::string& source,
                                          FibreSampling sampling = FibreSampling::cells,
                                          bool need_sheet = false);

class Solid final : public SolidBody {
 public:
  // frames: per cell, rows fibre, sheet, normal (needed by laws with needs_frame() and for the
  // active stress). InputError for an inverted or degenerate element.
  Solid(const TetMesh& mesh, std::shared_ptr<const IsochoricLaw> law,
        std::vector<Eigen::Matrix3d> frames, const SolidOptions& options);

  const TetMesh& mesh() const { return mesh_; }
  int nodes() const override { return static_cast<int>(mesh_.points.cols()); }
  const Points& reference() const override { return mesh_.points; }
  void add_pattern(BlockPattern& pattern) const override;
  // The forces are always dPi/dx. The tangent is d2Pi/dx2 but for the pressure p = U'(J) in
  // the volumetric geometric stiffness p v (a_a a_b' - a_b a_a'): with PressureIterate::mixed
  // it is the pressure of Newton's method on the mixed form (x, p), the pressure an unknown
  // condensed per node (per cell for the element treatment): p = U'(J_lin), J_lin the
  // Jacobian linearised at the state of the last tangent, J(x_k) + dJ/dx(x_k) (x - x_k). It
  // equals d2Pi/dx2 where a tangent was last evaluated (so at a Newton solution), and the
  // converged states are the same. Away from them, J(x) - 1 carries the O(|dx|^2) error of a
  // linearised step times K >> the shear modulus, which made the geometric stiffness of the
  // displacement form indefinite far from equilibrium (problem 2: nodal pressures of 300 kPa
  // under 1.4 kPa of cavity pressure in a predicted state); see the README.
  double evaluate(const Points& x, Eigen::VectorXd* force, BlockMatrix* K,
                  double active_scale = 1) const override;
  void reset_linearisation() const override { linearisation_.reset(); }
  int inverted_cell() const override { return inverted_cell_; }
  Eigen::Vector3d cell_centre(int cell) const override;

  void set_active_tension(std::vector<double> Ta);  // per cell, Pa
  // nullptr for none; the law must outlive the solid's use of it.
  void set_fibre_stress(const FibreStress* law);
  bool conservative() const override { return fibre_stress_ == nullptr; }
  // Kelvin-Voigt matrix viscosity over one backward Euler step from x_n: the second
  // Piola-Kirchhoff stress eta (E - E_n)/dt, the potential eta/(2 dt) |E - E_n|^2. eta = 0: none.
  void set_viscosity(double eta, double dt, const Points& x_n);
  // The same from a blended start strain E_0 = w_n E(x_n) + w_prev E(x_prev) (BDF2 as a
  // backward Euler step, heart/beat/time_scheme.h): blending the strains, not the positions,
  // keeps the strain rate second order.
  void set_viscosity(double eta, double dt, const Points& x_n, const Points& x_prev, double w_n,
                     double w_prev);
  // e_1D per cell at x.
  std::vector<double> fibre_strains(const Points& x) const;
  // For energy balances: the stored (passive, volumetric) energy at x, without the viscous
  // potential and the active tension; and the Kelvin-Voigt dissipation of the current step at
  // x, sum_e V_e eta/dt |E - E_n|^2 (0 without viscosity).
  double stored_energy(const Points& x) const;
  double viscous_dissipation(const Points& x) const;
  const std::vector<double>& cell_volumes() const { return volume_; }  // V_e, m^3

 private:
  const TetMesh& mesh_;
  std::shared_ptr<const IsochoricLaw> law_;
  std::vector<Eigen::Matrix3d> frames_;
  SolidOptions options_;
  std::vector<Eigen::Matrix<double, 4, 3>> grad_;  // rows: reference gradients of N_a
  std::vector<double> volume_;                     // V_e
  std::vector<double> node_volume_;                // V_n
  std::vector<double> active_;                     // T_a per cell
  const FibreStress* fibre_stress_ = nullptr;
  double viscosity_ = 0;        // eta / dt, Pa
  std::vector<Sym6> strain_n_;  // E_n per cell (engineering shears), with viscosity
  // Per node, the patch of nodes of its cells (sorted), and per cell around it the patch slots
  // of the cell's four nodes.
  std::vector<int> patch_ptr_, patch_;
  std::vector<int> cell_ptr_, cells_, cell_slots_;
  // Cached for the last matrix seen: per cell, the value slots of its tangent, node b's three
  // columns of the 12 x 12 tangent (column-major) at 144 c + 36 b; per patch, its blocks.
  mutable std::vector<int> element_slots_, patch_blocks_;
  mutable std::uint64_t cached_for_ = 0;  // BlockMatrix::pattern_id of the cache
  mutable int inverted_cell_ = -1;
  mutable VolumeLinearisation<4> linearisation_;  // the last tangent's, for the mixed iterate
  // The mixed iterate's pressures at x from the linearisation, per cell (element share) and
  // per node (nodal treatment).
  void linearised_pressures(const Points& x, std::vector<double>& cell,
                            std::vector<double>& node) const;
  // Per-cell results of the parallel loop of evaluate, kept to avoid reallocating them.
  mutable std::vector<double> cell_energy_;
  mutable std::vector<Eigen::Matrix<double, 12, 1>> cell_force_;
  mutable std::vector<Eigen::Matrix<double, 12, 12>> cell_tangent_;
  void cache_blocks(const BlockMatrix& K) const;
  Eigen::Matrix3d deformation_gradient(const Points& x, std::size_t cell) const;
};

}  // namespace heart::mech
