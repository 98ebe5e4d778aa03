#include <gtest/gtest.h>

#include <cmath>

#include "heart/observe/curve.h"

using namespace heart;

namespace {
constexpr double kPi = 3.14159265358979323846;
// V(t) = 100 + 20 cos(w t) + 5 sin(2 w t), T = 0.9 s
double V(double t) {
  return 100 + 20 * std::cos(2 * kPi * t / 0.9) + 5 * std::sin(4 * kPi * t / 0.9);
}
double dV(double t) {
  const double w = 2 * kPi / 0.9;
  return -20 * w * std::sin(w * t) + 10 * w * std::cos(2 * w * t);
}
Curve sampled(int n, bool periodic) {
  Curve c;
  const int m = periodic ? n : n + 1;  // a non-periodic curve includes t = T
  for (int k = 0; k < m; ++k) c.t.push_back(0.9 * k / n), c.v.push_back(V(c.t.back()));
  if (periodic) c.period = 0.9;
  return c;
}
double max_error(const Curve& c, const std::vector<double>& q) {
  double e = 0;
  for (std::size_t i = 0; i < q.size(); ++i) e = std::max(e, std::abs(q[i] + dV(c.t[i])));
  return e;
}
}  // namespace

TEST(Curve, CentralDifferencesConvergeSecondOrder) {
  for (bool periodic : {true, false}) {
    double previous = 0;
    for (int n : {30, 60, 120, 240}) {
      const Curve c = sampled(n, periodic);
      const double e = max_error(c, outflow(c));
      if (previous > 0) {
        EXPECT_NEAR(previous / e, 4.0, 0.6) << n << " periodic " << periodic;
      }
      previous = e;
    }
  }
}

TEST(Curve, FourierFitIsExactForATrigonometricCurve) {
  const Curve c = sampled(30, true);
  const FourierSeries f = fit_fourier(c, 4);
  for (double t : {0.0, 0.123, 0.5, 0.877}) {
    EXPECT_NEAR(f.value(t), V(t), 1e-9);
    EXPECT_NEAR(f.derivative(t), dV(t), 1e-7);
  }
}

TEST(Curve, ResampleFramesOfAFineCurve) {
  Curve fine;
  for (int k = 0; k <= 1200; ++k)
    fine.t.push_back(0.9 * k / 1200), fine.v.push_back(V(fine.t.back()));
  const Curve frames = resample_frames(fine, 30);  // non-periodic fine curve over [0, T]
  ASSERT_EQ(frames.t.size(), 30u);
  EXPECT_DOUBLE_EQ(*frames.period, 0.9);
  for (std::size_t k = 0; k < 30; ++k) {
    EXPECT_NEAR(frames.t[k], 0.03 * k, 1e-12);
    EXPECT_NEAR(frames.v[k], V(frames.t[k]), 1e-2);
  }
}

TEST(Curve, TimeShiftIsRecoveredBelowOneFrame) {
  for (double shift : {0.0, 0.0123, -0.2, 0.31}) {
    Curve a = sampled(30, true), b;
    for (int k = 0; k < 30; ++k) b.t.push_back(0.03 * k), b.v.push_back(V(b.t.back() - shift));
    b.period = 0.9;
    // a delayed by `shift` is b; frames are 30 ms apart.
    EXPECT_NEAR(best_time_shift(a, b), shift, 1e-3) << shift;
  }
}
