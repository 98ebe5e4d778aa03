#pragma once
// A static mechanics problem: the solid, its loads and its constraints, solved by Newton's
// method with a line search and load stepping.
//
// Loads, scaled by the load factor lambda in [0, 1]:
//  - cavity pressure p on a closed cavity (paper, Appendix B): the energy -p V(x), with V, its
//    gradient G and Hessian from heart/mesh/cavity.h (rings closed by their barycentres). It is
//    conservative, so the tangent stays symmetric.
//  - follower pressure on an open face: nodal forces -p A / 3 per triangle with the deformed
//    area vector A (outward normal). Not conservative: the tangent is not symmetric and the
//    system is solved by LU (UMFPACK) rather than Cholesky (CHOLMOD).
// Constraints: fixed degrees of freedom (held at their reference positions), and springs that
// pull nodes to their reference positions (k per node, N/m).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "heart/linalg/sparse_cholesky.h"
#include "heart/linalg/supernodal_ldl.h"
#include "heart/mech/solid.h"
#include "heart/mech/solid_body.h"
#include "heart/mesh/cavity.h"

namespace heart::mech {

// A load ramps linearly from `start` at lambda = 0 to `end` at lambda = 1.
struct Ramp {
  double start = 0, end = 0;
  double at(double lambda) const { return start + lambda * (end - start); }
};

struct CavityLoad {
  Cavity cavity;
  Ramp pressure;  // Pa
};

// Unilateral contact with a fixed surface, node by node: node n may not move further than
// gap[n] along the outward normal[n] from its reference position; the penalty energy
// k[n]/2 max(0, (x_n - X_n).normal - gap)^2 (k in N/m) pushes it back.
struct NodeContact {
  std::vector<int> nodes;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> gap, stiffness;
};

// A low-rank part of the tangent: K_true = K + sum_i w_i u_i u_i' (u_i on the free dofs, w_i > 0).
struct LowRankTerm {
  Eigen::VectorXd u;
  double w = 0;
};
// A factor's low-rank basis for the Woodbury correction: vectors U and Z = A^-1 U.
struct LowRankBasis {
  std::vector<Eigen::VectorXd> u;
  Eigen::MatrixXd Z;
};

struct FaceLoad {
  std::vector<Triangle> triangles;  // outward normals
  Ramp pressure;                    // Pa
  // Quadratic faces (6-node triangles): per triangle its edge nodes (ab, bc, ca); the nodal
  // forces -p int N_a n dA by the degree-4 rule. Empty for linear faces.
  std::vector<std::array<int, 3>> edge_nodes;
  // The tangent takes only the symmetric part of the load's stiffness: the residual stays
  // exact, Newton converges linearly (the skew part of an open face's stiffness lives at its
  // rim and is small against the solid's), and the problem keeps the symmetric factorisations
  // and their reuse instead of an LU per iteration.
  bool symmetric_tangent = false;
};

// Springs to the reference positions, and dashpots beside them (a Robin condition) that act
// in dynamic steps: the force c (x - x_n) / dt, with potential c/(2 dt) |x - x_n|^2. In all
// directions; a spring along a surface's normal is a NormalSprings below.
struct NodeSprings {
  std::vector<int> nodes;
  std::vector<double> stiffness;  // N/m per node
  std::vector<double> damping;    // N s/m per node (empty: none)
};

// Backward Euler inertia for one time step: the incremental potential
//   1/(2 dt^2) |x - x_n - dt v_n|_M^2 + alpha/(2 dt) |x - x_n|_M^2
// added to the static one, so that its stationary point is M (x - x_n - dt v_n)/dt^2 +
// alpha M (x - x_n)/dt + dPi/dx = f: mass (lumped) and mass-proportional (Rayleigh alpha)
// damping. Velocity after the step: v = (x - x_n) / dt.
struct Inertia {
  std::vector<double> mass;  // kg per node (lumped)
  Points x_n, v_n;           // m, m/s
  double dt = 0;             // s
  double alpha = 0;          // 1/s
};

// Lumped mass: density times a quarter of each cell's volume on its nodes.
std::vector<double> lumped_mass(const TetMesh& mesh, double density);

// Springs and dashpots along a surface's normal (a Robin condition k (u.n)(w.n) dA),
// integrated consistently over its triangles: with g = u.n interpolated linearly from the
// vertices, the energy k/2 sum_t A_t/12 sum_ab (1 + [a = b]) g_a g_b, u = x - X, and the
// dashpots' c/dt the same in x - x_n. n at a triangle's vertex is either the triangle's own
// normal (facet: the same discrete problem as FEniCS' FacetNormal; on flat facets it resists
// a rotation of a surface of revolution, h^2-small) or the vertex's area-weighted mean normal
// over the surface (nodal: rotation-free, the usual cure of slip-condition locking on
// polygonal boundaries). Lumping it on the nodes' mean normals instead let the nodes slide
// across the facets' kinks.
enum class SpringNormal { facet, nodal };
struct NormalSprings {
  std::vector<Triangle> triangles;
  std::vector<std::array<Eigen::Vector3d, 3>> normal;  // unit, per triangle vertex (reference)
  std::vector<double> area;                            // m^2, per triangle (reference)
  double stiffness = 0;                                // Pa/m
  double damping = 0;                                  // Pa s/m
};
// The springs and dashpots on `triangles` (indices into the reference points `X`, m).
NormalSprings normal_springs(const Points& X, std::vector<Triangle> triangles, double stiffness,
                             double damping, SpringNormal normal = SpringNormal::facet);

struct Constraints {
  std::vector<char> fixed;  // per degree of freedom 3 n + i
  NodeSprings springs;
  NodeContact contact;
  std::vector<NormalSprings> normal_springs;
};

struct NewtonOptions {
  // Converged when |R| <= tol |R_0| (R_0: the step's first residual) and the energy norm is
  // down as far, or |R| is below the load floor or what round-off leaves (100 eps times the
  // largest stiffness times the largest coordinate).
  double residual_tolerance = 1e-9;
  double energy_tolerance = 1e-18;  // |dx . R| <= tol |dx_0 . R_0|
  // |R| <= tol F, F the size of the loads (|R| at the reference positions, lambda 0 and 1):
  // converged whatever R_0 was.
  double load_tolerance = 1e-11;
  // |R| <= this (N) is converged too: a floor given by the caller where the loads change over
  // a run and their size at the start says nothing (dynamic problems, from their waveforms).
  double absolute_tolerance = 0;
  int max_iterations = 25;
  int max_step_cuts = 8;
  // Conjugate gradients preconditioned by the last factorisation before refactorising: at most
  // this many iterations (0: factorise every Newton iteration).
  int reuse_iterations = 12;
  // Relative residual at which those iterations stop: an inexact Newton direction, which the
  // nonlinear tolerances above then judge.
  double cg_tolerance = 1e-11;
  // Static Newton: the CG tolerance follows the residual's decrease (Eisenstat and Walker's
  // forcing term, at most this, at least cg_tolerance): loose far from the solution, where a
  // precise direction is wasted, tight as Newton converges. 0: always cg_tolerance.
  double forcing_max = 0.1;
  // A tangent with patch terms (the nodal-pressure solid) is factorised in saddle-point form,
  // one unknown per nodal pressure, by heartcal's supernodal LDL' (heart/linalg/
  // supernodal_ldl.h): a third of the condensed tangent's factor and a fraction of its flops.
  // false: CHOLMOD's Cholesky of the condensed tangent. Either way the solution is the same.
  bool saddle_point = true;
  // The saddle-point LDL' in single precision: it only preconditions CG, and its inertia
  // decides the shifts (a breakdown is retried in double precision).
  bool single_precision_factor = true;
};

struct NewtonReport {
  bool converged = false;
  bool stalled = false;  // converged: accepted where the line search stalled near the tolerance
  int iterations = 0;
  int factorisations = 0;
  int lu_factorisations = 0;       // of those, by LU (non-symmetric tangents)
  int shifted_factorisations = 0;  // Cholesky of K + tau I (indefinite tangents)
  int cg_iterations = 0;           // preconditioned by an earlier factorisation
  std::vector<double> residuals;   // |R| per iteration (N)
  // solve_seconds includes factor_seconds, the numeric factorisations' time.
  double assembly_seconds = 0, solve_seconds = 0, factor_seconds = 0;
};

// A solver's running totals, and the quantity,value rows a summary CSV gives them.
struct SolverTotals {
  int iterations = 0, factorisations = 0, lu_factorisations = 0, shifted_factorisations = 0;
  int cg_iterations = 0;
  double assembly_seconds = 0, solve_seconds = 0, factor_seconds = 0;
  void add(const NewtonReport& r);
  void add(const SolverTotals& t);
  std::vector<std::pair<std::string, double>> rows() const;
};

class Mechanics {
 public:
  Mechanics(const SolidBody& solid, Constraints constraints, std::vector<CavityLoad> cavities,
            std::vector<FaceLoad> faces);

