#include "heart/beat/beat.h"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "heart/beat/beat_model.h"
#include "heart/beat/time_scheme.h"
#include "heart/core/error.h"
#include "heart/core/stopwatch.h"
#include "heart/core/units.h"
#include "heart/mech/bcs.h"
#include "heart/mesh/cavity.h"
#include "heart/mesh/surface_repair.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart::beat {
namespace {

using circulation::Phase;

// A Newton iteration that stalls within this factor of its tolerances is accepted.
constexpr double kStallFactor = 10;

// The BCS law on every cell over the current step: the step's start (the states at t_n, or
// the BDF2 blend with t_{n-1}'s), its controls, and the states of the last two steps.
class BcsField final : public mech::FibreStress {
 public:
  BcsField(const mech::BcsParameters& p, std::size_t cells)
      : p_(p), state_(cells), prev_(cells), start_(cells), u_(cells) {}
  void stress(int cell, double e1d, double& sigma, double& dsigma) const override {
    const mech::BcsResult r = mech::bcs_step(p_, start_[cell], u_[cell], dt_, e1d);
    sigma = r.sigma;
    dsigma = r.dsigma;
  }
  // The controls averaged over [ta, tb] (heart/mech/bcs.h), the step from w's blended start.
  void begin_step(double ta, double tb, const StepWeights& w, const std::vector<double>& td,
                  const std::vector<double>& tr, double period) {
    dt_ = w.h;
    for (std::size_t c = 0; c < u_.size(); ++c) {
      u_[c] = mech::bcs_control(p_, ta, tb, td[c], tr[c], period);
      const mech::BcsState &a = state_[c], &b = prev_[c];
      // The stiffness k_c >= 0 decays at up to k_RS: BDF2's extrapolated start of a fast
      // decay can fall below zero, and a negative active stiffness makes the tangent
      // indefinite. Clipped at zero (backward Euler from zero there).
      start_[c] = {w.start(a.e_c, b.e_c), w.start(a.tau_c, b.tau_c),
                   std::max(0.0, w.start(a.k_c, b.k_c))};
    }
  }
  void end_step(const std::vector<double>& e1d) {
    for (std::size_t c = 0; c < state_.size(); ++c) {
      prev_[c] = state_[c];
      state_[c] = mech::bcs_step(p_, start_[c], u_[c], dt_, e1d[c]).state;
    }
  }
  // The end-of-step fibre stress per cell at the fibre strains e1 (before end_step).
  std::vector<double> stresses(const std::vector<double>& e1) const {
    std::vector<double> sigma(state_.size());
    for (std::size_t c = 0; c < state_.size(); ++c)
      sigma[c] = mech::bcs_step(p_, start_[c], u_[c], dt_, e1[c]).sigma;
    return sigma;
  }
  void relax(const std::vector<double>& e1d) {
    for (std::size_t c = 0; c < state_.size(); ++c) state_[c] = prev_[c] = {e1d[c], 0, 0};
  }
  double mean_tension() const {
    double s = 0;
    for (const auto& x : state_) s += x.tau_c;
    return state_.empty() ? 0 : s / static_cast<double>(state_.size());
  }

 private:
  mech::BcsParameters p_;
  std::vector<mech::BcsState> state_, prev_, start_;
  std::vector<mech::BcsControl> u_;
  double dt_ = 1;
};

std::vector<double> cell_means(const TetMesh& mesh, const std::string& name,
                               const std::string& source) {
  const auto& a =
      require_array(mesh.point_data, name, 1, static_cast<std::size_t>(mesh.points.cols()), source);
  std::vector<double> out(mesh.tets.size());
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    double s = 0;
    for (int v : mesh.tets[c]) s += a.values[v];
    out[c] = s / 4 * units::ms;
  }
  return out;
}

