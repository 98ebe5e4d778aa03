#pragma once
// Volume curves over a cardiac cycle and their outward flow q = -dV/dt, computed the same way
// for observed (image frames) and simulated (finely stepped) curves.
#include <optional>
#include <vector>

namespace heart {

// A sampled curve, SI units. period: set for one beat of a periodic signal (samples at
// t0 + k T / n, the last sample not repeating the first); unset for a non-periodic curve.
struct Curve {
  std::vector<double> t, v;
  std::optional<double> period;
};

// Checks times are strictly increasing, and for a periodic curve that they span less than
// one period; throws InputError naming `source` otherwise.
void check_curve(const Curve& c, const char* source);

// -dV/dt by central differences (non-uniform spacing allowed); periodic wrap-around for a
// periodic curve, one-sided second-order differences at the ends otherwise.
std::vector<double> outflow(const Curve& c);

// Linear interpolation (periodic wrap-around when c.period is set).
double interpolate(const Curve& c, double t);

// The curve sampled at n frames t0 + k T / n over one period T (c.period, or for a
// non-periodic curve the span t_last - t0), as image frames are.
Curve resample_frames(const Curve& c, int n);

// v with independent Gaussian noise of standard deviation rel * |v_i| added to each sample
// (synthetic image data); deterministic for a seed.
std::vector<double> add_noise(const std::vector<double>& v, double rel, unsigned seed);

// Least-squares Fourier series with `harmonics` harmonics of a periodic curve.
struct FourierSeries {
  double period = 1, mean = 0;
  std::vector<double> a, b;  // cos and sin coefficients of harmonics 1..N
  double value(double t) const;
  double derivative(double t) const;
};
FourierSeries fit_fourier(const Curve& c, int harmonics);

// The shift s (in (-T/2, T/2]) that minimises the mean square difference between
// a(t - s) and b(t) over one period T of b: a delayed by s matches b best. Both periodic.
double best_time_shift(const Curve& a, const Curve& b);

}  // namespace heart
