#include "heart/circulation/ventricle_flow.h"

#include <algorithm>
#include <cmath>

namespace heart::circulation {

std::string_view phase_name(Phase p) {
  switch (p) {
    case Phase::filling:
      return "filling";
    case Phase::iso_contraction:
      return "iso_contraction";
    case Phase::ejection:
      return "ejection";
    case Phase::iso_relaxation:
      return "iso_relaxation";
  }
  return "?";
}

double atrial_pressure(const AtrialParameters& p, double t) {
  auto S = [&](double t0) { return 1 / (1 + std::exp(-(t - t0) / p.width)); };
  return p.P0 + (p.P_max - p.P0) * (S(p.t_up) - S(p.t_down));
}

Outflow ventricle_outflow(const VentricleCirculation& c, const VentricleState& s, double P_v,
                          double t, double dt) {
  const ValveParameters& k = c.valves;
  const bool relaxing = s.phase == Phase::ejection || s.phase == Phase::iso_relaxation;
  const double K_iso = relaxing ? k.K_iso_R : k.K_iso_C;
  Affine artery = windkessel_step(c.windkessel, s.artery, dt);
  Outflow o;
  o.P_at = atrial_pressure(c.atrium, t);
  artery.a = std::max(artery.a, o.P_at);
  o.P_ar = artery.a;  // valve closed
  if (P_v <= o.P_at) {
    o.phase = Phase::filling;
    o.q = k.K_at * (P_v - o.P_at);
    o.dq = k.K_at;
  } else if (P_v <= artery.a) {
    o.phase = relaxing ? Phase::iso_relaxation : Phase::iso_contraction;
    o.q = K_iso * (P_v - o.P_at);
    o.dq = K_iso;
  } else {
    // q_ar = K_ar (P_v - P_ar), P_ar = a + b q_ar.
    const double c_ar = k.K_ar / (1 + k.K_ar * artery.b);
    o.phase = Phase::ejection;
    o.q_ar = c_ar * (P_v - artery.a);
    o.P_ar = artery.a + artery.b * o.q_ar;
    o.q = o.q_ar + K_iso * (o.P_ar - o.P_at);
    o.dq = c_ar * (1 + K_iso * artery.b);
  }
  return o;
}

VolumeClosure pressure_for_volume(const VentricleCirculation& c, const VentricleState& s, double V,
                                  double V_n, double t, double dt) {
  // q is piecewise linear in P with breaks at P_at (0 there) and at the valve-opening pressure
  // a (q = q_a there): slopes K_at, K_iso, and the ejection slope.
  const Outflow at = ventricle_outflow(c, s, -1e300, t, dt);  // any filling pressure: P_at
  const double P_at = at.P_at, K_at = c.valves.K_at;
  const bool relaxing = s.phase == Phase::ejection || s.phase == Phase::iso_relaxation;
  const double K_iso = relaxing ? c.valves.K_iso_R : c.valves.K_iso_C;
  const Affine artery = windkessel_step(c.windkessel, s.artery, dt);
  const double a = std::max(artery.a, P_at), q_a = K_iso * (a - P_at);
  const double K_ej = c.valves.K_ar / (1 + c.valves.K_ar * artery.b) * (1 + K_iso * artery.b);
  const double q = -(V - V_n) / dt;
  VolumeClosure r;
  double slope, psi;
  if (q <= 0) {
    slope = K_at;
    r.P = P_at + q / K_at;
    psi = 0.5 * K_at * (r.P - P_at) * (r.P - P_at);
  } else if (q <= q_a) {
    slope = K_iso;
    r.P = P_at + q / K_iso;
    psi = 0.5 * K_iso * (r.P - P_at) * (r.P - P_at);
  } else {
    slope = K_ej;
    r.P = a + (q - q_a) / K_ej;
    psi = 0.5 * q_a * (a - P_at) + q_a * (r.P - a) + 0.5 * K_ej * (r.P - a) * (r.P - a);
  }
  r.dPdV = -1 / (dt * slope);
  r.energy = dt * (r.P * q - psi);
  return r;
}

VentricleState ventricle_advance(const VentricleCirculation& c, const VentricleState& s,
                                 const Outflow& o, double dt) {
  return {windkessel_advance(c.windkessel, s.artery, dt, o.q_ar), o.phase};
}

}  // namespace heart::circulation
