#pragma once
// The circulation seen by one ventricle (paper eq. 4, after Chapelle et al. 2012): the outflow
// q (m^3/s, positive out of the ventricle) as a function of the ventricular pressure P_v,
//   q = K_at (P_v - P_at)                       P_v <= P_at        filling
//   q = K_iso (P_v - P_at)                      P_at < P_v <= P_ar isovolumetric
//   q = K_ar (P_v - P_ar) + K_iso (P_ar - P_at) P_v > P_ar         ejection
// with K_iso = K_iso_C in the isovolumetric contraction (after filling) and K_iso_R in the
// relaxation (after ejection). P_ar is the Windkessel's end-of-step pressure, itself affine in
// its inflow; q is continuous and increasing in P_v, so the phase can be chosen inside the
// Newton iteration and valve events fall inside the step instead of on the time grid.
//
// The Windkessel is fed the aortic (pulmonary) valve flow K_ar (P_v - P_ar)+, which is zero
// at the valve's opening; the paper feeds it eq. 4's whole q, whose K_iso part would jump in.
// Should the Windkessel's closed-valve pressure fall below the atrial pressure, the
// isovolumetric branch is empty (both valves open at once): the valve opens at P_at.
//
// Atrial pressure: two sigmoids (Billet 2010, as the paper), the atrial kick at the end of
// diastole: P_at(t) = P_0 + (P_max - P_0) (S((t - t_up)/w) - S((t - t_down)/w)), S the
// logistic function, t within the beat.
#include <string_view>

#include "heart/circulation/windkessel.h"

namespace heart::circulation {

enum class Phase { filling, iso_contraction, ejection, iso_relaxation };
std::string_view phase_name(Phase p);

struct AtrialParameters {
  double P0 = 0, P_max = 0;     // Pa
  double t_up = 0, t_down = 0;  // s within the beat
  double width = 0;             // s
};
double atrial_pressure(const AtrialParameters& p, double t_in_beat);

struct ValveParameters {
  double K_at = 0, K_ar = 0, K_iso_C = 0, K_iso_R = 0;  // m^3/(Pa s)
};

struct VentricleCirculation {
  ValveParameters valves;
  WindkesselParameters windkessel;
  AtrialParameters atrium;
};

struct VentricleState {
  WindkesselState artery;
  Phase phase = Phase::iso_contraction;
};

// The end-of-step outflow at the trial pressure P_v.
struct Outflow {
  double q = 0, dq = 0;  // m^3/s and dq/dP_v
  Phase phase = Phase::filling;
  double P_at = 0, P_ar = 0, q_ar = 0;  // Pa, Pa, m^3/s (valve flow into the artery)
  double P_open = 0;  // Pa, the arterial valve's opening pressure (the closed Windkessel's)
};

// From the state at the start of a step of length dt ending at t_in_beat.
Outflow ventricle_outflow(const VentricleCirculation& c, const VentricleState& s, double P_v,
                          double t_in_beat, double dt);

// The state at the end of the step, once P_v has converged.
VentricleState ventricle_advance(const VentricleCirculation& c, const VentricleState& s,
                                 const Outflow& converged, double dt);

}  // namespace heart::circulation
