#include "heart/mech/bestel_waveform.h"

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"

namespace heart::mech {
namespace {

double s_plus(double dt, double gamma) {
  return 0.5 * (1 + std::tanh(dt / gamma));
}

void check(const BestelSwitch& s, const char* what) {
  if (!(s.gamma > 0 && s.t_dias > s.t_sys && std::isfinite(s.a_max) && std::isfinite(s.a_min)))
    fail_input("{}: needs gamma > 0 and t_dias > t_sys (gamma = {} s, t_sys = {} s, t_dias = {} s)",
               what, s.gamma, s.t_sys, s.t_dias);
}

}  // namespace

double BestelSwitch::on(double t) const {
  return s_plus(t - t_sys, gamma) * (1 - s_plus(t - t_dias, gamma));
}

double BestelSwitch::rate(double t) const {
  const double f = on(t);
  return a_max * f + a_min * (1 - f);
}

template <class Rhs>
void Waveform::tabulate(const Rhs& rhs, double duration) {
  if (!(duration > 0 && duration <= 100)) fail_input("waveform duration {} s", duration);
  const long n = std::lround(std::ceil(duration / kTableStep));
  y_.assign(n + 1, 0.0);
  const double h = kTableStep;
  double y = 0;
  for (long i = 0; i < n; ++i) {
    const double t = i * h;
    const double k1 = rhs(t, y), k2 = rhs(t + h / 2, y + h / 2 * k1);
    const double k3 = rhs(t + h / 2, y + h / 2 * k2), k4 = rhs(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    y_[i + 1] = y;
  }
}

Waveform::Waveform(const BestelActivation& a, double duration) {
  check(a.s, "active tension");
  tabulate(
      [&](double t, double y) {
        const double c = a.s.rate(t);
        return -std::abs(c) * y + a.sigma0 * std::max(c, 0.0);
      },
      duration);
}

Waveform::Waveform(const BestelPressure& p, double duration) {
  check(p.s, "face pressure");
  tabulate(
      [&](double t, double y) {
        const double g = 1 - s_plus(t - p.s.t_dias, p.s.gamma);
        const double b = p.s.rate(t) + p.alpha_pre * g + p.alpha_mid;
        return -std::abs(b) * y + p.sigma_mid * std::max(b, 0.0) + p.sigma_pre * g;
      },
      duration);
}

double Waveform::at(double t) const {
  if (y_.empty()) return 0;
  const double u = std::clamp(t / kTableStep, 0.0, static_cast<double>(y_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), y_.size() - 2);
  const double w = u - static_cast<double>(i);
  return (1 - w) * y_[i] + w * y_[i + 1];
}

double Waveform::peak() const {
  return y_.empty() ? 0 : *std::max_element(y_.begin(), y_.end());
}

}  // namespace heart::mech
