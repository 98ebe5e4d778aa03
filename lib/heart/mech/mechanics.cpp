#include "heart/mech/mechanics.h"

#include <map>

#include <spdlog/spdlog.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/mesh/quadratic_triangle.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// CG iterations that refine a fresh saddle-point factor's solution (usually one or two; with
// a single-precision factor, a few more).
constexpr int kRefinementIterations = 4;
constexpr int kSingleRefinementIterations = 8;

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& u) {
  Eigen::Matrix3d m;
  m << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return m;
}

// Couples the nodes of each triangle: its vertices, and its edge nodes when it is quadratic
// (edge_nodes not empty).
void couple_triangles(BlockPattern& pattern, const std::vector<Triangle>& triangles,
                      const std::vector<std::array<int, 3>>& edge_nodes) {
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    if (edge_nodes.empty()) {
      pattern.couple_all(t.data(), 3);
    } else {
      const auto& e = edge_nodes[i];
      const int nodes[6] = {t[0], t[1], t[2], e[0], e[1], e[2]};
      pattern.couple_all(nodes, 6);
    }
  }
}

BlockMatrix make_matrix(const SolidBody& solid, const std::vector<char>& fixed,
                        const std::vector<CavityLoad>& cavities,
                        const std::vector<FaceLoad>& faces) {
  BlockPattern pattern(solid.nodes());
  solid.add_pattern(pattern);
  for (const auto& c : cavities) {
    const Cavity& cav = c.cavity;
    couple_triangles(pattern, cav.triangles, cav.edge_nodes);
    // A ring's barycentre couples every node of the ring (and its edge nodes) with the others.
    for (std::size_t r = 0; r < cav.rings.size(); ++r) {
      std::vector<int> nodes = cav.rings[r];
      if (cav.quadratic())
        nodes.insert(nodes.end(), cav.ring_edge_nodes[r].begin(), cav.ring_edge_nodes[r].end());
      pattern.couple_all(nodes.data(), static_cast<int>(nodes.size()));
    }
  }
  for (const auto& f : faces) couple_triangles(pattern, f.triangles, f.edge_nodes);
  return BlockMatrix(std::move(pattern), fixed);
}

// The follower pressure on quadratic faces: R_a += p int N_a (x_xi x x_eta) dxi deta, and
// its tangent p int N_a (dN_b/dxi (-[x_eta]x) + dN_b/deta [x_xi]x).
void add_quadratic_face_load(const FaceLoad& f, double p, const Points& x, Eigen::VectorXd* R,
                             BlockMatrix* K) {
  for (std::size_t i = 0; i < f.triangles.size(); ++i) {
    const auto& t = f.triangles[i];
    const auto& e = f.edge_nodes[i];
    const int nodes[6] = {t[0], t[1], t[2], e[0], e[1], e[2]};
    Eigen::Matrix<double, 3, 6> P;
    for (int a = 0; a < 6; ++a) P.col(a) = x.col(nodes[a]);
    for (const auto& q : kTriangleRule4) {
      double N[6], Nx[6], Ne[6];
      quadratic_triangle_shape(q.xi, q.eta, N, Nx, Ne);
      const Eigen::Vector3d t1 = P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Nx);
      const Eigen::Vector3d t2 = P * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Ne);
      const Eigen::Vector3d n = t1.cross(t2);
      if (R)
        for (int a = 0; a < 6; ++a) R->segment<3>(3 * nodes[a]) += p * q.w * N[a] * n;
      if (K) {
        const Eigen::Matrix3d S1 = cross_matrix(t1), S2 = cross_matrix(t2);
        // Block (a, b); with a symmetric tangent, the symmetric part (B_ab + B_ba') / 2.
        auto block = [&](int a, int b) -> Eigen::Matrix3d {
          return p * q.w * N[a] * (Nx[b] * -S2 + Ne[b] * S1);
        };
        for (int a = 0; a < 6; ++a)
          for (int b = 0; b < 6; ++b)
            K->add(nodes[a], nodes[b],
                   f.symmetric_tangent
                       ? Eigen::Matrix3d(0.5 * (block(a, b) + block(b, a).transpose()))
                       : block(a, b));
      }
    }
  }
}

}  // namespace

