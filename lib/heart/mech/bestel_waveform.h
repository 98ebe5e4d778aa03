#pragma once
// The prescribed active stress and cavity pressure of the cardiac elastodynamics benchmark of
// Arostica et al. 2025 (its eqs. for tau(t) and p(t); svMultiPhysics' LV_HolzapfelOgden_active
// case states the same), each the solution from y(0) = 0 of a Bestel-type linear ODE
//   y' = -|c(t)| y + s(t)
// with switches S+(dt) = (1 + tanh(dt / gamma)) / 2, S- = 1 - S+:
//  - active stress: c = a(t) = a_max f + a_min (1 - f), f = S+(t - t_sys) S-(t - t_dias),
//    s = sigma0 [a(t)]+ (the Bestel et al. 2001 law with the activation u = a);
//  - pressure: c = b(t) = a_pre(t) + alpha_pre g_pre(t) + alpha_mid, a_pre the a(t) above at
//    (t_sys_pre, t_dias_pre), g_pre = S-(t - t_dias_pre), s = sigma_mid [b]+ + sigma_pre g_pre.
// Tabulated once by the classical Runge-Kutta method at 10 us (|c| h <= 1e-3; against RK4 at
// 2.5 us the table differs by 2.3e-5 Pa at most, 1.5e-9 of the pressure's peak) and read by
// linear interpolation, so that every time step of a run sees the same accurate values
// whatever its length.
#include <vector>

namespace heart::mech {

struct BestelSwitch {
  double t_sys = 0, t_dias = 0, gamma = 0;  // s
  double a_max = 0, a_min = 0;              // 1/s
  // f(t) and a(t) = a_max f + a_min (1 - f).
  double on(double t) const;
  double rate(double t) const;
};

struct BestelActivation {
  BestelSwitch s;
  double sigma0 = 0;  // Pa
};

struct BestelPressure {
  BestelSwitch s;                       // t_sys, t_dias: the benchmark's t_sys_pre, t_dias_pre
  double alpha_pre = 0, alpha_mid = 0;  // 1/s
  double sigma_pre = 0, sigma_mid = 0;  // Pa
};

class Waveform {
 public:
  Waveform() = default;  // zero everywhere
  Waveform(const BestelActivation& a, double duration);
  Waveform(const BestelPressure& p, double duration);
  // y(t) for t in [0, duration] (clamped outside).
  double at(double t) const;
  double peak() const;
  static constexpr double kTableStep = 1e-5;  // s

 private:
  template <class Rhs>
  void tabulate(const Rhs& rhs, double duration);
  std::vector<double> y_;
};

}  // namespace heart::mech
