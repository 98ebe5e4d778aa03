#include "heart/beat/beat_parameters.h"

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"

namespace heart::beat {

// Sources of the defaults:
//  - active and passive: the paper's X0 and Table 1 (sigma0 7 MPa, k0 6, E_s 10 MPa,
//    K 13 MPa; c1 = c2 = 7 kPa, Table 1's lower end), with the stress scale, the Starling
//    lengths, c1, c2 and the LV R_p and Z_c chosen together once so that the bundled phantom's
//    default beat is physiological (DESIGN.md's criteria), all within Table 1's ranges;
//  - k_ATP 5 /s (the paper's X0 had 10) and mu 0.5 MPa s (0.28), with the stress scale 0.07
//    (0.06): with the paper's rates the active stress rose in ~40 ms and the phantom ejected
//    75 mL in about 100 ms at 900-1,000 mL/s, then sat at its ESV for 200 ms. A grid over the
//    stress scale, k_ATP and mu on the 20k phantom (docs/beat.md) gave these: LV EF 56.5%,
//    peak 15.7 kPa, ejection 264 ms, peak ejection flow 672 mL/s at 30 frames;
//  - the Windkessels' asymptotic pressures P_ve (6.5 and 1 kPa) so that the beat is nearly
//    periodic from the start: over three beats the end-diastolic arterial pressures go 10.5,
//    10.24, 10.20, 10.19 kPa (aortic) and 1.40, 1.48, 1.53, 1.55 kPa (pulmonary) on the 10k
//    phantom (with 3 and 0.5 kPa the aortic one fell to 7 kPa);
//  - RV Windkessel: a similar tau (so a larger compliance), small impedance and inertance;
//    the pulmonary resistance 25 MPa s/m^3 (3.1 Wood units, the upper normal) and impedance 2,
//    with the LV's Z_c 3.5 (was 3), set again when the beat became time-converged (BDF2,
//    docs/beat_time.md): backward Euler at 4 steps per frame had lengthened the RV's
//    ejection by 35 ms, and at the converged limit it was 234 ms with R_p 10 and Z_c 1,
//    below DESIGN.md's 250 ms; then LV EF 55.7%, 16.1 kPa, ejection 257 ms, 696 mL/s at 30
//    frames, RV EF 48.7%, 4.4 kPa, ejection 260 ms on the 20k phantom. The LV's Z_c 5 since
//    the mesh's nodes came off the chords (its cavity 0.6% larger): at 3.5 the peak flow was
//    699.9 mL/s, at the 700 of DESIGN.md; at 5 LV EF 55.8%, 17.0 kPa, ejection 259 ms,
//    683 mL/s, RV unchanged (0.038 mmHg s/mL, in the physiological 0.03-0.1);
//  - atrial and arterial pressures: Schaeffler and Schmidt 1999 ranges (LA 6-8 mmHg with a
//    kick to about 12 mmHg, RA 2-5 mmHg, aortic diastolic 80 mmHg, pulmonary 10 mmHg);
//  - valve conductances: near-ideal valves (1 L/s per kPa), K_iso four orders smaller so that
//    the isovolumetric phases change the volume by well under 1 mL (Chapelle et al. 2012
//    relax the isovolumetric constraint in the same way); the paper's 16 parameters include
//    K_iso_C and K_iso_R without a Table 1 range: heartcal sweeps them a decade either side
//    of the default (0.01-1 mL/s/kPa);
//  - tissue density 1060 kg/m^3; matrix viscosity 0.1 kPa s (Kelvin-Voigt on the Green-Lagrange
//    strain, the form of Sainte-Marie et al. 2006's viscous term, at a small value that damps
//    without slowing the beat).
const io::ParameterSchema& beat_schema() {
  // key, unit, default, min, max, description, Table 1 range
  static const io::ParameterSchema schema({
      {"beat.period", "s", 0.93, 0.2, 5, "heart period"},
      {"beat.frames", "1", 30, 0, 1000,
       "image frames per beat; the step is period / (frames x steps_per_frame), or period / 120 "
       "when 0"},
      {"beat.steps_per_frame", "1", 6, 1, 100,
       "time steps per image frame (BDF2 at 6: every observation within 0.4% of the "
       "time-converged beat; at 5 the LV's peak flow was 0.50-0.56% off, docs/beat_time.md)"},
      {"beat.order", "1", 2, 1, 2,
       "time scheme: 1 backward Euler, 2 BDF2 (second order; heart/beat/time_scheme.h)"},
      {"beat.step_tolerance", "1", 0, 0, 0.01,
       "adaptive steps: local error of the cavity volumes per step, relative to EDV, the "
       "steps between frame / max_steps_per_frame and frame / steps_per_frame (0: fixed steps "
       "of frame / steps_per_frame)"},
      {"beat.max_steps_per_frame", "1", 16, 1, 256,
       "adaptive steps: the finest subdivision of a frame (a power of two)"},
      {"active.stress_scale", "1", 0.07, 1e-4, 1,
       "multiplies sigma0, k0 and mu (see the schema's header)"},
      {"active.sigma0", "MPa", 7, 0, 100, "maximal active stress", 4, 10},
      {"active.k0", "MPa", 6, 0, 100, "maximal active stiffness", 3, 9},
      {"active.k_ATP", "1/s", 5, 0.1, 1000, "myosin ATPase rate (contraction)", 5, 20},
      {"active.k_RS", "1/s", 20, 0.1, 1000, "calcium re-uptake rate (relaxation)", 5, 60},
      {"active.E_s", "MPa", 10, 0.01, 1000, "series elastic modulus", 3, 15},
      {"active.alpha", "1", 0.5, 0, 10, "cross-bridge release by the contraction rate", 0, 0.8},
      {"active.mu", "MPa.s", 0.5, 0, 100, "viscosity of the contractile element", 0.07, 0.6},
      {"active.l_ref", "um", 2.2, 1.0, 3.0, "sarcomere length at end-diastole (Starling)"},
      {"active.l_min", "um", 1.4, 0.5, 3.0, "sarcomere length with no overlap (n0 = 0)"},
      {"active.l_max", "um", 2.3, 0.5, 4.0, "sarcomere length of full overlap (n0 = 1)"},
      {"passive.c1", "kPa", 7, 0.01, 1000, "Mooney-Rivlin c1", 7, 20},
      {"passive.c2", "kPa", 7, 0, 1000, "Mooney-Rivlin c2", 7, 20},
      {"passive.K", "MPa", 13, 0.001, 1000, "bulk modulus", 6, 25},
      {"passive.element_fraction", "1", 0.0005, 0, 1,
       "share of K kept per element by the nodal-pressure solid (its soft modes)"},
      {"passive.viscosity", "kPa.s", 0.1, 0, 100, "matrix viscosity (Kelvin-Voigt on E)"},
      {"passive.density", "kg/m^3", 1060, 100, 10000, "tissue density"},
      {"boundary.k_b", "kPa/mm", 5, 1e-3, 1e6,
       "base springs to rest, per unit area (the only support of the heart)"},
      {"boundary.c_b", "kPa.s/mm", 0, 0, 1e6,
       "base dashpots per unit area (with k_b: a Robin condition); 0: none"},
      {"boundary.pericardium_offset", "mm", 2, 0.01, 50,
       "gap between the epicardium and the pericardium at end-diastole"},
      {"boundary.pericardium_stiffness", "kPa/mm", 20, 0, 1e6,
       "pericardial contact penalty per unit area (0: no pericardium)"},
      {"valves.K_at", "mL/s/kPa", 1000, 1, 1e6, "atrio-ventricular valve conductance"},
      {"valves.K_ar", "mL/s/kPa", 1000, 1, 1e6, "arterial valve conductance"},
      {"valves.K_iso_C", "mL/s/kPa", 0.1, 1e-4, 100, "isovolumetric contraction leak", 0.01, 1},
      {"valves.K_iso_R", "mL/s/kPa", 0.1, 1e-4, 100, "isovolumetric relaxation leak", 0.01, 1},
      {"atrium.t_up", "1", 0.78, 0, 1, "atrial kick rise, fraction of the period"},
      {"atrium.t_down", "1", 0.90, 0, 1, "atrial kick fall, fraction of the period"},
      {"atrium.width", "1", 0.015, 1e-4, 0.2, "atrial sigmoid width, fraction of the period"},
      {"lv.R_p", "MPa.m^-3.s", 70, 1, 1e4, "LV Windkessel peripheral resistance", 30, 300},
      {"lv.tau", "s", 1.0, 0.01, 100, "LV Windkessel characteristic time R_p C", 0.4, 2},
      {"lv.Z_c", "MPa.m^-3.s", 5, 0, 1e3, "LV Windkessel characteristic impedance", 1, 10},
      {"lv.L", "kPa.s^2.m^-3", 10, 0, 1e6, "LV Windkessel inertance", 1, 100},
      {"lv.P_ve", "kPa", 6.5, 0, 20, "LV Windkessel asymptotic (venous) pressure"},
      {"lv.P_ar0", "kPa", 10.5, 0, 30, "initial aortic pressure"},
      {"lv.P_at0", "kPa", 1.0, 0, 10, "left atrial pressure (and end-diastolic preload)"},
      {"lv.P_at_max", "kPa", 1.6, 0, 10, "left atrial pressure at the kick's top"},
      {"rv.R_p", "MPa.m^-3.s", 25, 0.1, 1e4, "RV Windkessel peripheral resistance"},
      {"rv.tau", "s", 1.0, 0.01, 100, "RV Windkessel characteristic time R_p C"},
      {"rv.Z_c", "MPa.m^-3.s", 2, 0, 1e3, "RV Windkessel characteristic impedance"},
      {"rv.L", "kPa.s^2.m^-3", 1, 0, 1e6, "RV Windkessel inertance"},
      {"rv.P_ve", "kPa", 1.0, 0, 20, "RV Windkessel asymptotic (venous) pressure"},
      {"rv.P_ar0", "kPa", 1.4, 0, 30, "initial pulmonary arterial pressure"},
      {"rv.P_at0", "kPa", 0.4, 0, 10, "right atrial pressure (and end-diastolic preload)"},
      {"rv.P_at_max", "kPa", 0.8, 0, 10, "right atrial pressure at the kick's top"},
  });
  return schema;
}

namespace {
constexpr int kFixedStepHalvings = 3;
}  // namespace

BeatParameters beat_parameters(const io::Parameters& p) {
  BeatParameters b;
  b.period = p.si("beat.period");
  const double frames = std::round(p.si("beat.frames"));
  const double per = std::round(p.si("beat.steps_per_frame"));
  const double order = p.si("beat.order");
  if (order != 1 && order != 2)
    fail_input("beat.order: 1 (backward Euler) or 2 (BDF2) expected, not {}", order);
  b.scheme = order == 2 ? TimeScheme::bdf2 : TimeScheme::backward_euler;
  StepControl& sc = b.steps;
  sc.tolerance = p.si("beat.step_tolerance");
  if (!sc.adaptive()) {
    // Fixed steps: frames x steps_per_frame per beat, or 120 when frames is 0; a step whose
    // Newton iteration fails is tried again as halves, down to an eighth.
    sc.max_level = sc.start_level = kFixedStepHalvings;
    sc.ticks_per_beat = (frames > 0 ? static_cast<long>(frames * per) : 120) << kFixedStepHalvings;
  } else {
    // Steps between frame / max_steps_per_frame (one tick) and frame / steps_per_frame.
    const double finest = std::round(p.si("beat.max_steps_per_frame"));
    int levels = 0;
    while ((1L << levels) < finest) ++levels;
    // The coarsest step: frame / the largest power of two up to steps_per_frame.
    int coarse = 0;
    while ((2L << coarse) <= per) ++coarse;
    if ((1L << levels) != finest || coarse > levels)
      fail_input(
          "adaptive steps (beat.step_tolerance > 0): beat.max_steps_per_frame ({}) must be a "
          "power of two, at least beat.steps_per_frame ({})",
          finest, per);
    sc.max_level = sc.start_level = levels - coarse;
    sc.ticks_per_beat = static_cast<long>(frames > 0 ? frames : 30) << levels;
  }
  sc.tick = b.period / static_cast<double>(sc.ticks_per_beat);
  const double scale = p.si("active.stress_scale");
  auto& a = b.active;
  a.sigma0 = scale * p.si("active.sigma0");
  a.k0 = scale * p.si("active.k0");
  a.mu = scale * p.si("active.mu");
  a.E_s = p.si("active.E_s");
  a.alpha = p.si("active.alpha");
  a.k_atp = p.si("active.k_ATP");
  a.k_rs = p.si("active.k_RS");
  // The Starling lengths in um, as BcsParameters keeps them.
  a.l_ref = p.si("active.l_ref") * 1e6;
  a.l_min = p.si("active.l_min") * 1e6;
  a.l_max = p.si("active.l_max") * 1e6;
  if (!(a.l_min < a.l_max))
    fail_input("active.l_min ({} um) must be below active.l_max ({} um)", a.l_min, a.l_max);
  b.passive = {p.si("passive.c1"),        p.si("passive.c2"),
               p.si("passive.K"),         p.si("passive.element_fraction"),
               p.si("passive.viscosity"), p.si("passive.density")};
  b.boundary = {p.si("boundary.k_b"), p.si("boundary.c_b"), p.si("boundary.pericardium_offset"),
                p.si("boundary.pericardium_stiffness")};
  const double up = p.si("atrium.t_up"), down = p.si("atrium.t_down"), w = p.si("atrium.width");
  if (!(up < down) || down + 4 * w > 1)
    fail_input(
        "atrium: t_up ({}) < t_down ({}) and t_down + 4 width ({}) <= 1 are needed (the "
        "kick must end before the next contraction)",
        up, down, w);
  for (auto [side, c] : {std::pair{"lv", &b.lv}, std::pair{"rv", &b.rv}}) {
    const std::string s = side;
    c->valves = {p.si("valves.K_at"), p.si("valves.K_ar"), p.si("valves.K_iso_C"),
                 p.si("valves.K_iso_R")};
    c->windkessel = {p.si(s + ".R_p"), p.si(s + ".tau"), p.si(s + ".Z_c"), p.si(s + ".L"),
                     p.si(s + ".P_ve")};
    c->atrium = {p.si(s + ".P_at0"), p.si(s + ".P_at_max"), up * b.period, down * b.period,
                 w * b.period};
  }
  b.P_ar0[0] = p.si("lv.P_ar0");
  b.P_ar0[1] = p.si("rv.P_ar0");
  return b;
}

}  // namespace heart::beat