// One time step of the coupled problem: Newton on the positions and the cavity pressures,
//   R(x, P) = f(x) - sum_c P_c G_c(x) = 0,   r_c = V_c(x) - V_c^n + dt q_c(P_c) = 0,
// eliminating dP_c = w_c (-r_c - G_c' dx), w_c = 1/(dt q_c'), so that
//   (K + sum_c w_c G_c G_c') dx = -R - sum_c w_c r_c G_c
// (Woodbury on one factorisation). The volumes are residuals of their own, not penalties in
// the forces: a full step that misses a volume by O(dx^2) is corrected next iteration instead
// of being multiplied by the stiff w_c of the isovolumetric phases.
struct Coupled {
  mech::Mechanics& mech;
  mech::StaticSolver& solver;
  const std::vector<Cavity>& cavities;
  const circulation::VentricleCirculation* const* circ;
  const circulation::VentricleState* state;
  const double* Vn;
  double t_in_beat, dt;
  double force_tolerance, volume_tolerance;
  int max_iterations;

  struct Residual {
    Eigen::VectorXd R;
    double r[2] = {0, 0}, dq[2] = {0, 0};
    std::vector<Eigen::VectorXd> G;
    double merit = 0;
  };

  bool evaluate(const Points& x, const double* P, bool tangent, Residual& out) const {
    const int nv = static_cast<int>(cavities.size());
    for (int c = 0; c < nv; ++c) mech.cavity_loads()[c].pressure = {P[c], P[c]};
    Eigen::VectorXd full;
    if (!std::isfinite(mech.evaluate(x, 1.0, &full, tangent))) return false;
    out.R = mech.matrix().restrict(full);
    out.merit = out.R.squaredNorm() / (force_tolerance * force_tolerance);
    out.G.resize(nv);
    for (int c = 0; c < nv; ++c) {
      const auto o = circulation::ventricle_outflow(*circ[c], state[c], P[c], t_in_beat, dt);
      out.r[c] = cavity_volume(cavities[c], x) - Vn[c] + dt * o.q;
      out.dq[c] = o.dq;
      out.merit += std::pow(out.r[c] / volume_tolerance, 2);
      if (tangent) out.G[c] = mech.matrix().restrict(cavity_volume_gradient(cavities[c], x));
    }
    return true;
  }

