#include "heart/mech/bcs.h"

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"

namespace heart::mech {

BcsControl bcs_control(const BcsParameters& p, double t0, double t1, double td, double tr,
                       double period) {
  auto overlap = [&](double shift) {
    return std::max(0.0, std::min(t1, tr + shift) - std::max(t0, td + shift));
  };
  double f = 0;
  if (!(t1 > t0)) {
    f = t0 >= td && t0 <= tr ? 1.0 : 0.0;
  } else if (period > 0) {
    const double k = std::floor(t0 / period);
    // The beats before and, for a window that reaches past the end of the beat, after.
    f = std::min(
        1.0,
        (overlap(k * period) + overlap((k - 1) * period) + overlap((k + 1) * period)) / (t1 - t0));
  } else {
    f = overlap(0) / (t1 - t0);
  }
  return {p.k_atp * f, p.k_atp * f + p.k_rs * (1 - f)};
}

double starling(const BcsParameters& p, double e_c, double* derivative) {
  if (derivative) *derivative = 0;
  const double stretch2 = 1 + 2 * e_c;
  if (!(stretch2 > 0)) return 0;
  const double root = std::sqrt(stretch2), l = p.l_ref * root;
  const double width = p.l_max - p.l_min, s = (l - p.l_min) / width;
  if (s <= 0) return 0;
  if (s >= 1) return 1;
  if (derivative) *derivative = 6 * s * (1 - s) / width * p.l_ref / root;
  return s * s * (3 - 2 * s);
}

namespace {

constexpr double kRateEps = 0.05;  // 1/s

// The series balance g(w) = E_s (e - e_c(w)) - tau_c(w) - mu w at the rate w, with g'(w).
struct Balance {
  const BcsParameters& p;
  const BcsState& n;
  const BcsControl& u;
  double dt, e;

  struct Value {
    double g, dg;
    BcsState state;
  };

  Value operator()(double w) const {
    Value v;
    const double e_c = n.e_c + dt * w;
    double dn0 = 0;
    const double n0 = starling(p, e_c, &dn0);
    dn0 *= dt;  // d n0 / dw
    // |w| regularised as sqrt(w^2 + eps^2) - eps: the kink at w = 0, which every element
    // crosses at the peak of its twitch, would stall the global Newton iteration.
    const double root = std::sqrt(w * w + kRateEps * kRateEps);
    const double a = u.u_abs + p.alpha * (root - kRateEps), da = p.alpha * w / root;
    const double den = 1 + dt * a;
    const double k = (n.k_c + dt * n0 * p.k0 * u.u_plus) / den;
    const double dk = (dt * p.k0 * u.u_plus * dn0 - k * dt * da) / den;
    const double tau = (n.tau_c + dt * (w * k + n0 * p.sigma0 * u.u_plus)) / den;
    const double dtau = (dt * (k + w * dk + p.sigma0 * u.u_plus * dn0) - tau * dt * da) / den;
    v.g = p.E_s * (e - e_c) - tau - p.mu * w;
    v.dg = -p.E_s * dt - dtau - p.mu;
    v.state = {e_c, tau, k};
    return v;
  }
};

}  // namespace

BcsResult bcs_step(const BcsParameters& p, const BcsState& start, const BcsControl& u, double dt,
                   double e1d, double guess) {
  const Balance balance{p, start, u, dt, e1d};
  // Bracket the root, from the guess: g decreases from +inf to -inf. The first trial is 1.5
  // Newton steps away, so that a guess near the root (the cell's last rate) brackets it in one
  // evaluation.
  auto v = balance(guess);
  double lo = guess, hi = guess;
  const double scale = p.E_s * dt + p.mu;
  double step = std::max(1.5 * std::abs(v.g) / std::max(-v.dg, scale), 1e-12);
  if (v.g > 0) {
    while (balance(hi = lo + step).g > 0) lo = hi, step *= 2;
  } else if (v.g < 0) {
    while (balance(lo = hi - step).g < 0) hi = lo, step *= 2;
  }
  // Safeguarded Newton, from the guess's Newton step.
  double w = guess;
  if (v.g != 0) {
    const double next = v.dg < 0 ? guess - v.g / v.dg : 0.5 * (lo + hi);
    w = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  const double tol = 1e-15 * (p.E_s * (std::abs(e1d) + std::abs(start.e_c)) + p.sigma0 +
                              std::abs(start.tau_c) + 1);
  for (int it = 0; it < 200; ++it) {
    v = balance(w);
    if (std::abs(v.g) <= tol || hi - lo <= 1e-15 * (std::abs(w) + 1e-12)) break;
    (v.g > 0 ? lo : hi) = w;
    const double next = v.dg < 0 ? w - v.g / v.dg : 0.5 * (lo + hi);
    w = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
    if (it == 199) fail_runtime("BCS active law: no root of the series balance (e_1D = {})", e1d);
  }
  BcsResult r;
  r.state = v.state;
  r.rate = w;
  r.sigma = p.E_s * (e1d - v.state.e_c);
  r.dsigma = v.dg < 0 ? p.E_s * (1 + dt * p.E_s / v.dg) : p.E_s;
  return r;
}

}  // namespace heart::mech
