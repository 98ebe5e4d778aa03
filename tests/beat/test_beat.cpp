// The beat on the Land et al. 2015 ellipsoid (one ventricle, 1,140 tetrahedra): the four phases
// in order with the volume held in the isovolumetric ones, convergence of the volume curve in
// the time step at each scheme's order (backward Euler first, BDF2 second), observations that
// vary smoothly with the calibrated parameters, the passive limit against the static solver,
// and the energy balance.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "heart/beat/beat.h"
#include "heart/core/units.h"
#include "heart/mech/static_problem.h"
#include "heart/phantom/benchmarks.h"

using namespace heart;

namespace {

// A small cavity (2.5 mL): arterial resistance and valves scaled to it; 4 steps per frame, so
// that frames 10, 20, 40 are dt = T/40, T/80, T/160.
const char* kEllipsoid = R"(
beat: {steps_per_frame: 4}
active: {stress_scale: 0.05, l_ref: 2.2 um, l_min: 1.5 um, l_max: 2.3 um}
lv: {P_ar0: 6 kPa, P_ve: 1 kPa, R_p: 3000 MPa.m^-3.s, Z_c: 100 MPa.m^-3.s}
valves: {K_iso_C: 0.001 mL/s/kPa, K_iso_R: 0.001 mL/s/kPa, K_at: 20 mL/s/kPa, K_ar: 20 mL/s/kPa}
)";

struct Ellipsoid {
  phantom::TaggedMesh land = phantom::land_ellipsoid(1);
  Ellipsoid() {
    // Activation from the endocardium outwards at about 0.5 m/s; a 300 ms action potential.
    const auto n = static_cast<std::size_t>(land.mesh.points.cols());
    DataArray act{1, false, std::vector<double>(n)}, rep{1, false, std::vector<double>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d x = land.mesh.points.col(static_cast<Eigen::Index>(i));
      const double r = std::sqrt((x.x() * x.x() + x.y() * x.y()) / 49e-6 + x.z() * x.z() / 289e-6);
      act.values[i] = std::max(0.0, (r - 1) * 7e-3 / 0.5 * 1e3);  // ms
      rep.values[i] = act.values[i] + 300;
    }
    land.mesh.point_data["activation_ms"] = act;
    land.mesh.point_data["repolarisation_ms"] = rep;
  }
  beat::BeatResult run(int frames, std::vector<std::pair<std::string, double>> si = {},
                       int beats = 1) const {
    io::Parameters p = io::parse_parameters(kEllipsoid, "test.yaml", beat::beat_schema());
    p.set_si("beat.frames", frames);
    for (const auto& [key, value] : si) p.set_si(key, value);
    beat::BeatOptions o;
    o.beats = beats;
    return beat::simulate_beat(land.mesh, land.surfaces, beat::beat_parameters(p), o, "ellipsoid");
  }
};

const Ellipsoid& ellipsoid() {
  static const Ellipsoid e;
  return e;
}

}  // namespace

TEST(Beat, EllipsoidBeatsThroughTheFourPhasesInOrder) {
  const beat::BeatResult r = ellipsoid().run(15);
  const auto phase = r.curves.text("phase_LV");
  const auto V = r.curves.numbers("V_LV_mL"), P = r.curves.numbers("P_LV_kPa");
  // The phase sequence, collapsed.
  std::vector<std::string> seq;
  for (const auto& p : phase)
    if (seq.empty() || seq.back() != p) seq.push_back(p);
  const std::vector<std::string> expected = {"iso_contraction", "ejection", "iso_relaxation",
                                             "filling", "iso_contraction"};
  EXPECT_EQ(seq, expected);
  // Isovolumetric phases hold the volume within what K_iso lets through (0.001 mL/s/kPa at
  // under 10 kPa for under 0.1 s: 1e-3 mL), from their third step on: over its first two,
  // BDF2 carries on half the last step's change of the phase before (heart/beat/
  // time_scheme.h; a restart there would make the observations jump with the parameters).
  for (std::size_t i = 3; i < phase.size(); ++i)
    if (phase[i] == phase[i - 2] && phase[i - 2] == phase[i - 3] && phase[i].rfind("iso", 0) == 0) {
      EXPECT_LT(std::abs(V[i] - V[i - 1]), 1e-4) << "step " << i;
    }
  const auto& s = r.summary;
  EXPECT_GT(s.EF[0], 0.2);
  EXPECT_GT(s.peak_P[0], 6 * units::kPa);
  EXPECT_GT(s.stroke_work[0], 0);
  EXPECT_LT(std::abs(s.volume_return[0]), 0.03);            // back to EDV within 3%
  EXPECT_LE(s.max_final_residual, 10 * s.force_tolerance);  // stalled steps: 10x
  EXPECT_LT(s.force_tolerance, 1e-3);
  EXPECT_EQ(s.events.size(), 4u);
}