Mechanics::Mechanics(const SolidBody& solid, Constraints constraints,
                     std::vector<CavityLoad> cavities, std::vector<FaceLoad> faces)
    : solid_(solid),
      constraints_(std::move(constraints)),
      cavities_(std::move(cavities)),
      faces_(std::move(faces)),
      K_(make_matrix(solid, constraints_.fixed, cavities_, faces_)) {
  const auto& sp = constraints_.springs;
  if (sp.nodes.size() != sp.stiffness.size() ||
      (!sp.damping.empty() && sp.damping.size() != sp.nodes.size()))
    fail_runtime("springs: {} nodes, {} stiffnesses, {} dampings", sp.nodes.size(),
                 sp.stiffness.size(), sp.damping.size());
  const auto& c = constraints_.contact;
  if (c.nodes.size() != c.normals.size() || c.nodes.size() != c.gap.size() ||
      c.nodes.size() != c.stiffness.size())
    fail_runtime("contact: {} nodes, {} normals, {} gaps, {} stiffnesses", c.nodes.size(),
                 c.normals.size(), c.gap.size(), c.stiffness.size());
}

double Mechanics::evaluate(const Points& x, double lambda, Eigen::VectorXd* R, bool tangent) {
  const int nn = solid_.nodes();
  if (R) R->setZero(3 * nn);
  if (tangent) K_.set_zero();
  double energy = solid_.evaluate(x, R, tangent ? &K_ : nullptr, active_.at(lambda));
  if (!std::isfinite(energy)) return kInf;
  for (const auto& c : cavities_) {
    const double p = c.pressure.at(lambda);
    if (p == 0) continue;
    energy -= p * cavity_volume(c.cavity, x);
    if (R) *R -= p * cavity_volume_gradient(c.cavity, x);
    if (tangent) {
      for_each_volume_hessian_block(
          c.cavity, x, [&](int i, int j, const Eigen::Matrix3d& B) { K_.add(i, j, -p * B); });
    }
  }
  for (const auto& f : faces_) {
    const double p = f.pressure.at(lambda);
    if (p == 0) continue;
    if (!f.edge_nodes.empty()) {
      add_quadratic_face_load(f, p, x, R, tangent ? &K_ : nullptr);
      continue;
    }
    for (const auto& t : f.triangles) {
      const Eigen::Vector3d x0 = x.col(t[0]), x1 = x.col(t[1]), x2 = x.col(t[2]);
      const Eigen::Vector3d A = 0.5 * (x1 - x0).cross(x2 - x0);
      // External force -p A / 3 on each node, so R gains +p A / 3; dA/dx_0 = [x2 - x1]x / 2
      // and cyclically.
      if (R)
        for (int a : t) R->segment<3>(3 * a) += p / 3 * A;
      if (tangent) {
        const Eigen::Matrix3d dA[3] = {0.5 * cross_matrix(x2 - x1), 0.5 * cross_matrix(x0 - x2),
                                       0.5 * cross_matrix(x1 - x0)};
        // Block (a, b) of the stiffness is p/3 dA_b; its symmetric part p/6 (dA_b - dA_a)
        // (cross matrices are skew).
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            K_.add(t[a], t[b],
                   f.symmetric_tangent ? Eigen::Matrix3d(p / 6 * (dA[b] - dA[a])) : p / 3 * dA[b]);
      }
    }
  }
  energy += boundary_terms(x, R, tangent ? &K_ : nullptr);
  if (inertia_) {
    const Inertia& in = *inertia_;
    const double a = 1 / (in.dt * in.dt), b = in.alpha / in.dt;
    for (int n = 0; n < nn; ++n) {
      const Eigen::Vector3d d = x.col(n) - in.x_n.col(n);
      const Eigen::Vector3d e = d - in.dt * in.v_n.col(n);
      energy += 0.5 * in.mass[n] * (a * e.squaredNorm() + b * d.squaredNorm());
      if (R) R->segment<3>(3 * n) += in.mass[n] * (a * e + b * d);
      if (tangent) K_.add(n, n, in.mass[n] * (a + b) * Eigen::Matrix3d::Identity());
    }
    const auto& s = constraints_.springs;
    for (std::size_t i = 0; i < s.damping.size(); ++i) {
      const int n = s.nodes[i];
      const double c = s.damping[i] / in.dt;
      const Eigen::Vector3d d = x.col(n) - in.x_n.col(n);
      energy += 0.5 * c * d.squaredNorm();
      if (R) R->segment<3>(3 * n) += c * d;
      if (tangent) K_.add(n, n, c * Eigen::Matrix3d::Identity());
    }
    for (const auto& ns : constraints_.normal_springs)
      if (ns.damping > 0)
        energy +=
            normal_spring_terms(ns, ns.damping / in.dt, x, in.x_n, R, tangent ? &K_ : nullptr);
  }
  return energy;
}

