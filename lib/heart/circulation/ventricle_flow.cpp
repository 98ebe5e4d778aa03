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
  o.P_open = artery.a;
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

VentricleState ventricle_advance(const VentricleCirculation& c, const VentricleState& s,
                                 const Outflow& o, double dt) {
  return {windkessel_advance(c.windkessel, s.artery, dt, o.q_ar), o.phase};
}

}  // namespace heart::circulation