  // Total potential energy (the face loads, not conservative, are left out) at lambda, with the
  // residual R = dPi/dx - f_face (3N) and the tangent on request. +inf if an element inverts.
  double evaluate(const Points& x, double lambda, Eigen::VectorXd* residual, bool tangent);
  BlockMatrix& matrix() { return K_; }
  std::vector<CavityLoad>& cavity_loads() { return cavities_; }
  std::vector<FaceLoad>& face_loads() { return faces_; }
  Ramp& active_scale() { return active_; }  // multiplies the solid's active tension
  void set_inertia(const Inertia* inertia) { inertia_ = inertia; }  // nullptr: static
  bool symmetric() const {
    for (const auto& f : faces_)
      if (!f.symmetric_tangent) return false;
    return true;
  }
  // The energy is exact (no active fibre stress law without one): the line search may use it.
  bool conservative() const { return faces_.empty() && solid_.conservative(); }
  const SolidBody& solid() const { return solid_; }
  // The energy stored in the springs and the contact penalty at x.
  double boundary_energy(const Points& x) const { return boundary_terms(x, nullptr, nullptr); }

 private:
  double boundary_terms(const Points& x, Eigen::VectorXd* R, BlockMatrix* K) const;
  // The normal springs' (k = stiffness) or dashpots' (k = damping / dt) energy, forces and
  // tangent for the displacement from `rest` (the reference, or x_n).
  static double normal_spring_terms(const NormalSprings& ns, double k, const Points& x,
                                    const Points& rest, Eigen::VectorXd* R, BlockMatrix* K);
  const SolidBody& solid_;
  Constraints constraints_;
  std::vector<CavityLoad> cavities_;
  std::vector<FaceLoad> faces_;
  Ramp active_{1, 1};
  const Inertia* inertia_ = nullptr;
  BlockMatrix K_;
};

// Newton's method and load stepping on a Mechanics problem.
class StaticSolver {
 public:
  StaticSolver(Mechanics& problem, NewtonOptions options) : problem_(problem), options_(options) {}
  const NewtonOptions& options() const { return options_; }

