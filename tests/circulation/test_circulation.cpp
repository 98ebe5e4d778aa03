// The 0-D circulation: the discrete Windkessel against the analytic solution of eq. 12 under a
// prescribed flow, and the valve law's continuity, monotonicity and phases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "heart/circulation/ventricle_flow.h"

using namespace heart::circulation;

namespace {

WindkesselParameters aorta() {
  return {1e8, 1.0, 5e6, 1e6, 1e3};
}  // L large to test its terms

// Under q = q0 sin(w t) eq. 12 is tau P' + P - P_ve = A sin + B cos: exact solution.
double exact_pressure(const WindkesselParameters& p, double P0, double q0, double w, double t) {
  const double A = (p.R_p + p.Z_c - p.L * p.tau * w * w) * q0, B = (p.tau * p.Z_c + p.L) * w * q0;
  const double tw = p.tau * w, X = (A + tw * B) / (1 + tw * tw), Y = (B - tw * A) / (1 + tw * tw);
  return p.P_ve + X * std::sin(w * t) + Y * std::cos(w * t) +
         (P0 - p.P_ve - Y) * std::exp(-t / p.tau);
}

double max_windkessel_error(double dt) {
  const WindkesselParameters p = aorta();
  const double q0 = 3e-4, w = 2 * M_PI / 0.93, P0 = 10e3;
  WindkesselState s{P0, 0, q0 * w};  // q(0) = 0, q'(0) = q0 w
  double err = 0;
  for (int k = 1; k * dt <= 2.0 + 1e-12; ++k) {
    s = windkessel_advance(p, s, dt, q0 * std::sin(w * k * dt));
    err = std::max(err, std::abs(s.P - exact_pressure(p, P0, q0, w, k * dt)));
  }
  return err;
}

}  // namespace

TEST(Windkessel, ConvergesAtFirstOrderToTheAnalyticSolution) {
  const double e1 = max_windkessel_error(7.75e-3 / 4), e2 = max_windkessel_error(7.75e-3 / 8);
  EXPECT_LT(e2, 0.01 * 10e3);  // under 1% of the pressure scale at dt = 1 ms
  EXPECT_NEAR(e1 / e2, 2.0, 0.2);
}

TEST(Windkessel, SteadyFlowGivesTheResistanceSum) {
  // At steady flow the pressure settles at P_ve + (R_p + Z_c) q, whatever L and dt; the
  // paper's printed expression would add about 2 L tau / dt^2.
  const WindkesselParameters p = aorta();
  WindkesselState s{0, 1e-4, 0};
  for (int k = 0; k < 4000; ++k) s = windkessel_advance(p, s, 7.75e-3, 1e-4);
  EXPECT_NEAR(s.P, p.P_ve + (p.R_p + p.Z_c) * 1e-4, 1e-6 * s.P);
}

TEST(VentricleFlow, OutflowIsContinuousAndIncreasingAcrossThePhases) {
  VentricleCirculation c;
  c.valves = {1e-6, 2e-6, 1e-10, 3e-10};
  c.windkessel = aorta();
  c.atrium = {0.8e3, 1.6e3, 0.8, 0.9, 0.02};
  for (Phase start : {Phase::iso_contraction, Phase::ejection}) {
    VentricleState s{{10e3, 0, 0}, start};
    const double dt = 7.75e-3, t = 0.1;
    double last_q = -1e9, last_dq = 0;
    Phase last = Phase::filling;
    int changes = 0;
    for (double P = 0; P < 20e3; P += 10) {
      const Outflow o = ventricle_outflow(c, s, P, t, dt);
      EXPECT_GT(o.q, last_q);
      // Continuous: no jump beyond the steeper side's slope.
      if (last_q > -1e9) {
        EXPECT_LE(o.q - last_q, 10 * std::max(o.dq, last_dq) * (1 + 1e-9));
      }
      changes += o.phase != last;
      last_q = o.q, last_dq = o.dq, last = o.phase;
      // dq matches a finite difference inside each phase.
      const Outflow hi = ventricle_outflow(c, s, P + 1e-3, t, dt);
      if (hi.phase == o.phase) {
        EXPECT_NEAR((hi.q - o.q) / 1e-3, o.dq, 1e-6 * o.dq);
      }
    }
    EXPECT_EQ(changes, 2);  // filling -> isovolumetric -> ejection, once each
    const Outflow eject = ventricle_outflow(c, s, 15e3, t, dt);
    EXPECT_EQ(eject.phase, Phase::ejection);
    EXPECT_GT(eject.q_ar, 0);
    EXPECT_EQ(ventricle_outflow(c, s, 5e3, t, dt).phase,
              start == Phase::ejection ? Phase::iso_relaxation : Phase::iso_contraction);
  }
}

TEST(VentricleFlow, AtrialKick) {
  const AtrialParameters a{0.8e3, 1.6e3, 0.75, 0.88, 0.015};
  EXPECT_NEAR(atrial_pressure(a, 0.0), 0.8e3, 1e-3);
  EXPECT_NEAR(atrial_pressure(a, 0.815), 1.6e3, 25);  // 2 S(4.3) - 1 of the way up
  EXPECT_NEAR(atrial_pressure(a, 0.93), 0.8e3, 30);
  EXPECT_EQ(phase_name(Phase::iso_relaxation), "iso_relaxation");
}
