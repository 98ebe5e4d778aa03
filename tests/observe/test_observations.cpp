#include <gtest/gtest.h>

#include <cmath>

#include "heart/core/units.h"
#include "heart/observe/observations.h"
#include "heart/phantom/beating.h"

using namespace heart;

TEST(Observations, AnalyticBeatCurve) {
  // The phantom's beat law: V = V0 f(t). Its observations are known in closed form:
  // V_min = V0 (1 - ef); q_max at mid-ejection = ef V0 pi / (2 * 0.30 T);
  // q_min at mid rapid filling = -0.75 ef V0 pi / (2 * 0.20 T).
  phantom::BeatLaw law;
  const double V0 = 125 * units::mL, T = law.period, pi = std::acos(-1.0);
  for (int n : {30, 300}) {
    Curve c;
    for (int k = 0; k < n; ++k)
      c.t.push_back(k * T / n), c.v.push_back(V0 * law.fraction(c.t.back()));
    c.period = T;
    const Observations o = observe(flow_curve(c, {}));
    const double q_max = law.ef * V0 * pi / (2 * 0.30 * T);
    const double q_min = -0.75 * law.ef * V0 * pi / (2 * 0.20 * T);
    EXPECT_NEAR(o.v_min, V0 * (1 - law.ef), 1e-12);
    EXPECT_NEAR(o.edv, V0, 1e-12);
    EXPECT_NEAR(o.ef, law.ef, 1e-12);
    // Inside a cosine ramp of angular rate w, a central difference with step h gives the exact
    // slope times sin(w h) / (w h): with 30 frames that is 2% low at mid-ejection (a frame
    // falls there) and 4.5% low in rapid filling, the bias --resample-frames keeps equal for
    // data and simulation.
    const double h = T / n;
    auto sinc = [](double x) { return std::sin(x) / x; };
    const double w_ej = pi / (0.30 * T), w_fill = pi / (0.20 * T);
    EXPECT_NEAR(o.q_max / (q_max * sinc(w_ej * h)), 1.0, 1e-9) << n;
    const int k = static_cast<int>(std::lround(0.53 * n));  // frame nearest mid-filling
    const double u = (static_cast<double>(k) / n - 0.43) / 0.20;
    EXPECT_NEAR(o.q_min / (q_min * std::sin(pi * u) * sinc(w_fill * h)), 1.0, 1e-9) << n;
  }
}

TEST(Observations, SmoothingWithHarmonicsOnASinusoid) {
  // V = 100 - 30 cos(w t) mL: V_min = 70 mL at t = 0, q = -30 w sin(w t): q_max = -q_min = 30 w.
  const double T = 1.0, w = 2 * std::acos(-1.0) / T;
  Curve c;
  for (int k = 0; k < 20; ++k)
    c.t.push_back(k * T / 20), c.v.push_back((100 - 30 * std::cos(w * c.t.back())) * units::mL);
  c.period = T;
  const Observations o = observe(flow_curve(c, {std::nullopt, 3}));
  EXPECT_NEAR(o.v_min / units::mL, 70, 1e-9);
  EXPECT_NEAR(o.q_max / units::mL, 30 * w, 1e-7);
  EXPECT_NEAR(o.q_min / units::mL, -30 * w, 1e-7);
  // Without smoothing the central difference gives 30 w sin(w h) / (w h).
  const Observations d = observe(flow_curve(c, {}));
  const double h = T / 20;
  EXPECT_NEAR(d.q_max / units::mL, 30 * std::sin(w * h) / h, 1e-9);
}