TEST(Beat, VolumeCurveConvergesAtEachSchemesOrder) {
  // dt = T/40, T/80, T/160: the largest differences of the LV volume at the common times,
  // halving with dt for backward Euler, and faster for BDF2, whose largest differences sit at
  // the valve events (kinks of the flow, where it is first order locally): measured 1.78 and
  // 2.35 (0.0182 and 0.0102 mL at T/80).
  double last[2] = {0, 0};
  for (int order : {1, 2}) {
    std::vector<std::vector<double>> V;
    for (int frames : {10, 20, 40})
      V.push_back(ellipsoid().run(frames, {{"beat.order", order}}).curves.numbers("V_LV_mL"));
    double d1 = 0, d2 = 0;
    for (std::size_t i = 0; i < V[0].size(); ++i) {
      d1 = std::max(d1, std::abs(V[0][i] - V[1][2 * i]));
      d2 = std::max(d2, std::abs(V[1][2 * i] - V[2][4 * i]));
    }
    std::printf("order %d: %.3g mL, %.3g mL, ratio %.2f\n", order, d1, d2, d1 / d2);
    EXPECT_LT(d2, 0.05 * (*std::max_element(V[2].begin(), V[2].end())));
    if (order == 1) {
      EXPECT_GT(d1 / d2, 1.5);
      EXPECT_LT(d1 / d2, 3.0);
    } else {
      EXPECT_GT(d1 / d2, 2.1);
    }
    last[order - 1] = d2;
  }
  EXPECT_LT(last[1], 0.7 * last[0]);
}

TEST(Beat, ObservationsAreSmoothInTheCalibratedParameters) {
  // The paper's X0 = [sigma0, K, R_p, mu]: central differences of ESV (V_min), peak pressure,
  // q_max and q_min in each, at steps of 2% and 4%, agree. Noise from the solver or from valve
  // events snapped to the time grid would show as a mismatch, amplified as the UT's
  // sigma-point weights would amplify it. At dt = T/80: at T/40 the peak pressure, a maximum
  // over the steps, has kinks in the parameters that differ by 4% (BDF2; backward Euler at
  // T/60 by 7%).
  auto obs = [](const std::string& key, double value) {
    const auto r = ellipsoid().run(20, {{key, value}});
    const auto q = r.curves.numbers("q_LV_mL_s");
    return std::array<double, 4>{r.summary.ESV[0], r.summary.peak_P[0],
                                 *std::max_element(q.begin(), q.end()),
                                 *std::min_element(q.begin(), q.end())};
  };
  const char* names[4] = {"ESV", "peak pressure", "q_max", "q_min"};
  const std::vector<std::pair<std::string, double>> X0 = {
      {"active.sigma0", 7e6}, {"passive.K", 13e6}, {"lv.R_p", 3000e6}, {"active.mu", 0.28e6}};
  for (const auto& [key, x0] : X0) {
    const double h = 0.02 * x0;
    const auto m2 = obs(key, x0 - 2 * h), m1 = obs(key, x0 - h), p1 = obs(key, x0 + h),
               p2 = obs(key, x0 + 2 * h);
    for (int k = 0; k < 4; ++k) {
      const double d1 = (p1[k] - m1[k]) / (2 * h), d2 = (p2[k] - m2[k]) / (4 * h);
      const double scale = std::abs(p1[k]) / x0;  // about a relative sensitivity of 1
      std::printf("%s: d %s = %.4g (h), %.4g (2h)\n", key.c_str(), names[k], d1, d2);
      // Agree to 2% of themselves, or to 1e-3 of a unit relative sensitivity where the
      // observation hardly depends on the parameter.
      EXPECT_NEAR(d1, d2, std::max(0.02 * std::abs(d2), 1e-3 * scale)) << key << ", " << names[k];
    }
  }
}

TEST(Beat, EveryTable1RangeEndFinishes) {
  // A sweep explores each parameter over its Table 1 range with the others at their defaults:
  // every end of every range must give a beat that finishes and ejects. (At dt = T/40 the
  // short isovolumetric relaxation can fall inside one step, so the phases are not counted.)
  int runs = 0;
  for (const auto& spec : beat::beat_schema().specs()) {
    if (!spec.has_range()) continue;
    const double to_si = units::parse_unit(spec.unit).to_si;
    for (double v : {spec.range_lo, spec.range_hi}) {
      SCOPED_TRACE(fmt::format("{} = {} {}", spec.key, v, spec.unit));
      beat::BeatResult r;
      ASSERT_NO_THROW(r = ellipsoid().run(10, {{spec.key, v * to_si}}));
      EXPECT_GT(r.summary.EF[0], 0.05);
      ++runs;
    }
  }
  EXPECT_GE(runs, 20);
}