NormalSprings normal_springs(const Points& X, std::vector<Triangle> triangles, double stiffness,
                             double damping, SpringNormal normal) {
  NormalSprings ns;
  ns.stiffness = stiffness;
  ns.damping = damping;
  std::vector<Eigen::Vector3d> facet;
  std::map<int, Eigen::Vector3d> vertex;  // sum of A N over the vertex's triangles
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = 0.5 * (X.col(t[1]) - X.col(t[0])).cross(X.col(t[2]) - X.col(t[0]));
    ns.area.push_back(a.norm());
    facet.push_back(a.normalized());
    // The sign of a triangle's normal does not enter a facet's (u.N)^2, but it does a vertex's
    // sum: the triangles must be wound alike (heart::outward).
    for (int v : t) vertex.try_emplace(v, Eigen::Vector3d::Zero()).first->second += a;
  }
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    std::array<Eigen::Vector3d, 3> n;
    for (int a = 0; a < 3; ++a)
      n[a] = normal == SpringNormal::facet ? facet[k] : vertex.at(triangles[k][a]).normalized();
    ns.normal.push_back(n);
  }
  ns.triangles = std::move(triangles);
  return ns;
}

double Mechanics::normal_spring_terms(const NormalSprings& ns, double k, const Points& x,
                                      const Points& rest, Eigen::VectorXd* R, BlockMatrix* K) {
  double energy = 0;
  for (std::size_t t = 0; t < ns.triangles.size(); ++t) {
    const Triangle& tri = ns.triangles[t];
    const auto& N = ns.normal[t];
    const double w = k * ns.area[t] / 12;
    double d[3];
    for (int a = 0; a < 3; ++a) d[a] = (x.col(tri[a]) - rest.col(tri[a])).dot(N[a]);
    for (int a = 0; a < 3; ++a) {
      // sum_b (1 + [a = b]) d_b = d_0 + d_1 + d_2 + d_a
      const double f = w * (d[0] + d[1] + d[2] + d[a]);
      energy += 0.5 * f * d[a];
      if (R) R->segment<3>(3 * tri[a]) += f * N[a];
      if (K)
        for (int b = 0; b < 3; ++b)
          K->add(tri[a], tri[b],
                 Eigen::Matrix3d(w * (a == b ? 2.0 : 1.0) * N[a] * N[b].transpose()));
    }
  }
  return energy;
}

double Mechanics::boundary_terms(const Points& x, Eigen::VectorXd* R, BlockMatrix* K) const {
  double energy = 0;
  for (const auto& ns : constraints_.normal_springs)
    if (ns.stiffness > 0)
      energy += normal_spring_terms(ns, ns.stiffness, x, solid_.reference(), R, K);
  const auto& s = constraints_.springs;
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const int n = s.nodes[i];
    const Eigen::Vector3d d = x.col(n) - solid_.reference().col(n);
    energy += 0.5 * s.stiffness[i] * d.squaredNorm();
    if (R) R->segment<3>(3 * n) += s.stiffness[i] * d;
    if (K) K->add(n, n, s.stiffness[i] * Eigen::Matrix3d::Identity());
  }
  const auto& contact = constraints_.contact;
  for (std::size_t i = 0; i < contact.nodes.size(); ++i) {
    const int n = contact.nodes[i];
    const Eigen::Vector3d& nv = contact.normals[i];
    const double d = (x.col(n) - solid_.reference().col(n)).dot(nv) - contact.gap[i];
    if (d <= 0) continue;
    energy += 0.5 * contact.stiffness[i] * d * d;
    if (R) R->segment<3>(3 * n) += contact.stiffness[i] * d * nv;
    if (K) K->add(n, n, contact.stiffness[i] * nv * nv.transpose());
  }
  return energy;
}

std::vector<double> lumped_mass(const TetMesh& mesh, double density) {
  std::vector<double> m(mesh.points.cols(), 0.0);
  for (const auto& t : mesh.tets) {
    const double v = std::abs(signed_volume(mesh.points, t));
    for (int a : t) m[a] += density * v / 4;
  }
  return m;
}

NewtonReport StaticSolver::dynamic_step(Points& x, const Inertia& inertia) {
  problem_.set_inertia(&inertia);
  Points trial = x;
  // Precise directions: a time step starts next to its solution, where a loose first direction
  // saves nothing and can leave the residual at its round-off noise, just above the floor.
  NewtonReport report = iterate(trial, 1.0, 0.0);
  problem_.set_inertia(nullptr);
  if (!report.converged) {
    std::string history;
    for (double r : report.residuals) history += fmt::format(" {:.3e}", r);
    fail_runtime("Newton did not converge in a time step of {:.4g} s; residual history (N):{}",
                 inertia.dt, history);
  }
  x = trial;
  return report;
}