  // x and P in: the predictor; out: the converged state. RuntimeError with the histories.
  mech::NewtonReport solve(Points& x, double* P) const {
    const int nv = static_cast<int>(cavities.size());
    mech::NewtonReport rep;
    std::string history;
    Residual res, trial;
    // Trial states that inverted an element, and the first such cell: the usual reason a step
    // fails, said in the message.
    int inversions = 0, first_cell = -1;
    auto inverted_note = [&]() -> std::string {
      if (inversions == 0) return "";
      const Eigen::Vector3d c = mech.solid().cell_centre(first_cell) / units::mm;
      return fmt::format(
          "; {} trial states inverted an element (first cell {} at ({:.1f}, "
          "{:.1f}, {:.1f}) mm)",
          inversions, first_cell, c.x(), c.y(), c.z());
    };
    const Stopwatch t0;
    if (!evaluate(x, P, true, res)) fail_runtime("the predictor inverts an element");
    rep.assembly_seconds += t0.seconds();
    for (int it = 0;; ++it) {
      double rmax = 0;
      for (int c = 0; c < nv; ++c) rmax = std::max(rmax, std::abs(res.r[c]));
      rep.residuals.push_back(res.R.norm());
      history += fmt::format(" {:.2e}/{:.1e}", res.R.norm(), rmax / units::mL);
      if (res.R.norm() <= force_tolerance && rmax <= volume_tolerance) {
        rep.converged = true;
        rep.iterations = it;
        spdlog::debug("step converged in {} Newton iterations, |R| (N) / volume residual (mL):{}",
                      it, history);
        break;
      }
      if (it == max_iterations)
        fail_runtime(
            "Newton did not converge in {} iterations{}; |R| (N) / largest volume "
            "residual (mL) per iteration:{}",
            it, inverted_note(), history);
      Points y = x;
      double Q[2] = {0, 0};
      bool inverted = true;
      double alpha = 1;
      // The Newton direction from res's tangent, and backtracking along it on the merit
      // |R|^2/tol^2 + sum r^2/tol^2: true with the accepted step in y, Q, alpha and trial.
      auto search = [&]() {
        std::vector<mech::LowRankTerm> terms;
        Eigen::VectorXd rhs = -res.R;
        double w[2];
        for (int c = 0; c < nv; ++c) {
          w[c] = 1 / (dt * res.dq[c]);
          rhs -= w[c] * res.r[c] * res.G[c];
          terms.push_back({res.G[c], w[c]});
        }
        // CG on an old factor stops once its residual, which the step leaves in the forces,
        // is a tenth of the force tolerance: a tighter solve only polishes what the
        // tolerance accepts anyway (the static solver's lower bound on its forcing term).
        const double cg_tolerance =
            std::clamp(0.1 * force_tolerance / rhs.norm(), solver.options().cg_tolerance, 0.1);
        const Eigen::VectorXd dx_free = solver.solve_tangent(rhs, terms, rep, cg_tolerance);
        const Eigen::VectorXd dx = mech.matrix().extend(dx_free);
        double dP[2];
        for (int c = 0; c < nv; ++c) dP[c] = w[c] * (-res.r[c] - res.G[c].dot(dx_free));
        for (alpha = 1; alpha > 1e-4; alpha *= 0.5) {
          for (Eigen::Index n = 0; n < x.cols(); ++n)
            y.col(n) = x.col(n) + alpha * dx.segment<3>(3 * n);
          for (int c = 0; c < nv; ++c) Q[c] = P[c] + alpha * dP[c];
          const Stopwatch ta;
          // The full step usually succeeds: assemble its tangent right away.
          const bool ok = evaluate(y, Q, alpha == 1, trial);
          rep.assembly_seconds += ta.seconds();
          inverted = inverted && !ok;
          if (!ok && mech.solid().inverted_cell() >= 0 && inversions++ == 0)
            first_cell = mech.solid().inverted_cell();
          if (ok && trial.merit <= (1 - 1e-4 * alpha) * res.merit) return true;
        }
        return false;
      };
      bool accepted = search();
      if (!accepted) {
        // The mixed pressure's tangent (heart/mech/solid.h) is the Jacobian of R only at the
        // state it was linearised at, and its direction can miss a descent of |R| elsewhere:
        // once more with the exact tangent at x.
        mech.solid().reset_linearisation();
        const Stopwatch tr;
        evaluate(x, P, true, res);
        rep.assembly_seconds += tr.seconds();
        accepted = search();
      }
      if (!accepted && res.R.norm() <= kStallFactor * force_tolerance &&
          rmax <= kStallFactor * volume_tolerance) {
        // Within reach of the tolerance, Newton can stall on the kink of the valve law
        // (heart/circulation/ventricle_flow.h: q's slope jumps from K_at to K_iso at P = P_at,
        // where a passive ventricle rests): the iterate is kept, and counted.
        spdlog::debug("Newton stalled within {}x the tolerance:{}", kStallFactor, history);
        rep.converged = rep.stalled = true;
        rep.iterations = it;
        break;
      }
      if (!accepted)
        fail_runtime("{}{}; |R| (N) / largest volume residual (mL) per iteration:{}",
                     inverted ? "every step along the Newton direction inverts an element"
                              : "no step along the Newton direction reduces the residual",
                     inverted_note(), history);
      x = y;
      for (int c = 0; c < nv; ++c) P[c] = Q[c];
      if (alpha == 1) {
        std::swap(res, trial);
      } else {
        const Stopwatch tb;
        evaluate(x, P, true, res);
        rep.assembly_seconds += tb.seconds();
      }
    }
    solver.count(rep);
    return rep;
  }
};

}  // namespace

