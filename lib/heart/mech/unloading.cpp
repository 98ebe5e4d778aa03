#include "heart/mech/unloading.h"

#include <spdlog/spdlog.h>

#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>

#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::mech {
namespace {

bool positively_oriented(const Points& X, const std::vector<Tetrahedron>& tets) {
  for (const auto& t : tets)
    if (!(signed_volume(X, t) > 0)) return false;
  return true;
}

std::string history(const UnloadReport& r) {
  std::string h;
  for (double d : r.residuals) h += fmt::format(" {:.3g}", d / units::mm);
  return h;
}

Eigen::Matrix3d edges(const Points& x, const Tetrahedron& t) {
  Eigen::Matrix3d e;
  for (int i = 0; i < 3; ++i) e.col(i) = x.col(t[i + 1]) - x.col(t[0]);
  return e;
}

}  // namespace

void pull_back_fibres(TetMesh& at_reference, const Points& x) {
  const auto it = at_reference.cell_data.find("fibre");
  if (it == at_reference.cell_data.end()) return;
  auto& f = it->second.values;
  if (it->second.components != 3 || f.size() != 3 * at_reference.tets.size()) return;
  for (std::size_t c = 0; c < at_reference.tets.size(); ++c) {
    const Tetrahedron& t = at_reference.tets[c];
    // F = dx dX^-1, so F^-1 f = dX dx^-1 f.
    const Eigen::Vector3d a(f[3 * c], f[3 * c + 1], f[3 * c + 2]);
    const Eigen::Vector3d b =
        (edges(at_reference.points, t) * edges(x, t).inverse() * a).normalized();
    for (int i = 0; i < 3; ++i) f[3 * c + i] = b[i];
  }
}

Points unload(const Points& target, const Points& start, const std::vector<Tetrahedron>& tets,
              const LoadMap& load, const UnloadOptions& options, UnloadReport& report) {
  const Stopwatch clock;
  if (start.cols() != target.cols()) fail_input("unload: the start does not fit the target");
  if (!positively_oriented(start, tets))
    fail_input("unload: the starting reference has inverted or degenerate cells");
  const Eigen::Index n = target.size();
  auto flat = [](const Points& p) { return Eigen::Map<const Eigen::VectorXd>(p.data(), p.size()); };
  Points X = start;
  Points x = load(X, nullptr);
  Points r = target - x;
  // Anderson's history: the last differences of the residuals r_k and of g_k = X_k + r_k.
  std::vector<Eigen::VectorXd> dR, dG;
  Eigen::VectorXd r_old, g_old;
  int growing = 0;
  for (int k = 0;; ++k) {
    Eigen::Index worst = 0;
    const double d = r.colwise().norm().maxCoeff(&worst);
    report.residuals.push_back(d);
    const Eigen::Vector3d at = target.col(worst) / units::mm;
    spdlog::info(
        "unload iteration {}: largest distance to the loaded geometry {:.4g} mm (node {} at "
        "({:.1f}, {:.1f}, {:.1f}) mm)",
        k, d / units::mm, worst, at.x(), at.y(), at.z());
    if (d <= options.tolerance) break;
    if (k == options.max_iterations)
      fail_runtime(
          "the unloading did not converge in {} iterations (tolerance {:.3g} mm); largest "
          "distance (mm) per iteration:{}",
          k, options.tolerance / units::mm, history(report));
    if (k > 0 && d > report.residuals[k - 1]) {
      if (++growing == 3)
        fail_runtime(
            "the unloading diverges (the distance grew three iterations in a row: the loads "
            "may be too large for this material to have held this shape); largest distance "
            "(mm) per iteration:{}",
            history(report));
    } else {
      growing = 0;
    }
    const Eigen::VectorXd rk = flat(r), gk = flat(X) + rk;
    if (k > 0) {
      dR.push_back(rk - r_old);
      dG.push_back(gk - g_old);
      if (static_cast<int>(dR.size()) > options.memory) {
        dR.erase(dR.begin());
        dG.erase(dG.begin());
      }
    }
    r_old = rk;
    g_old = gk;
    // Anderson: X_{k+1} = g_k - dG gamma, gamma minimising |r_k - dR gamma| (the secant
    // approximation of the residual's Jacobian over the last updates); no history: g_k.
    Eigen::VectorXd next = gk;
    if (!dR.empty()) {
      Eigen::MatrixXd A(n, dR.size()), B(n, dG.size());
      for (std::size_t j = 0; j < dR.size(); ++j) A.col(j) = dR[j], B.col(j) = dG[j];
      const Eigen::VectorXd gamma = A.colPivHouseholderQr().solve(rk);
      next -= B * gamma;
    }
    Points X_next = Eigen::Map<const Points>(next.data(), 3, target.cols());
    // An update that inverts a cell falls back to the plain step, halved until none does.
    double omega = 1;
    for (int cut = 0; !positively_oriented(X_next, tets); ++cut) {
      if (cut == 10)
        fail_runtime(
            "every reference update of iteration {} inverts a cell; largest distance (mm) per "
            "iteration:{}",
            k, history(report));
      if (!dR.empty()) {
        dR.clear();
        dG.clear();
      } else {
        omega *= 0.5;
      }
      X_next = X + omega * r;
    }
    // The loaded state of the new reference starts from the last one carried by the update.
    const Points guess = x + (X_next - X);
    X = std::move(X_next);
    x = load(X, &guess);
    r = target - x;
    ++report.iterations;
  }
  report.seconds = clock.seconds();
  return X;
}

}  // namespace heart::mech