namespace {

// Solves (A + U W U') x = b from a solver of A by the Sherman-Morrison-Woodbury formula:
// x = y - Z (W^-1 + U' Z)^-1 U' y with y = A^-1 b, Z = A^-1 U (m extra solves, in the basis).
// The basis may hold an earlier U (and its Z) than the terms: then correct() inverts
// A + U_b W U_b', still symmetric positive definite for W >= 0, a preconditioner for the
// terms' A + U W U' (apply()).
class LowRankSolve {
 public:
  LowRankSolve(const LowRankBasis& basis, const std::vector<LowRankTerm>& terms)
      : basis_(basis), terms_(terms) {
    const int m = static_cast<int>(terms.size());
    if (m == 0) return;
    Eigen::MatrixXd cap(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        cap(i, j) = basis.u[i].dot(basis.Z.col(j)) + (i == j ? 1 / terms[i].w : 0);
    cap_ = cap.partialPivLu();
  }
  // y = A^-1 b in, (A + U W U')^-1 b out.
  void correct(Eigen::VectorXd& y) const {
    if (terms_.empty()) return;
    Eigen::VectorXd uy(terms_.size());
    for (std::size_t i = 0; i < terms_.size(); ++i) uy[i] = basis_.u[i].dot(y);
    y -= basis_.Z * cap_.solve(uy);
  }
  // (A + U W U') p from A p.
  void apply(const Eigen::VectorXd& p, Eigen::VectorXd& Ap) const {
    for (const auto& t : terms_) Ap += t.w * t.u.dot(p) * t.u;
  }

 private:
  const LowRankBasis& basis_;
  const std::vector<LowRankTerm>& terms_;
  Eigen::PartialPivLU<Eigen::MatrixXd> cap_;
};

// The terms' U and A^-1 U by `solve`.
template <class Solve>
void make_basis(const Solve& solve, const std::vector<LowRankTerm>& terms, LowRankBasis& basis) {
  basis.u.clear();
  basis.Z.resize(terms.empty() ? 0 : terms[0].u.size(), static_cast<Eigen::Index>(terms.size()));
  for (std::size_t i = 0; i < terms.size(); ++i) {
    basis.u.push_back(terms[i].u);
    basis.Z.col(static_cast<Eigen::Index>(i)) = solve(terms[i].u);
  }
}

}  // namespace

namespace {
// NewtonReport and SolverTotals share these counters' names.
template <class Counts>
void add_counts(SolverTotals& s, const Counts& r) {
  s.iterations += r.iterations;
  s.factorisations += r.factorisations;
  s.lu_factorisations += r.lu_factorisations;
  s.shifted_factorisations += r.shifted_factorisations;
  s.cg_iterations += r.cg_iterations;
  s.assembly_seconds += r.assembly_seconds;
  s.solve_seconds += r.solve_seconds;
  s.factor_seconds += r.factor_seconds;
}
}  // namespace

void SolverTotals::add(const NewtonReport& r) {
  add_counts(*this, r);
}
void SolverTotals::add(const SolverTotals& t) {
  add_counts(*this, t);
}

std::vector<std::pair<std::string, double>> SolverTotals::rows() const {
  return {{"newton_iterations", double(iterations)},
          {"factorisations", double(factorisations)},
          {"lu_factorisations", double(lu_factorisations)},
          {"shifted_factorisations", double(shifted_factorisations)},
          {"cg_iterations", double(cg_iterations)},
          {"assembly_s", assembly_seconds},
          {"linear_solve_s", solve_seconds},
          {"factorisation_s", factor_seconds}};
}

bool StaticSolver::factorise(const BlockMatrix& K, double shift, NewtonReport& report, Form form) {
  ++factorisation_count_;
  ++report.factorisations;
  const Stopwatch start;
  bool positive = false;
  if (form == Form::lu) {
    ++report.lu_factorisations;
    factor_ = Factor::none;
    lu_.factorize(K.matrix());
    report.factor_seconds += start.seconds();
    return true;
  }
  factor_ = Factor::condensed;
  if (form != Form::condensed && options_.saddle_point && K.has_patch_terms()) {
    const auto& M = K.saddle_point();
    const bool single = form == Form::preferred && options_.single_precision_factor;
    auto r = ldl_.factorize(M, shift, K.free_dofs(), single);
    if (r.breakdown && single) {
      spdlog::debug("the single-precision LDL' met a vanishing pivot: in double precision");
      r = ldl_.factorize(M, shift, K.free_dofs(), false);
    }
    if (!r.breakdown) {
      factor_ = Factor::saddle_point;
      positive = r.negative_pivots == K.saddle_point_negative_terms();
    } else {
      spdlog::debug(
          "the saddle-point LDL' met a vanishing pivot: Cholesky of the condensed tangent");
    }
  }
  if (factor_ == Factor::condensed) positive = cholesky_.try_factorize(K.matrix(), shift);
  report.factor_seconds += start.seconds();
  return positive;
}

Eigen::VectorXd StaticSolver::factor_solve(const Eigen::VectorXd& b) const {
  if (factor_ != Factor::saddle_point) return cholesky_.solve(b);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(ldl_.size());
  e.head(b.size()) = b;
  // In single (where the CPU has it, half) precision: factor_solve only preconditions CG (on an
  // old factor, or refining a fresh one), which makes up the accuracy.
  return ldl_.solve_single(e).head(b.size());
}

Eigen::VectorXd StaticSolver::solve_tangent(const Eigen::VectorXd& rhs,
                                            const std::vector<LowRankTerm>& low_rank,
                                            NewtonReport& report, double tolerance, int iteration,
                                            bool precise) {
  const Stopwatch start;
  if (tolerance <= 0) tolerance = options_.cg_tolerance;
  const BlockMatrix& K = problem_.matrix();
  // CG on (K + shift I + low rank) dx = rhs, preconditioned by the last factor (the low-rank
  // terms by Woodbury on it), from dx = 0; false if it does not reach the tolerance in
  // `iterations` or meets negative curvature. Negative curvature of K itself (p' K p < 0,
  // which p' (K + low rank) p < 0 proves when no low-rank weight is negative) sets
  // `indefinite`: K's own factorisation cannot be positive definite, nor K + tau I unless
  // tau > -p' K p / p' p (`least_shift`).
  bool indefinite = false;
  double least_shift = 0;
  const bool low_rank_positive =
      std::all_of(low_rank.begin(), low_rank.end(), [](const LowRankTerm& t) { return t.w >= 0; });
  auto cg = [&](double tol, int iterations, double shift, Eigen::VectorXd& x) {
    // The factor's low-rank basis, kept while the factor is and the terms' vectors move less
    // than a tenth (the beat's cavity gradients from one Newton iteration to the next): two
    // triangular solves saved per call.
    bool current = basis_factor_ == factorisation_count_ && basis_.u.size() == low_rank.size();
    for (std::size_t i = 0; current && i < low_rank.size(); ++i)
      current = (low_rank[i].u - basis_.u[i]).norm() <= 0.1 * low_rank[i].u.norm();
    if (!current) {
      make_basis([&](const Eigen::VectorXd& b) { return factor_solve(b); }, low_rank, basis_);
      basis_factor_ = factorisation_count_;
    }
    const LowRankSolve pre(basis_, low_rank);
    auto precondition = [&](const Eigen::VectorXd& r) {
      Eigen::VectorXd z = factor_solve(r);
      pre.correct(z);
      return z;
    };
    const double bnorm = rhs.norm();
    x = Eigen::VectorXd::Zero(rhs.size());
    if (bnorm == 0) return true;
    Eigen::VectorXd r = rhs, z = precondition(r), p = z;
    double rz = r.dot(z);
    for (int k = 0; k < iterations; ++k) {
      Eigen::VectorXd Ap = K.multiply(p) + shift * p;
      pre.apply(p, Ap);
      const double pAp = p.dot(Ap);
      if (!(pAp > 0)) {
        indefinite = shift == 0 && low_rank_positive;
        if (indefinite) least_shift = -pAp / p.squaredNorm();
        return false;
      }
      const double a = rz / pAp;
      x += a * p;
      r -= a * Ap;
      ++report.cg_iterations;
      if (r.norm() <= tol * bnorm) return true;
      z = precondition(r);
      const double rz_next = r.dot(z);
      p = z + (rz_next / rz) * p;
      rz = rz_next;
    }
    return false;
  };
  Eigen::VectorXd dx;
  // The tangent changes little from one Newton iteration (and load step) to the next: CG
  // preconditioned by the last unshifted factor usually solves the new system in a few
  // triangular solves, far cheaper than a factorisation on fine meshes. Negative curvature
  // or slow convergence sends it back to a fresh factorisation.
  if (problem_.symmetric() && reusable_factor_ && options_.reuse_iterations > 0 &&
      cg(tolerance, options_.reuse_iterations, 0, dx)) {
    report.solve_seconds += start.seconds();
    return dx;
  }
  bool done = false;
  reusable_factor_ = false;
  // A fresh factor's solution, by CG on it when the factor is the saddle point's: without
  // pivoting its LDL' solves to about 1e-7 relative (the pressures' scale is K, the rest's C),
  // and one or two CG iterations take that to options_.cg_tolerance. If they do not, the
  // condensed tangent's Cholesky takes over.
  auto solve_with = [&](const auto& solver) {
    LowRankBasis basis;
    make_basis([&](const Eigen::VectorXd& b) { return solver.solve(b); }, low_rank, basis);
    const LowRankSolve lr(basis, low_rank);
    dx = solver.solve(rhs);
    lr.correct(dx);
  };
  auto solve_fresh = [&](double shift) {
    if (factor_ == Factor::saddle_point) {
      const int iterations = ldl_.single() ? kSingleRefinementIterations : kRefinementIterations;
      if (cg(options_.cg_tolerance, iterations, shift, dx)) return true;
      spdlog::debug("CG on the fresh {} saddle-point factor did not converge: {}",
                    ldl_.single() ? "single-precision" : "double-precision",
                    ldl_.single() ? "in double precision" : "Cholesky");
      return false;
    }
    solve_with(cholesky_);
    return true;
  };
  // K + shift I factorised and solved: false if it is not positive definite. A fresh factor CG
  // cannot refine is replaced by a more accurate one: the single-precision LDL' by the double,
  // that by the condensed tangent's Cholesky (which solves directly).
  auto factorise_and_solve = [&](double shift) {
    if (!factorise(K, shift, report, precise ? Form::saddle_point_double : Form::preferred))
      return false;
    while (!solve_fresh(shift))
      if (!factorise(K, shift, report, ldl_.single() ? Form::saddle_point_double : Form::condensed))
        return false;
    return true;
  };
  if (problem_.symmetric()) {
    // Proven indefinite: straight to the shifts (a factorisation saved).
    if (!indefinite && factorise_and_solve(0)) {
      done = true;
      reusable_factor_ = true;
    } else {
      // Not positive definite (the cavity pressure's -p d2V/dx2 can outweigh a soft wall far
      // from equilibrium): the shifted tangent K + tau I (Levenberg-Marquardt) still gives a
      // descent direction for the energy, where LU would give a saddle's Newton step. In a
      // load step's Newton iteration k, tau starts from the shift that iteration k of the last
      // such search settled on: a step's first iterations, from its predictor, need much
      // larger shifts than its last (problem 2: about 200 and 20 N/m), and consecutive steps
      // alike. Else from a tenth of the last shift that worked (the beat's solves, which have
      // no iteration number: from that shift itself; in the 80k beat's ejection a search from
      // a tenth of it failed first 13 times in 16, each failure a factorisation), and at least
      // CG's bound.
      const double d = K.diagonal().cwiseAbs().maxCoeff();
      const bool at_iteration = iteration >= 0;
      if (at_iteration && iteration_shift_.size() <= std::size_t(iteration))
        iteration_shift_.resize(iteration + 1, 0.0);
      const double first = at_iteration && iteration_shift_[iteration] > 0
                               ? iteration_shift_[iteration]
                               : std::max(at_iteration ? 0.1 * shift_ : shift_, least_shift);
      for (double tau = std::max(1e-8 * d, first); tau < d && !done; tau *= 10) {
        spdlog::debug("iteration {}: indefinite tangent{}, factorising with shift {:.3g} N/m",
                      iteration, indefinite ? " (negative curvature in CG)" : "", tau);
        if (factorise_and_solve(tau)) {
          done = true;
          shift_ = tau;
          if (at_iteration) iteration_shift_[iteration] = tau;
          ++report.shifted_factorisations;
        }
      }
    }
  }
  if (!done) {
    // Non-symmetric (open-face follower loads), or a shift did not help: LU.
    factorise(K, 0, report, Form::lu);
    solve_with(lu_);
  }
  report.solve_seconds += start.seconds();
  return dx;
}

double StaticSolver::load_scale() {
  if (load_scale_ < 0) {
    Eigen::VectorXd R;
    const Points& X = problem_.solid().reference();
    problem_.evaluate(X, 0.0, &R, false);
    const double r0 = problem_.matrix().restrict(R).norm();
    problem_.evaluate(X, 1.0, &R, false);
    load_scale_ = std::max(r0, problem_.matrix().restrict(R).norm());
  }
  return load_scale_;
}

double StaticSolver::forcing(const std::vector<double>& residuals, double target,
                             double forcing_max) {
  if (forcing_max <= 0) return options_.cg_tolerance;
  // Eisenstat and Walker (1996), choice 2 with gamma 0.9 and exponent 2, and their safeguard
  // against a sudden drop; not tighter than the last step needs, capped by forcing_max.
  const double r = residuals.back();
  double eta = forcing_max;
  if (residuals.size() >= 2) {
    const double ratio = r / residuals[residuals.size() - 2];
    eta = 0.9 * ratio * ratio;
    const double safeguard = 0.9 * forcing_ * forcing_;
    if (safeguard > 0.1) eta = std::max(eta, safeguard);
  }
  eta = std::max(eta, 0.5 * target / r);
  forcing_ = std::max(std::min(eta, forcing_max), options_.cg_tolerance);
  return forcing_;
}

NewtonReport StaticSolver::newton(Points& x, double lambda) {
  return iterate(x, lambda, options_.forcing_max);
}

NewtonReport StaticSolver::iterate(Points& x, double lambda, double forcing_max) {
  NewtonReport report;
  const double floor =
      std::max(options_.load_tolerance * load_scale(), options_.absolute_tolerance);
  BlockMatrix& K = problem_.matrix();
  Eigen::VectorXd Rfull;
  auto start = Stopwatch();
  double energy = problem_.evaluate(x, lambda, &Rfull, true);
  report.assembly_seconds += start.seconds();
  if (!std::isfinite(energy)) return report;
  Eigen::VectorXd R = K.restrict(Rfull);
  const double r0 = R.norm();
  // What round-off leaves of a residual: 100 eps (largest stiffness) (largest coordinate).
  const double roundoff = 100 * std::numeric_limits<double>::epsilon() *
                          K.diagonal().cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff();
  double e0 = 0, last_energy_norm = kInf;
  Points trial = x;
  for (int it = 0;; ++it) {
    const double r = R.norm();
    report.residuals.push_back(r);
    const bool relative = r <= options_.residual_tolerance * r0 &&
                          (it == 0 || last_energy_norm <= options_.energy_tolerance * e0);
    // Within ten times the round-off estimate, a Newton iteration that no longer gains has
    // met the floor: the estimate is a rule of thumb, and which ulps a solve's kernels round
    // decides whether the last iterations land just above it or just below (the cantilever
    // test's 10 nm vibration: 3.6e-14 N for ten iterations against 1.5e-14).
    const bool at_floor = it >= 4 && r <= 10 * std::max(floor, roundoff) &&
                          r >= 0.5 * report.residuals[report.residuals.size() - 4];
    if (relative || r <= std::max(floor, roundoff) || at_floor) {
      report.converged = true;
      report.iterations = it;
      break;
    }
    if (it == options_.max_iterations) {
      report.iterations = it;
      break;
    }
    if (it > 0) {
      // The tangent at the accepted state, assembled only now that another iteration is due
      // (its residual came with the line search).
      start = Stopwatch();
      problem_.evaluate(x, lambda, nullptr, true);
      report.assembly_seconds += start.seconds();
    }
    // Round-off is no target to aim at loosely: a step must land below it.
    const double eta =
        forcing(report.residuals, std::max(options_.residual_tolerance * r0, floor), forcing_max);
    const Eigen::VectorXd dx = K.extend(linear_solve(-R, report, eta, it, forcing_max <= 0));
    const Eigen::VectorXd dx_free = K.restrict(dx);
    // s(alpha) = dx . R(x + alpha dx), the energy's slope along dx for conservative problems;
    // s(0) < 0 for a descent direction.
    const double s0 = R.dot(dx_free);
    last_energy_norm = std::abs(s0);
    if (it == 0) e0 = last_energy_norm;
    double trial_energy = kInf, s = 0;
    Eigen::VectorXd trial_R;
    auto try_step = [&](double a) {
      for (int n = 0; n < x.cols(); ++n) trial.col(n) = x.col(n) + a * dx.segment<3>(3 * n);
      start = Stopwatch();
      trial_energy = problem_.evaluate(trial, lambda, &Rfull, false);
      report.assembly_seconds += start.seconds();
      if (!std::isfinite(trial_energy)) return false;
      trial_R = K.restrict(Rfull);
      s = trial_R.dot(dx_free);
      return true;
    };
    // Halve the step while it inverts an element; then the line search of nonlinear finite
    // element codes (Crisfield 1991, FEBio): secant steps towards s(alpha) = 0 while
    // |s(alpha)| > 0.8 |s(0)|, within (0, 1]. It needs no energy, so it also serves the
    // non-conservative follower loads.
    double alpha = 1;
    int halvings = 0;
    while (!try_step(alpha) && ++halvings <= 20) alpha *= 0.5;
    if (halvings > 20) {
      report.iterations = it + 1;
      break;
    }
    double best_alpha = alpha, best_s = s;
    Points best = trial;
    Eigen::VectorXd best_R = trial_R;
    double best_energy = trial_energy;
    for (int k = 0; k < 6 && std::abs(best_s) > 0.8 * std::abs(s0); ++k) {
      double next = (s0 != s) ? alpha * s0 / (s0 - s) : alpha;
      if (!(next > 0) || next >= 1) break;  // the root is beyond the full step: keep it
      next = std::max(next, 0.1 * alpha);
      alpha = next;
      if (!try_step(alpha)) break;
      if (std::abs(s) < std::abs(best_s)) {
        best_alpha = alpha, best_s = s, best = trial, best_R = trial_R, best_energy = trial_energy;
      }
    }
    // A conservative problem must also go down in energy (Armijo), which the secant search
    // alone does not ensure far from equilibrium; halve until it does. Not near the floor:
    // there the decrease the step promises (dx . R, ~1e-18 J) is below what the energy, a sum
    // over the cells, resolves, and a step refused for round-off stalls Newton.
    if (problem_.conservative() && s0 < 0 && r > 100 * floor) {
      const double slack = 1e-13 * std::abs(energy);
      for (int k = 0; k < 20 && !(best_energy <= energy + 1e-4 * best_alpha * s0 + slack); ++k) {
        best_alpha *= 0.5;
        if (!try_step(best_alpha)) continue;
        best_s = s, best = trial, best_R = trial_R, best_energy = trial_energy;
      }
    }
    spdlog::trace("line search: step {:.3g}, s {:.3e} -> {:.3e}", best_alpha, s0, best_s);
    trial = std::move(best);
    trial_R = std::move(best_R);
    trial_energy = best_energy;
    x = trial;
    energy = trial_energy;
    R = std::move(trial_R);
  }
  count(report);
  return report;
}

void StaticSolver::solve(
    Points& x, int steps,
    const std::function<void(double, const Points&, const NewtonReport&)>& on_step) {
  if (steps < 1) fail_input("load steps must be at least 1, not {}", steps);
  double lambda = 0, step = 1.0 / steps, last_step = 0;
  int cuts = 0;
  Points previous = x;
  while (lambda < 1 - 1e-12) {
    const double target = std::min(1.0, lambda + step);
    // Secant predictor from the last two converged states; the converged state itself if the
    // prediction inverts an element.
    Points trial = x;
    if (last_step > 0) {
      trial = x + (x - previous) * ((target - lambda) / last_step);
      if (!std::isfinite(problem_.evaluate(trial, target, nullptr, false))) trial = x;
    }
    const NewtonReport report = newton(trial, target);
    if (!report.converged) {
      if (++cuts > options_.max_step_cuts) {
        std::string history;
        for (double r : report.residuals) history += fmt::format(" {:.3e}", r);
        fail_runtime(
            "Newton did not converge at load factor {:.6g} (step {:.3g} after {} cuts); residual "
            "history (N):{}",
            target, step, cuts - 1, history);
      }
      step *= 0.5;
      if (spdlog::should_log(spdlog::level::debug)) {
        std::string history;
        for (double r : report.residuals) history += fmt::format(" {:.2e}", r);
        spdlog::debug("load factor {:.6g}: no convergence (residuals{}), step cut to {:.3g}",
                      target, history, step);
      }
      continue;
    }
    previous = x;
    x = trial;
    last_step = target - lambda;
    lambda = target;
    if (spdlog::should_log(spdlog::level::debug)) {
      std::string history;
      for (double r : report.residuals) history += fmt::format(" {:.2e}", r);
      spdlog::debug("load factor {:.6g}: {} iterations, residuals (N){}", lambda, report.iterations,
                    history);
    }
    if (on_step) on_step(lambda, x, report);
    if (cuts > 0 && report.iterations < 6) step = std::min(1.0 / steps, 2 * step);
  }
}

}  // namespace heart::mech