TEST(Beat, PassiveFillingReachesTheStaticSolution) {
  // No active stress, a near-rigid base, no pericardium, and an atrial kick held from 0.3 to
  // 0.93 of the period: 0.4 s into its plateau the filling has all but stopped (0.4% of the
  // displacement apart when measured), so the beat's state must be the static solution of
  // the FEM core at the beat's own cavity pressure (inertia and viscosity vanish with the
  // rates).
  const Ellipsoid& e = ellipsoid();
  const int frames = 30, steps = 4 * frames, probe = static_cast<int>(0.75 * steps);
  Points at_probe;
  io::Parameters p = io::parse_parameters(kEllipsoid, "test.yaml", beat::beat_schema());
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, double>>{{"beat.frames", frames},
                                                   {"active.sigma0", 0},
                                                   {"active.k0", 0},
                                                   {"active.mu", 0},  // no contractile damping
                                                   {"boundary.k_b", 1e11},  // 1e5 kPa/mm
                                                   {"boundary.pericardium_stiffness", 0},
                                                   {"atrium.t_up", 0.3},
                                                   {"atrium.t_down", 0.93}})
    p.set_si(key, value);
  beat::BeatOptions o;
  o.on_step = [&](int step, double, const Points& x) {
    if (step == probe) at_probe = x;
  };
  const auto r =
      beat::simulate_beat(e.land.mesh, e.land.surfaces, beat::beat_parameters(p), o, "ellipsoid");
  const double P = r.curves.numbers("P_LV_kPa")[probe], V = r.curves.numbers("V_LV_mL")[probe];
  const double V0 = r.curves.numbers("V_LV_mL")[0];
  EXPECT_GT(V, V0 * 1.005);  // the kick has filled the ventricle
  const mech::StaticProblem sp = mech::parse_static_problem(
      fmt::format("material: {{law: mooney_rivlin, c1: 7 kPa, c2: 7 kPa}}\n"
                  "volume: {{treatment: nodal, K: 13 MPa, element_fraction: 0.0005}}\n"
                  "fixed: [4]\ncavity: 1\nstages:\n  - {{steps: 8, cavity_pressure: {} kPa}}\n",
                  P),
      "static.yaml");
  const auto s = mech::run_static_problem(sp, e.land.mesh, e.land.surfaces, "ellipsoid", nullptr);
  // Largest nodal difference against the displacement at the probe step.
  const double diff = (s.x - at_probe).colwise().norm().maxCoeff();
  const double disp = (at_probe - e.land.mesh.points).colwise().norm().maxCoeff();
  std::printf("static against the beat: %.3g mm of %.3g mm\n", diff * 1e3, disp * 1e3);
  EXPECT_LT(diff, 0.01 * disp);
}

TEST(Beat, EnergyBalanceClosesAsTheStepShrinks) {
  // Over a beat: the work of the cavity pressure and of the active stress against the change
  // of the stored, kinetic and boundary energies and the viscous dissipation. What the scheme
  // dissipates on its own is the imbalance, which must vanish at first order in dt for
  // backward Euler; BDF2's is smaller at every step and at T/80 already at the level the
  // Newton tolerance and the trapezoidal work sums leave.
  double imbalance[2][3];
  for (int order : {1, 2})
    for (int k = 0; k < 3; ++k) {
      const beat::EnergyBalance e =
          ellipsoid().run(10 << k, {{"beat.order", order}}).summary.energy;
      std::printf(
          "order %d, dt = T/%d: pressure %.4e, active %.4e, stored %.4e, kinetic %.3e, boundary "
          "%.3e, viscous %.4e, imbalance %.3e J\n",
          order, 40 << k, e.pressure_work, e.active_work, e.stored_change, e.kinetic_change,
          e.boundary_change, e.viscous_dissipation, e.imbalance());
      // Every term has its physical sign: the active stress works on the tissue, the loop's
      // pressure work is the (negative) stroke work, and the viscosity dissipates.
      EXPECT_GT(e.active_work, 0);
      EXPECT_LT(e.pressure_work, 0);
      EXPECT_GT(e.viscous_dissipation, 0);
      imbalance[order - 1][k] = std::abs(e.imbalance()) / e.active_work;
    }
  // Measured, backward Euler: 0.35%, 0.073% and 0.011% of the active work; BDF2: 0.25%,
  // 0.0096% and 0.031% (its error terms change sign between T/80 and T/160). Stated: under
  // 1% from T/80 on, backward Euler at least first order, BDF2 under 0.05% from T/80 on and
  // a fifth of its T/40 imbalance at T/160.
  EXPECT_LT(imbalance[0][1], 0.01);
  EXPECT_GT(imbalance[0][0] / imbalance[0][1], 2.0);
  EXPECT_GT(imbalance[0][1] / imbalance[0][2], 2.0);
  EXPECT_LT(imbalance[1][1], 5e-4);
  EXPECT_LT(imbalance[1][2], 5e-4);
  EXPECT_LT(imbalance[1][2], 0.2 * imbalance[1][0]);
  // With dashpots on the base (a Robin condition), their dissipation enters the balance.
  const beat::EnergyBalance d = ellipsoid().run(20, {{"boundary.c_b", 1e6}}).summary.energy;
  std::printf("with base dashpots: boundary dissipation %.3e J, imbalance %.3e J\n",
              d.boundary_dissipation, d.imbalance());
  EXPECT_GT(d.boundary_dissipation, 0);
  EXPECT_LT(std::abs(d.imbalance()) / d.active_work, 0.01);
}
