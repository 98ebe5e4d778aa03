// The BCS active law alone (0-D, one fibre): isometric and isotonic twitches by the backward
// Euler step against an accurate ODE integration (RK4 at a step 100 times smaller than the
// explicit stability limit), the step's tangent against finite differences, and the Starling
// factor's derivative.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "heart/mech/bcs.h"

using namespace heart::mech;

namespace {

BcsParameters twitch_parameters() {
  BcsParameters p;
  p.sigma0 = 70e3;
  p.k0 = 60e3;
  p.E_s = 10e6;
  p.mu = 2.8e3;
  p.alpha = 0.5;
  p.k_atp = 10;
  p.k_rs = 20;
  return p;
}

constexpr double kTd = 0.05, kTr = 0.35, kEnd = 0.8;

// The fibre: the passive spring E_p e (0: isometric, e held at 0) and the load sigma_load.
struct Fibre {
  double E_p = 0, load = 0;
  bool isometric() const { return E_p == 0; }
};

// The exact ODE: y = (e_c, tau_c, k_c); the series balance gives de_c/dt, the fibre balance
// E_p e + E_s (e - e_c) = load gives e.
std::array<double, 3> rate(const BcsParameters& p, const Fibre& f, double t,
                           const std::array<double, 3>& y, double* e_out) {
  const bool on = t >= kTd && t <= kTr;
  const double up = on ? p.k_atp : 0, ua = on ? p.k_atp : p.k_rs;
  const double e = f.isometric() ? 0 : (f.load + p.E_s * y[0]) / (f.E_p + p.E_s);
  const double w = (p.E_s * (e - y[0]) - y[1]) / p.mu;
  const double n0 = starling(p, y[0]);
  const double a = ua + p.alpha * (std::sqrt(w * w + 0.05 * 0.05) - 0.05);  // bcs.h
  if (e_out) *e_out = e;
  return {w, -a * y[1] + w * y[2] + n0 * p.sigma0 * up, -a * y[2] + n0 * p.k0 * up};
}

// Fibre stress (isometric) or strain (isotonic) at the times t_k = k * sample.
std::vector<double> reference(const BcsParameters& p, const Fibre& f, double sample) {
  const double h = 2e-6;  // explicit limit about mu / E_s = 2.8e-4 s
  const int per = static_cast<int>(std::lround(sample / h));
  std::array<double, 3> y{0, 0, 0};
  std::vector<double> out;
  double t = 0;
  for (int k = 0; k * sample <= kEnd + 1e-12; ++k) {
    double e;
    rate(p, f, t, y, &e);
    out.push_back(f.isometric() ? p.E_s * (e - y[0]) : e);
    for (int i = 0; i < per; ++i, t += h) {
      auto add = [&](const std::array<double, 3>& k, double s) {
        return std::array<double, 3>{y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]};
      };
      const auto k1 = rate(p, f, t, y, nullptr),
                 k2 = rate(p, f, t + h / 2, add(k1, h / 2), nullptr);
      const auto k3 = rate(p, f, t + h / 2, add(k2, h / 2), nullptr),
                 k4 = rate(p, f, t + h, add(k3, h), nullptr);
      for (int j = 0; j < 3; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
  }
  return out;
}

// The same by bcs_step; the isotonic fibre balance solved by Newton with the step's tangent.
std::vector<double> backward_euler(const BcsParameters& p, const Fibre& f, double dt,
                                   int* newton_iterations = nullptr) {
  BcsState s;
  std::vector<double> out{f.isometric() ? 0.0 : f.load / (f.E_p + p.E_s)};
  double e = out[0];
  for (int k = 1; k * dt <= kEnd + 1e-12; ++k) {
    const BcsControl u = bcs_control(p, (k - 1) * dt, k * dt, kTd, kTr);
    BcsResult r = bcs_step(p, s, u, dt, e);
    if (!f.isometric()) {
      for (int it = 0; it < 30; ++it) {
        const double g = f.E_p * e + r.sigma - f.load;
        if (std::abs(g) < 1e-10 * (std::abs(f.load) + p.sigma0)) break;
        e -= g / (f.E_p + r.dsigma);
        r = bcs_step(p, s, u, dt, e);
        if (newton_iterations) ++*newton_iterations;
      }
    }
    s = r.state;
    out.push_back(f.isometric() ? r.sigma : e);
  }
  return out;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double max_error(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

void expect_first_order_convergence(const Fibre& fibre, double tolerance_at_1ms) {
  const BcsParameters p = twitch_parameters();
  const double dt = 2e-3;
  const auto ref = reference(p, fibre, dt);
  const double e1 = max_error(backward_euler(p, fibre, dt), ref) / max_abs(ref);
  const auto ref2 = reference(p, fibre, dt / 2);
  const double e2 = max_error(backward_euler(p, fibre, dt / 2), ref2) / max_abs(ref2);
  EXPECT_LT(e2, tolerance_at_1ms);
  std::printf("relative error %.3g at 2 ms, %.3g at 1 ms\n", e1, e2);
  // First order: halving dt halves the error (1.7-2.3 allows for the kinks of |de_c/dt|).
  EXPECT_GT(e1 / e2, 1.7);
  EXPECT_LT(e1 / e2, 2.3);
}

}  // namespace

TEST(Bcs, IsometricTwitchMatchesTheOde) {
  // dt E_s / mu = 7 at dt = 2 ms: Appendix A's explicit update would diverge.
  const BcsParameters p = twitch_parameters();
  const auto ref = reference(p, {}, 1e-3);
  EXPECT_GT(max_abs(ref), 0.3 * p.sigma0);               // a real twitch
  EXPECT_LT(std::abs(ref.back()), 0.02 * max_abs(ref));  // relaxed by the end
  expect_first_order_convergence({}, 0.005);
}

TEST(Bcs, IsotonicTwitchMatchesTheOde) {
  // A fibre preloaded by 5 kPa on a 50 kPa spring shortens under the active stress.
  const Fibre fibre{50e3, 5e3};
  const BcsParameters p = twitch_parameters();
  const auto ref = reference(p, fibre, 1e-3);
  const double shortest = *std::min_element(ref.begin(), ref.end());
  EXPECT_LT(shortest, ref.front() - 0.1);  // shortens by more than 0.1 in e_1D
  int iterations = 0;
  backward_euler(p, fibre, 1e-3, &iterations);
  EXPECT_LT(iterations, 4 * 800);  // the tangent makes the fibre balance converge fast
  expect_first_order_convergence(fibre, 0.025);
}

TEST(Bcs, TangentMatchesFiniteDifferences) {
  const BcsParameters p = twitch_parameters();
  for (const BcsState& s :
       {BcsState{0, 0, 0}, BcsState{-0.05, 20e3, 40e3}, BcsState{0.02, 5e3, 1e3}})
    for (const BcsControl& u :
         {bcs_control(p, 0.1, 0.108, kTd, kTr), bcs_control(p, 0.3, 0.36, kTd, kTr),
          bcs_control(p, 0.4, 0.408, kTd, kTr)})
      for (double e : {-0.1, -0.02, 0.0, 0.05}) {
        const double h = 1e-7, dt = 8e-3;
        const BcsResult r = bcs_step(p, s, u, dt, e);
        const double fd =
            (bcs_step(p, s, u, dt, e + h).sigma - bcs_step(p, s, u, dt, e - h).sigma) / (2 * h);
        EXPECT_NEAR(r.dsigma, fd, 1e-5 * p.E_s) << "e " << e;
        // The end state satisfies the series balance.
        EXPECT_NEAR(r.sigma, r.state.tau_c + p.mu * (r.state.e_c - s.e_c) / dt, 1e-6 * p.sigma0);
      }
}

TEST(Bcs, StarlingFactorAndControl) {
  const BcsParameters p;
  EXPECT_EQ(starling(p, -0.3), 0.0);  // l = 1.26 um
  EXPECT_EQ(starling(p, 0.15), 1.0);  // l = 2.28 um
  for (double e : {-0.1, -0.05, 0.0, 0.05}) {
    double d;
    starling(p, e, &d);
    EXPECT_NEAR(d, (starling(p, e + 1e-7) - starling(p, e - 1e-7)) / 2e-7, 1e-6);
  }
  // Half the step inside the action potential.
  const BcsControl u = bcs_control({.k_atp = 10, .k_rs = 20}, 0.0, 0.01, 0.005, 0.3);
  EXPECT_DOUBLE_EQ(u.u_plus, 5);
  EXPECT_DOUBLE_EQ(u.u_abs, 15);
  // Periodic: the same half step one beat later, and a long action potential of the beat
  // before still on.
  const BcsControl next = bcs_control({.k_atp = 10, .k_rs = 20}, 0.93, 0.94, 0.005, 0.3, 0.93);
  EXPECT_NEAR(next.u_plus, 5, 1e-9);
  const BcsControl late = bcs_control({.k_atp = 10, .k_rs = 20}, 0.95, 0.96, 0.5, 1.2, 0.93);
  EXPECT_NEAR(late.u_plus, 10, 1e-9);
}