  // Newton at a fixed load factor from x, which it moves in place (pass a copy to keep the
  // start when the report says it did not converge).
  NewtonReport newton(Points& x, double lambda);

  // From lambda = 0 to 1 in `steps` equal steps, halving a step that fails (up to
  // max_step_cuts times) and growing back after successes. on_step runs after each converged
  // step. RuntimeError with the residual history if a step cannot be made to converge.
  void solve(
      Points& x, int steps,
      const std::function<void(double lambda, const Points& x, const NewtonReport&)>& on_step);

  // One backward Euler time step at load factor 1 from inertia.x_n (x in: the predictor; out:
  // the end-of-step state). RuntimeError with the residual history if Newton fails.
  NewtonReport dynamic_step(Points& x, const Inertia& inertia);

  // Solves (K + sum w u u') dx = rhs on the free dofs with the tangent last assembled in the
  // problem: CG on the last factor while it converges fast, else a fresh factorisation
  // (Cholesky, shifted Cholesky if indefinite, LU if non-symmetric); the low-rank terms by
  // Woodbury. For Newton iterations built outside this class (the beat's pressures).
  // tolerance: CG's relative residual on the old factor (<= 0: options().cg_tolerance).
  // iteration: the Newton iteration of a load or time step this solve is for (-1: none), whose
  // last shift an indefinite tangent's shift search starts from.
  // precise: factors in double precision whatever the options (the precise directions of
  // dynamic steps, which start next to their solution, within reach of the round-off floor).
  Eigen::VectorXd solve_tangent(const Eigen::VectorXd& rhs, const std::vector<LowRankTerm>& terms,
                                NewtonReport& report, double tolerance = 0, int iteration = -1,
                                bool precise = false);
  // The counters of solve_tangent calls made from outside, added to the totals.
  void count(const NewtonReport& report) { totals_.add(report); }
  const SolverTotals& totals() const { return totals_; }
  // Of the last symmetric factorisation.
  double factor_nonzeros() {
    if (factor_ == Factor::saddle_point) return ldl_.factor_nonzeros();
    return cholesky_.analyzed() ? cholesky_.factor_nonzeros() : 0;
  }

 private:
  Eigen::VectorXd linear_solve(const Eigen::VectorXd& rhs, NewtonReport& report, double tolerance,
                               int iteration, bool precise) {
    return solve_tangent(rhs, {}, report, tolerance, iteration, precise);
  }
  double load_scale();
  // Newton at a fixed load factor, CG's tolerance on old factors at most forcing_max (0: always
  // cg_tolerance, and factors in double precision: precise directions).
  NewtonReport iterate(Points& x, double lambda, double forcing_max);
  // The CG tolerance of the next Newton direction, from the residual history and the residual
  // the step must reach.
  double forcing(const std::vector<double>& residuals, double target, double forcing_max);

  // Factorises the tangent plus shift I on the free dofs: false if that is not positive
  // definite. preferred: the saddle-point form where options_.saddle_point asks for it, in the
  // precision options_ ask for; saddle_point_double: that form in double precision; condensed
  // (or where the LDL' breaks down): the condensed tangent by Cholesky; lu: UMFPACK's LU
  // (non-symmetric tangents; returns true). Counted and timed in report.
  enum class Form { preferred, saddle_point_double, condensed, lu };
  bool factorise(const BlockMatrix& K, double shift, NewtonReport& report,
                 Form form = Form::preferred);
  Eigen::VectorXd factor_solve(const Eigen::VectorXd& b) const;  // by the last factor

  enum class Factor { none, condensed, saddle_point };
  Mechanics& problem_;
  NewtonOptions options_;
  Factor factor_ = Factor::none;
  SupernodalLDL ldl_;
  SparseCholesky cholesky_;
  SparseLU lu_;
  SolverTotals totals_;
  bool reusable_factor_ = false;
  // The last factor's low-rank basis and the factorisation it belongs to.
  LowRankBasis basis_;
  long factorisation_count_ = 0, basis_factor_ = -1;
  double shift_ = 0;
  // Per Newton iteration, the shift the last search at that iteration settled on (0: none
  // needed or none yet).
  std::vector<double> iteration_shift_;
  double forcing_ = 0;  // the last forcing term
  double load_scale_ = -1;
};

}  // namespace heart::mech