std::vector<std::pair<std::string, double>> summary_rows(const BeatSummary& s) {
  std::vector<std::pair<std::string, double>> rows;
  const char* names[2] = {"LV", "RV"};
  for (int v = 0; v < s.ventricles; ++v) {
    const std::string n = names[v];
    rows.insert(rows.end(), {{"EDV_" + n + "_mL", s.EDV[v] / units::mL},
                             {"ESV_" + n + "_mL", s.ESV[v] / units::mL},
                             {"EF_" + n, s.EF[v]},
                             {"peak_P_" + n + "_kPa", s.peak_P[v] / units::kPa},
                             {"ejection_time_" + n + "_s", s.ejection_time[v]},
                             {"stroke_work_" + n + "_J", s.stroke_work[v]},
                             {"power_" + n + "_W", s.power[v]},
                             {"volume_return_" + n, s.volume_return[v]}});
  }
  rows.insert(rows.end(), {{"beat_change", s.beat_change},
                           {"steps", double(s.steps)},
                           {"rejected_steps", double(s.rejected_steps)},
                           {"stalled_steps", double(s.stalled_steps)},
                           {"step_newton_iterations", double(s.step_iterations)},
                           {"max_final_residual_N", s.max_final_residual},
                           {"force_tolerance_N", s.force_tolerance},
                           {"preload_distance_to_image_mm", s.preload_distance / units::mm}});
  const EnergyBalance& e = s.energy;
  rows.insert(rows.end(), {{"energy_pressure_work_J", e.pressure_work},
                           {"energy_active_work_J", e.active_work},
                           {"energy_stored_change_J", e.stored_change},
                           {"energy_kinetic_change_J", e.kinetic_change},
                           {"energy_boundary_change_J", e.boundary_change},
                           {"energy_viscous_dissipation_J", e.viscous_dissipation},
                           {"energy_boundary_dissipation_J", e.boundary_dissipation},
                           {"energy_imbalance_J", e.imbalance()}});
  const auto solver_rows = s.solver.rows();
  rows.insert(rows.end(), solver_rows.begin(), solver_rows.end());
  rows.push_back({"total_s", s.seconds});
  return rows;
}

