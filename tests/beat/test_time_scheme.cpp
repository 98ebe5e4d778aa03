// The beat's time schemes (heart/beat/time_scheme.h): BDF2 as a backward Euler step from a
// blended start is exact on quadratics at any step ratio, its error estimate vanishes on them,
// and the BCS control's window may reach into the next beat.
#include <gtest/gtest.h>

#include <cmath>

#include "heart/beat/time_scheme.h"
#include "heart/mech/bcs.h"

using namespace heart;

TEST(TimeScheme, Bdf2IsExactOnQuadraticsAtAnyStepRatio) {
  auto y = [](double t) { return 3 - 2 * t + 5 * t * t; };
  auto dy = [](double t) { return -2 + 10 * t; };
  for (double ratio : {0.5, 1.0, 2.0}) {
    const double h_prev = 0.01, h = ratio * h_prev, t0 = 0.3, t1 = t0 + h;
    const beat::StepWeights w = beat::step_weights(beat::TimeScheme::bdf2, h, h_prev);
    // y(t1) = y_0 + h_eff y'(t1), y_0 blended from y(t0) and y(t0 - h_prev).
    EXPECT_NEAR(w.start(y(t0), y(t0 - h_prev)) + w.h * dy(t1), y(t1), 1e-13) << ratio;
  }
  const beat::StepWeights one = beat::step_weights(beat::TimeScheme::bdf2, 0.01, 0.01);
  EXPECT_NEAR(one.now, 4.0 / 3, 1e-15);
  EXPECT_NEAR(one.before, -1.0 / 3, 1e-15);
  EXPECT_NEAR(one.h, 2.0 / 3 * 0.01, 1e-15);
  // Backward Euler, and BDF2's first step (no history).
  for (const auto& w : {beat::step_weights(beat::TimeScheme::backward_euler, 0.01, 0.01),
                        beat::step_weights(beat::TimeScheme::bdf2, 0.01, 0)}) {
    EXPECT_EQ(w.now, 1);
    EXPECT_EQ(w.before, 0);
    EXPECT_EQ(w.h, 0.01);
  }
}

TEST(TimeScheme, ErrorEstimateVanishesOnQuadraticsAndScalesAsTheCube) {
  const double t[3] = {0.0, 0.01, 0.03};
  auto quadratic = [](double s) { return 1 + s - 4 * s * s; };
  const double q[3] = {quadratic(t[0]), quadratic(t[1]), quadratic(t[2])};
  EXPECT_NEAR(beat::bdf2_error(t, q, 0.05, quadratic(0.05)), 0, 1e-15);
  // A cubic: y''' = 6, equal steps h: 2/7 h^3 y''' off the extrapolation.
  auto cubic = [](double s) { return s * s * s; };
  for (double h : {0.01, 0.02}) {
    const double tc[3] = {0, h, 2 * h}, c[3] = {cubic(0), cubic(h), cubic(2 * h)};
    EXPECT_NEAR(beat::bdf2_error(tc, c, 3 * h, cubic(3 * h)), 2.0 / 7 * 6 * h * h * h, 1e-15);
  }
}

TEST(TimeScheme, ControlWindowReachesIntoTheNextBeat) {
  mech::BcsParameters p;
  p.k_atp = 10;
  p.k_rs = 20;
  // Depolarised over [0, 0.3] s of each 1 s beat; a window [0.99, 1.01] centred on the end of
  // the beat sees half of it in the next beat.
  const mech::BcsControl u = mech::bcs_control(p, 0.99, 1.01, 0.0, 0.3, 1.0);
  EXPECT_NEAR(u.u_plus, 0.5 * p.k_atp, 1e-12);
  EXPECT_NEAR(u.u_abs, 0.5 * p.k_atp + 0.5 * p.k_rs, 1e-12);
}
