// Backward Euler dynamics against the exact solution of its own linearisation: a cantilever
// started in its first mode (small amplitude) oscillates at that mode's frequency, with the
// backward Euler phase and amplitude errors, which are known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <memory>

#include "heart/mech/mechanics.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;
using namespace heart::mech;

TEST(Dynamics, CantileverModeHasTheBackwardEulerFrequencyAndDecay) {
  const auto beam = phantom::land_beam(0.5e-3);
  const TetMesh& m = beam.mesh;
  Constraints cons;
  cons.fixed.assign(3 * m.points.cols(), 0);
  const auto& tag = beam.surfaces.cell_data.at("tag").values;
  const auto& id = beam.surfaces.point_data.at("mesh_point_id").values;
  for (std::size_t f = 0; f < beam.surfaces.triangles.size(); ++f)
    if (tag[f] == 1)
      for (int v : beam.surfaces.triangles[f])
        for (int i = 0; i < 3; ++i) cons.fixed[3 * static_cast<int>(id[v]) + i] = 1;
  const Solid solid(m, std::make_shared<MooneyRivlin>(2e3, 0), {}, {VolumeTreatment::nodal, 2e5});
  Mechanics problem(solid, cons, {}, {});
  // The first mode of K phi = w^2 M phi at rest (dense; M lumped and diagonal).
  Eigen::VectorXd R;
  problem.evaluate(m.points, 1.0, &R, true);
  const Eigen::MatrixXd K(problem.matrix().matrix());
  const std::vector<double> mass = lumped_mass(m, 1000);
  Eigen::VectorXd Mfull(3 * m.points.cols());
  for (Eigen::Index n = 0; n < m.points.cols(); ++n) Mfull.segment<3>(3 * n).setConstant(mass[n]);
  const Eigen::VectorXd M = problem.matrix().restrict(Mfull);
  const Eigen::VectorXd s = M.cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s.asDiagonal() * K * s.asDiagonal());
  const double w = std::sqrt(es.eigenvalues()[0]);
  const Eigen::VectorXd phi = s.asDiagonal() * es.eigenvectors().col(0);  // phi' M phi = 1
  // Start at q = amplitude along phi, at rest; step with dt = T / 100.
  const double amplitude = 1e-8 / phi.cwiseAbs().maxCoeff();  // 10 nm at most
  const double T = 2 * M_PI / w, dt = T / 100;
  Inertia in;
  in.mass = mass;
  in.dt = dt;
  in.x_n = m.points;
  const Eigen::VectorXd u0 = problem.matrix().extend(amplitude * phi);
  for (Eigen::Index n = 0; n < m.points.cols(); ++n) in.x_n.col(n) += u0.segment<3>(3 * n);
  in.v_n = Points::Zero(3, m.points.cols());
  NewtonOptions opts;
  opts.residual_tolerance = 1e-12;
  StaticSolver solver(problem, opts);
  auto modal = [&](const Points& x) {
    Eigen::VectorXd u(3 * x.cols());
    for (Eigen::Index n = 0; n < x.cols(); ++n) u.segment<3>(3 * n) = x.col(n) - m.points.col(n);
    return phi.dot(M.asDiagonal() * problem.matrix().restrict(u));
  };
  std::vector<double> q = {modal(in.x_n)};
  for (int step = 0; step < 150; ++step) {
    Points x = in.x_n;
    solver.dynamic_step(x, in);
    in.v_n = (x - in.x_n) / dt;
    in.x_n = x;
    q.push_back(modal(x));
  }
  // Backward Euler on q'' = -w^2 q is q_{k+1} (1 + w^2 dt^2) = 2 q_k - q_{k-1}, with
  // eigenvalues z = 1 / (1 -+ i w dt): frequency atan(w dt) / dt, and each step scales the
  // amplitude by 1 / sqrt(1 + (w dt)^2).
  const double wh = std::atan(w * dt) / dt;
  // The discrete solution of that recurrence, q_k = c1 z^k + c2 conj(z)^k, started at rest:
  // (1 + w^2 dt^2) q_1 = q_0.
  const std::complex<double> z = 1.0 / std::complex<double>(1, -w * dt);
  auto exact = [&](int k) {
    const std::complex<double> zk = std::pow(z, k), zbk = std::pow(std::conj(z), k);
    const double q1 = amplitude / (1 + w * w * dt * dt);
    const std::complex<double> c1 = (q1 - std::conj(z) * amplitude) / (z - std::conj(z));
    const std::complex<double> c2 = amplitude - c1;
    return std::real(c1 * zk + c2 * zbk);
  };
  double worst = 0;
  for (int k = 0; k <= 150; ++k) worst = std::max(worst, std::abs(q[k] - exact(k)));
  EXPECT_LT(worst, 2e-3 * amplitude) << "w " << w << " rad/s, discrete " << wh;
  EXPECT_LT(std::abs(q[100]), amplitude);  // backward Euler damps
}