BeatResult simulate_beat(const TetMesh& mesh, const SurfaceMesh& surfaces,
                         const BeatParameters& params, const BeatOptions& options,
                         const std::string& source) {
  const Stopwatch clock;
  if (options.beats < 1) fail_input("--beats must be at least 1");
  const std::size_t nc = mesh.tets.size();
  const Eigen::Index nn = mesh.points.cols();
  const std::vector<double> td = cell_means(mesh, "activation_ms", source);
  const std::vector<double> tr = cell_means(mesh, "repolarisation_ms", source);
  for (std::size_t c = 0; c < nc; ++c)
    if (!(tr[c] >= td[c]))
      fail_input("{}: cell {} repolarises ({} ms) before it activates ({} ms)", source, c,
                 tr[c] / units::ms, td[c] / units::ms);
  BeatResult result;
  BeatModel model(mesh, surfaces, params, options.model, source, options.reference);
  const std::vector<Cavity>& cavities = model.cavities;
  const int nv = model.ventricles();
  const circulation::VentricleCirculation* circ[2] = {&params.lv, &params.rv};
  const auto& pp = params.passive;
  mech::Solid& solid = *model.solid;
  mech::Mechanics& mech = *model.mechanics;
  mech::StaticSolver& solver = *model.solver;
  const mech::Constraints& cons = model.constraints;
  BcsField bcs(params.active, nc);

  // Preload: the cavities inflated to the atrial pressures at t = 0, muscle relaxed.
  Points x = model.preload();
  double P[2], V[2];
  circulation::VentricleState state[2];
  for (int v = 0; v < nv; ++v) {
    P[v] = model.preload_pressure[v];
    state[v].artery = {params.P_ar0[v], 0, 0};
    state[v].phase = Phase::iso_contraction;
  }
  bcs.relax(solid.fibre_strains(x));
  result.summary.preload_distance = (x - mesh.points).colwise().norm().maxCoeff();
  if (options.reference && result.summary.preload_distance > 0.05 * units::mm)
    spdlog::warn(
        "the preloaded reference lies up to {:.3f} mm from the image's mesh: it was unloaded "
        "with other passive parameters or end-diastolic pressures (heart-unload)",
        result.summary.preload_distance / units::mm);
  for (int v = 0; v < nv; ++v) {
    V[v] = cavity_volume(cavities[v], x);
    spdlog::info(
        "{} preloaded to {:.3f} kPa: volume {:.2f} mL (image mesh {:.2f} mL{}); P_ar {:.2f} kPa",
        v == 0 ? "LV" : "RV", P[v] / units::kPa, V[v] / units::mL,
        cavity_volume(cavities[v], mesh.points) / units::mL,
        options.reference ? fmt::format(", unloaded reference {:.2f} mL",
                                        cavity_volume(cavities[v], model.reference()) / units::mL)
                          : std::string(),
        params.P_ar0[v] / units::kPa);
  }
  solid.set_fibre_stress(&bcs);
  // Fixed tolerances for the whole run (results must vary smoothly with the parameters): the
  // forces of 10 kPa on the cavities times 1e-4, or what round-off leaves; volumes to 1e-6.
  // On the 20k phantom (docs/beat_time.md) these move every observation by less than 1e-5 of
  // itself against 1e-9 and 1e-10, at 56% of the Newton iterations; 1e-2 moves the peak
  // pressure by 0.5%.
  double force_tol = 0, vol_tol = 0;
  {
    mech.evaluate(x, 1.0, nullptr, true);
    double F = 0;
    for (int v = 0; v < nv; ++v) {
      F += 10 * units::kPa * mech.matrix().restrict(cavity_volume_gradient(cavities[v], x)).norm();
      vol_tol = std::max(vol_tol, 1e-6 * V[v]);
    }
    const double roundoff = 100 * std::numeric_limits<double>::epsilon() *
                            mech.matrix().diagonal().cwiseAbs().maxCoeff() *
                            x.cwiseAbs().maxCoeff();
    force_tol = std::max(1e-4 * F, roundoff);
  }
  result.summary.force_tolerance = force_tol;

  result.curves.set_columns({"t_s", "V_LV_mL", "V_RV_mL", "P_LV_kPa", "P_RV_kPa", "Par_LV_kPa",
                             "Par_RV_kPa", "Pat_LV_kPa", "Pat_RV_kPa", "q_LV_mL_s", "q_RV_mL_s",
                             "phase_LV", "phase_RV"});
  auto fmt_num = [](double v) { return io::format_number(v, 10); };
  auto add_row = [&](double t, const circulation::Outflow* o) {
    std::vector<std::string> row = {fmt_num(t)};
    auto per = [&](auto value) {
      for (int v = 0; v < 2; ++v) row.push_back(v < nv ? fmt_num(value(v)) : "");
    };
    per([&](int v) { return V[v] / units::mL; });
    per([&](int v) { return P[v] / units::kPa; });
    per([&](int v) { return (o ? o[v].P_ar : state[v].artery.P) / units::kPa; });
    per([&](int v) { return (o ? o[v].P_at : P[v]) / units::kPa; });
    per([&](int v) { return (o ? o[v].q : 0.0) / (units::mL / units::s); });
    for (int v = 0; v < 2; ++v)
      row.push_back(v < nv ? std::string(circulation::phase_name(state[v].phase)) : "");
    result.curves.add_row(row);
  };
  add_row(0, nullptr);

  const double period = params.period;
  const StepControl& sc = params.steps;
  const long total_ticks = sc.ticks_per_beat * options.beats;
  const std::vector<double> mass = mech::lumped_mass(model.reference_mesh, pp.density);
  // The state at t_n and, for BDF2, at t_{n-1} (at rest before the first step).
  Points v_n = Points::Zero(3, nn), x_prev = x, v_prev = v_n;
  double V_prev[2] = {V[0], V[1]}, P_prev[2] = {P[0], P[1]}, h_prev = 0;
  circulation::VentricleState state_prev[2] = {state[0], state[1]};
  BeatSummary& sum = result.summary;
  sum.ventricles = nv;
  // Per beat: EDV (start), ESV, peak pressure, PV area.
  struct BeatFigures {
    double EDV[2], ESV[2], work[2];
    std::vector<double> t, P[2];                 // the pressures of the beat's steps, for its peak
    double ejection_start[2], ejection_time[2];  // s; the start is < 0 while the valve is shut
  };
  std::vector<BeatFigures> beats;
  std::vector<double> e1d = solid.fibre_strains(x), sigma(nc, 0.0);  // relaxed: no stress
  double stored = solid.stored_energy(x), boundary = mech.boundary_energy(x);
  long tick = 0;  // the time, in ticks of the step grid
  auto start_beat = [&]() {
    sum.energy = {};
    BeatFigures b{};
    for (int v = 0; v < nv; ++v) {
      b.EDV[v] = b.ESV[v] = V[v], b.work[v] = 0;
      b.ejection_time[v] = 0;
      b.ejection_start[v] = state[v].phase == Phase::ejection ? 0 : -1;
    }
    b.t.push_back(tick * sc.tick);
    for (int v = 0; v < nv; ++v) b.P[v].push_back(P[v]);
    beats.push_back(b);
  };
  start_beat();
  double es_volume = std::numeric_limits<double>::infinity();
  // The last three accepted times and volumes, for the step's error estimate.
  double hist_t[3] = {0, 0, 0}, hist_V[2][3] = {{V[0], 0, 0}, {V[1], 0, 0}};
  int history = 1, level = sc.start_level, step = 0;
  std::string first_failure;  // of the step being tried, before halvings
  for (; tick < total_ticks;) {
    // The step: 2^level ticks, less where the grid position is not a multiple of that.
    int lv = level;
    while (lv > 0 && tick % (1L << lv) != 0) --lv;
    const long end_tick = tick + (1L << lv);
    const double t0 = tick * sc.tick, t1 = end_tick * sc.tick, dt = t1 - t0;
    const double t_in_beat = (end_tick % sc.ticks_per_beat) * sc.tick;
    // One backward Euler step of length w.h from the blended start (heart/beat/time_scheme.h).
    const StepWeights w = step_weights(params.scheme, dt, h_prev);
    mech::Inertia inertia{mass, w.start(x, x_prev), w.start(v_n, v_prev), w.h, 0};
    double V0[2];
    circulation::VentricleState s0[2];
    for (int v = 0; v < nv; ++v) {
      V0[v] = w.start(V[v], V_prev[v]);
      const circulation::WindkesselState &a = state[v].artery, &b = state_prev[v].artery;
      s0[v] = {{w.start(a.P, b.P), w.start(a.q, b.q), w.start(a.qdot, b.qdot)}, state[v].phase};
    }
    solid.set_viscosity(pp.viscosity, w.h, x, x_prev, w.now, w.before);
    // The controls over the step (backward Euler: its end value is the step's mean), or over
    // a step's width centred on t_{n+1} (BDF2 evaluates at t_{n+1}: a mean over the step
    // would lag the contraction by h/2, a first-order error).
    if (w.before != 0)
      bcs.begin_step(t1 - 0.5 * dt, t1 + 0.5 * dt, w, td, tr, period);
    else
      bcs.begin_step(t0, t1, w, td, tr, period);
    mech.set_inertia(&inertia);
    // The mixed pressures linearised afresh at the step's predictor: the last step's last
    // tangent was at an iterate within the (loose) tolerance, not at its accepted state, and a
    // tangent linearised there stalls Newton near the tolerance (the passive filling test).
    solid.reset_linearisation();
    // Predictor: constant acceleration and linear pressures from the last two steps (constant
    // velocity on the first; the state itself if the prediction inverts an element).
    Points x_next = x + dt * v_n;
    double P_next[2] = {P[0], P[1]};
    if (h_prev > 0) {
      x_next += (0.5 * dt * dt / h_prev) * (v_n - v_prev);
      for (int v = 0; v < nv; ++v) P_next[v] += (P[v] - P_prev[v]) * dt / h_prev;
    }
    if (!std::isfinite(mech.evaluate(x_next, 1.0, nullptr, false))) {
      x_next = x;
      std::copy(P, P + 2, P_next);
    }
    const Coupled coupled{mech,
                          solver,
                          cavities,
                          circ,
                          s0,
                          V0,
                          t_in_beat,
                          w.h,
                          force_tol,
                          vol_tol,
                          options.model.newton.max_iterations};
    mech::NewtonReport report;
    // A rejected step is tried again at half its length (nothing of it was kept): when Newton
    // fails, or when the volumes' local error exceeds the tolerance.
    auto reject = [&](const char* why) {
      ++sum.rejected_steps;
      level = lv - 1;
      spdlog::debug("t = {:.4f} s: step of {:.3f} ms rejected ({}), halved", t1, dt / units::ms,
                    why);
    };
    try {
      report = coupled.solve(x_next, P_next);
    } catch (const RuntimeError& e) {
      mech.set_inertia(nullptr);
      // The first failure at this time says the most (the full step's inverted elements).
      if (first_failure.empty())
        first_failure = fmt::format("the beat stopped at t = {:.4f} s (step {}, {:.3f} ms): {}", t1,
                                    step + 1, dt / units::ms, e.what());
      if (lv > 0) {
        reject(e.what());
        continue;
      }
      if (first_failure.find(e.what()) != std::string::npos) fail_runtime("{}", first_failure);
      fail_runtime("{}; halved to {:.3f} ms, from t = {:.4f} s: {}", first_failure, dt / units::ms,
                   t0, e.what());
    }
    first_failure.clear();
    mech.set_inertia(nullptr);
    sum.step_iterations += report.iterations;
    sum.stalled_steps += report.stalled;
    double error = 0;  // the largest local error in units of the tolerance
    if (sc.adaptive() && history == 3) {
      for (int v = 0; v < nv; ++v)
        error = std::max(
            error, std::abs(bdf2_error(hist_t, hist_V[v], t1, cavity_volume(cavities[v], x_next))) /
                       (sc.tolerance * beats.front().EDV[v]));
      if (error > 1 && lv > 0) {
        reject("volume error");
        continue;
      }
    }
    ++step;
    sum.max_final_residual = std::max(sum.max_final_residual, report.residuals.back());
    // Accept: circulation, active states, velocities.
    circulation::Outflow out[2];
    for (int v = 0; v < nv; ++v) {
      const double Pn = P[v];
      const Phase before = state[v].phase;
      const double V1 = cavity_volume(cavities[v], x_next);
      P_prev[v] = P[v];
      P[v] = P_next[v];
      out[v] = circulation::ventricle_outflow(*circ[v], s0[v], P[v], t_in_beat, w.h);
      state_prev[v] = state[v];
      state[v] = circulation::ventricle_advance(*circ[v], s0[v], out[v], w.h);
      if (state[v].phase != before) {
        // The crossing of the threshold pressure, interpolated in the step.
        const double threshold = (before == Phase::filling || state[v].phase == Phase::filling)
                                     ? out[v].P_at
                                     : out[v].P_open;
        const double theta =
            std::clamp((threshold - Pn) / (P[v] - Pn == 0 ? 1 : P[v] - Pn), 0.0, 1.0);
        const std::string e = fmt::format("{:.5f} {} {}", t0 + theta * dt, v == 0 ? "LV" : "RV",
                                          circulation::phase_name(state[v].phase));
        spdlog::info("t = {:.4f} s: {} enters {} at {:.2f} kPa", t0 + theta * dt,
                     v == 0 ? "LV" : "RV", circulation::phase_name(state[v].phase),
                     threshold / units::kPa);
        sum.events.push_back(e);
        BeatFigures& f = beats.back();
        const double te = t_in_beat - dt + theta * dt;
        if (state[v].phase == Phase::ejection) f.ejection_start[v] = te;
        if (before == Phase::ejection && f.ejection_start[v] >= 0) {
          f.ejection_time[v] += te - f.ejection_start[v];
          f.ejection_start[v] = -1;
        }
      }
      BeatFigures& b = beats.back();
      b.work[v] += 0.5 * (P[v] + Pn) * (V[v] - V1);  // -(integral of P dV) over the loop
      sum.energy.pressure_work += 0.5 * (P[v] + Pn) * (V1 - V[v]);
      V_prev[v] = V[v];
      V[v] = V1;
      b.ESV[v] = std::min(b.ESV[v], V1);
      b.P[v].push_back(P[v]);
    }
    beats.back().t.push_back(t1);
    // The energy balance of the step.
    {
      const std::vector<double> e1 = solid.fibre_strains(x_next), sigma1 = bcs.stresses(e1);
      const Points v1 = (x_next - inertia.x_n) / w.h;
      EnergyBalance& E = sum.energy;
      for (std::size_t c = 0; c < nc; ++c)
        E.active_work -= solid.cell_volumes()[c] * 0.5 * (sigma[c] + sigma1[c]) * (e1[c] - e1d[c]);
      sigma = sigma1;
      // The step's eta |dE/dt|^2 h, from the solid's over its h_eff.
      E.viscous_dissipation += solid.viscous_dissipation(x_next) * dt / w.h;
      const double stored1 = solid.stored_energy(x_next), boundary1 = mech.boundary_energy(x_next);
      E.stored_change += stored1 - stored;
      E.boundary_change += boundary1 - boundary;
      for (Eigen::Index n = 0; n < nn; ++n)
        E.kinetic_change += 0.5 * mass[n] * (v1.col(n).squaredNorm() - v_n.col(n).squaredNorm());
      for (std::size_t i = 0; i < cons.springs.damping.size(); ++i)
        E.boundary_dissipation +=
            cons.springs.damping[i] * dt * v1.col(cons.springs.nodes[i]).squaredNorm();
      stored = stored1;
      boundary = boundary1;
      bcs.end_step(e1);
      e1d = e1;
      v_prev = std::move(v_n);
      v_n = v1;
    }
    x_prev = std::move(x);
    x = std::move(x_next);
    // BDF2 keeps its history across valve events: a restart there (a backward Euler step
    // after each) would hold the volume better in the first isovolumetric steps, but the step
    // it falls on moves with the parameters, and the observations would jump.
    h_prev = dt;
    tick = end_tick;
    if (history == 3) {
      for (int k = 0; k < 2; ++k) {
        hist_t[k] = hist_t[k + 1];
        for (int v = 0; v < nv; ++v) hist_V[v][k] = hist_V[v][k + 1];
      }
      --history;
    }
    hist_t[history] = t1;
    for (int v = 0; v < nv; ++v) hist_V[v][history] = V[v];
    ++history;
    if (sc.adaptive()) {
      // The next step: twice as long when the error allows it (an error of h^3, with a margin),
      // within the frame's grid.
      level = lv;
      if (history == 3 && error * 8 < 0.5) ++level;
      level = std::clamp(level, 0, sc.max_level);
    } else {
      level = sc.max_level;  // back to the fixed step once the grid allows (after halvings)
    }
    if (tick > total_ticks - sc.ticks_per_beat && V[0] <= es_volume) {
      es_volume = V[0];
      result.x_end_systole = x;
    }
    add_row(t1, out);
    if (options.on_step) options.on_step(step, t1, x);
    spdlog::debug(
        "t = {:.4f} s: {} Newton iterations, P_LV {:.3f} kPa, V_LV {:.3f} mL, mean tau_c "
        "{:.2f} kPa",
        t1, report.iterations, P[0] / units::kPa, V[0] / units::mL,
        bcs.mean_tension() / units::kPa);
    if (tick % sc.ticks_per_beat == 0 && tick < total_ticks) start_beat();
  }
  // Summary of the last beat.
  const BeatFigures& last = beats.back();
  for (int v = 0; v < nv; ++v) {
    sum.EDV[v] = last.EDV[v];
    sum.ESV[v] = last.ESV[v];
    sum.EF[v] = (last.EDV[v] - last.ESV[v]) / last.EDV[v];
    sum.peak_P[v] = *std::max_element(last.P[v].begin(), last.P[v].end());
    sum.stroke_work[v] = last.work[v];
    sum.power[v] = last.work[v] / period;
    sum.volume_return[v] = (V[v] - last.EDV[v]) / last.EDV[v];
    sum.ejection_time[v] = last.ejection_time[v];
  }
  if (beats.size() > 1) {
    const BeatFigures& prev = beats[beats.size() - 2];
    for (int v = 0; v < nv; ++v)
      sum.beat_change =
          std::max({sum.beat_change, std::abs(last.EDV[v] - prev.EDV[v]) / prev.EDV[v],
                    std::abs(last.ESV[v] - prev.ESV[v]) / prev.ESV[v]});
  }
  sum.steps = step;
  sum.solver = solver.totals();
  sum.seconds = clock.seconds();
  result.x = x;
  return result;
}

}  // namespace heart::beat
