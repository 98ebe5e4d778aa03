#include "heart/observe/curve.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

#include "heart/core/error.h"

namespace heart {

namespace {
constexpr double kTwoPi = 6.283185307179586;

double wrap(double t, double t0, double period) {
  double x = std::fmod(t - t0, period);
  if (x < 0) x += period;
  return t0 + x;
}
}  // namespace

void check_curve(const Curve& c, const char* source) {
  if (c.t.size() != c.v.size())
    fail_runtime("{}: {} times for {} values", source, c.t.size(), c.v.size());
  if (c.t.size() < 3) fail_input("{}: {} samples, a curve needs at least 3", source, c.t.size());
  for (std::size_t i = 1; i < c.t.size(); ++i)
    if (!(c.t[i] > c.t[i - 1]))
      fail_input("{}: times must increase strictly (sample {} at {} s follows {} s)", source, i,
                 c.t[i], c.t[i - 1]);
  if (c.period && !(c.t.back() - c.t.front() < *c.period))
    fail_input("{}: the samples span {} s, not less than the period {} s", source,
               c.t.back() - c.t.front(), *c.period);
}

std::vector<double> outflow(const Curve& c) {
  const std::size_t n = c.t.size();
  std::vector<double> q(n);
  auto deriv3 = [](double tm, double vm, double t0, double v0, double tp, double vp) {
    // derivative at t0 of the parabola through the three points
    const double hm = t0 - tm, hp = tp - t0;
    return (hm * hm * (vp - v0) + hp * hp * (v0 - vm)) / (hm * hp * (hm + hp));
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && i + 1 < n) {
      q[i] = -deriv3(c.t[i - 1], c.v[i - 1], c.t[i], c.v[i], c.t[i + 1], c.v[i + 1]);
    } else if (c.period) {
      const double T = *c.period;
      if (i == 0)
        q[i] = -deriv3(c.t[n - 1] - T, c.v[n - 1], c.t[0], c.v[0], c.t[1], c.v[1]);
      else
        q[i] = -deriv3(c.t[n - 2], c.v[n - 2], c.t[n - 1], c.v[n - 1], c.t[0] + T, c.v[0]);
    } else if (i == 0) {  // one-sided, second order: parabola through the first three
      const double h1 = c.t[1] - c.t[0], h2 = c.t[2] - c.t[0];
      const double d =
          (h2 * h2 * (c.v[1] - c.v[0]) - h1 * h1 * (c.v[2] - c.v[0])) / (h1 * h2 * (h2 - h1));
      q[i] = -d;
    } else {
      const double h1 = c.t[n - 1] - c.t[n - 2], h2 = c.t[n - 1] - c.t[n - 3];
      const double d = (h2 * h2 * (c.v[n - 1] - c.v[n - 2]) - h1 * h1 * (c.v[n - 1] - c.v[n - 3])) /
                       (h1 * h2 * (h2 - h1));
      q[i] = -d;
    }
  }
  return q;
}

double interpolate(const Curve& c, double t) {
  const std::size_t n = c.t.size();
  if (c.period) {
    const double T = *c.period;
    t = wrap(t, c.t.front(), T);
    if (t >= c.t.back()) {  // between the last sample and the first of the next period
      const double f = (t - c.t.back()) / (c.t.front() + T - c.t.back());
      return c.v.back() + f * (c.v.front() - c.v.back());
    }
  } else {
    t = std::clamp(t, c.t.front(), c.t.back());
  }
  auto it = std::upper_bound(c.t.begin(), c.t.end(), t);
  std::size_t j = std::clamp<std::size_t>(it - c.t.begin(), 1, n - 1);
  const double f = (t - c.t[j - 1]) / (c.t[j] - c.t[j - 1]);
  return c.v[j - 1] + f * (c.v[j] - c.v[j - 1]);
}

Curve resample_frames(const Curve& c, int n) {
  if (n < 3) fail_input("--resample-frames {}: at least 3 frames are needed", n);
  const double T = c.period ? *c.period : c.t.back() - c.t.front();
  Curve out;
  out.period = T;
  for (int k = 0; k < n; ++k) {
    const double t = c.t.front() + k * T / n;
    out.t.push_back(t);
    out.v.push_back(interpolate(c, t));
  }
  return out;
}

std::vector<double> add_noise(const std::vector<double>& v, double rel, unsigned seed) {
  std::vector<double> out = v;
  if (rel == 0) return out;
  // A fixed generator and a hand-written Box-Muller: std::normal_distribution's output is
  // not specified across standard libraries.
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  for (double& x : out) {
    const double g = std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
    x += rel * std::abs(x) * g;
  }
  return out;
}

double FourierSeries::value(double t) const {
  double s = mean;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double w = kTwoPi * static_cast<double>(k + 1) / period;
    s += a[k] * std::cos(w * t) + b[k] * std::sin(w * t);
  }
  return s;
}

double FourierSeries::derivative(double t) const {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double w = kTwoPi * static_cast<double>(k + 1) / period;
    s += w * (-a[k] * std::sin(w * t) + b[k] * std::cos(w * t));
  }
  return s;
}

FourierSeries fit_fourier(const Curve& c, int harmonics) {
  if (!c.period) fail_input("a Fourier fit needs a periodic curve");
  const int n = static_cast<int>(c.t.size());
  if (harmonics < 1 || 2 * harmonics + 1 > n)
    fail_input("--smooth-harmonics {}: needs 1 <= N <= (samples - 1) / 2 = {}", harmonics,
               (n - 1) / 2);
  Eigen::MatrixXd A(n, 2 * harmonics + 1);
  Eigen::VectorXd y(n);
  const double T = *c.period;
  for (int i = 0; i < n; ++i) {
    A(i, 0) = 1;
    for (int k = 1; k <= harmonics; ++k) {
      const double w = kTwoPi * k / T;
      A(i, 2 * k - 1) = std::cos(w * c.t[i]);
      A(i, 2 * k) = std::sin(w * c.t[i]);
    }
    y[i] = c.v[i];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  FourierSeries f;
  f.period = T;
  f.mean = x[0];
  for (int k = 1; k <= harmonics; ++k) {
    f.a.push_back(x[2 * k - 1]);
    f.b.push_back(x[2 * k]);
  }
  return f;
}

double best_time_shift(const Curve& a, const Curve& b) {
  if (!a.period || !b.period) fail_input("a time shift needs two periodic curves");
  const double T = *b.period;
  // Mean square difference on a fine uniform grid over one period of b.
  constexpr int kSamples = 2048;
  auto msd = [&](double s) {
    double sum = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double t = b.t.front() + T * i / kSamples;
      const double d = interpolate(a, t - s) - interpolate(b, t);
      sum += d * d;
    }
    return sum / kSamples;
  };
  constexpr int kCoarse = 720;
  int best = 0;
  double best_val = msd(0);
  for (int i = 1; i < kCoarse; ++i) {
    const double val = msd(T * i / kCoarse);
    if (val < best_val) best_val = val, best = i;
  }
  // Golden-section refinement inside the neighbouring coarse steps.
  double lo = T * (best - 1) / kCoarse, hi = T * (best + 1) / kCoarse;
  const double g = 0.6180339887498949;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = msd(x1), f2 = msd(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 < f2)
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = msd(x1);
    else
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = msd(x2);
  }
  double s = 0.5 * (lo + hi);
  s = std::fmod(s, T);
  if (s > T / 2) s -= T;
  if (s <= -T / 2) s += T;
  return s;
}

}  // namespace heart
