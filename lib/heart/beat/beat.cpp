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
      : p_(p), state_(cells), prev_(cells), start_(cells), u_(cells), rate_(cells, 0.0) {}
  // Called for each cell once per evaluation of the solid, by one thread: the cell's rate_ is
  // its own.
  void stress(int cell, double e1d, double& sigma, double& dsigma) const override {
    const mech::BcsResult r = mech::bcs_step(p_, start_[cell], u_[cell], dt_, e1d, rate_[cell]);
    rate_[cell] = r.rate;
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
      // decay can fall below zero, which no stiffness may; clipped there.
      start_[c] = {w.start(a.e_c, b.e_c), w.start(a.tau_c, b.tau_c),
                   std::max(0.0, w.start(a.k_c, b.k_c))};
    }
  }
  // Keeps the step's end states at the fibre strains e1d; returns the fibre stress per cell.
  std::vector<double> end_step(const std::vector<double>& e1d) {
    std::vector<double> sigma(state_.size());
    for (std::size_t c = 0; c < state_.size(); ++c) {
      const mech::BcsResult r = mech::bcs_step(p_, start_[c], u_[c], dt_, e1d[c], rate_[c]);
      rate_[c] = r.rate;
      prev_[c] = state_[c];
      state_[c] = r.state;
      sigma[c] = r.sigma;
    }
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
  // Per cell, the rate de_c/dt its last local solve found: where the next one starts.
  mutable std::vector<double> rate_;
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
    bool tangent = false;  // the tangent and G assembled at this state
  };

  bool evaluate(const Points& x, const double* P, bool tangent, Residual& out) const {
    const int nv = static_cast<int>(cavities.size());
    for (int c = 0; c < nv; ++c) mech.cavity_loads()[c].pressure = {P[c], P[c]};
    Eigen::VectorXd full;
    if (!std::isfinite(mech.evaluate(x, 1.0, &full, tangent))) return false;
    out.R = mech.matrix().restrict(full);
    out.merit = out.R.squaredNorm() / (force_tolerance * force_tolerance);
    out.G.resize(nv);
    out.tangent = tangent;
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
      if (!res.tangent) {
        // The tangent at the accepted state, assembled only now that another iteration is
        // due: most steps converge in one, and their last state's tangent would go unused.
        const Stopwatch ta;
        evaluate(x, P, true, res);
        rep.assembly_seconds += ta.seconds();
      }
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
          const bool ok = evaluate(y, Q, false, trial);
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
      std::swap(res, trial);
    }
    solver.count(rep);
    return rep;
  }
};

// The repolarisation times per cell, checked against the activation's.
std::vector<double> repolarisation(const TetMesh& mesh, const std::vector<double>& td,
                                   const std::string& source) {
  std::vector<double> tr = cell_means(mesh, "repolarisation_ms", source);
  for (std::size_t c = 0; c < tr.size(); ++c)
    if (!(tr[c] >= td[c]))
      fail_input("{}: cell {} repolarises ({} ms) before it activates ({} ms)", source, c,
                 tr[c] / units::ms, td[c] / units::ms);
  return tr;
}

// One run of the beat in the pieces of a time-stepping program: the setup (the model, its
// preload, the run's tolerances), one step (solved from the scheme's blended start, then
// kept or rejected) and the output (the curves' rows, the summary). The state at t_n and,
// for BDF2, at t_{n-1} (at rest before the first step) is the run's.
class BeatRun {
 public:
  BeatRun(const TetMesh& mesh, const SurfaceMesh& surfaces, const BeatParameters& params,
          const BeatOptions& options, const std::string& source);
  bool done() const { return tick_ >= total_ticks_; }
  // One step at the grid's current level, kept, or rejected (nothing kept) and the level
  // halved. RuntimeError when a step of one tick fails.
  void step();
  BeatResult finish();

 private:
  // A step being tried: its times, the scheme's start, the solved state.
  struct Trial {
    int level = 0;
    long end_tick = 0;
    double t0 = 0, t1 = 0, dt = 0, t_in_beat = 0;
    StepWeights w;
    mech::Inertia inertia;
    double V0[2] = {0, 0};
    circulation::VentricleState s0[2];
    Points x;
    double P[2] = {0, 0};
    mech::NewtonReport report;
    double V1[2] = {0, 0};  // the solved cavity volumes
    double error = 0;       // the largest local error in units of the tolerance (adaptive steps)
  };
  // Per beat: EDV (start), ESV, peak pressure, PV area, ejection time.
  struct BeatFigures {
    double EDV[2], ESV[2], peak[2], work[2];
    double ejection_start[2], ejection_time[2];  // s; the start is < 0 while the valve is shut
  };

  void set_tolerances();
  Trial begin(int level);
  bool solve(Trial& s);  // false: rejected
  void accept(Trial& s);
  void keep_energy(const Trial& s);
  void advance_history(const Trial& s);
  void start_beat();
  void add_row(double t, const circulation::Outflow* o);
  void reject(const Trial& s, const std::string& why);

  const Stopwatch clock_;
  const BeatParameters& params_;
  const BeatOptions& options_;
  const std::vector<double> td_, tr_;
  BeatModel model_;
  const std::vector<Cavity>& cavities_;
  const int nv_;
  const circulation::VentricleCirculation* circ_[2];
  const StepControl& sc_;
  const long total_ticks_;
  const std::vector<double> mass_;
  BcsField bcs_;
  BeatResult result_;
  BeatSummary& sum_ = result_.summary;
  double force_tol_ = 0, vol_tol_ = 0;
  // The state at t_n and t_{n-1}.
  Points x_, v_n_, x_prev_, v_prev_;
  double P_[2] = {0, 0}, V_[2] = {0, 0}, P_prev_[2] = {0, 0}, V_prev_[2] = {0, 0};
  circulation::VentricleState state_[2], state_prev_[2];
  double h_prev_ = 0;
  long tick_ = 0;  // the time, in ticks of the step grid
  int level_ = 0, steps_ = 0;
  // The energy balance's running terms.
  std::vector<double> e1d_, sigma_;
  double stored_ = 0, boundary_ = 0;
  std::vector<BeatFigures> beats_;
  double es_volume_ = std::numeric_limits<double>::infinity();
  // The last three accepted times and volumes, for the step's error estimate.
  double hist_t_[3] = {0, 0, 0}, hist_V_[2][3] = {};
  int history_ = 0;
  std::string first_failure_;  // of the step being tried, before halvings
};

BeatRun::BeatRun(const TetMesh& mesh, const SurfaceMesh& surfaces, const BeatParameters& params,
                 const BeatOptions& options, const std::string& source)
    : params_(params),
      options_(options),
      td_(cell_means(mesh, "activation_ms", source)),
      tr_(repolarisation(mesh, td_, source)),
      model_(mesh, surfaces, params, options.model, source, options.reference),
      cavities_(model_.cavities),
      nv_(model_.ventricles()),
      circ_{&params.lv, &params.rv},
      sc_(params.steps),
      total_ticks_(params.steps.ticks_per_beat * options.beats),
      mass_(mech::lumped_mass(model_.reference_mesh, params.passive.density)),
      bcs_(params.active, mesh.tets.size()) {
  mech::Solid& solid = *model_.solid;
  // Preload: the cavities inflated to the atrial pressures at t = 0, muscle relaxed.
  x_ = model_.preload();
  for (int v = 0; v < nv_; ++v) {
    P_[v] = model_.preload_pressure[v];
    state_[v].artery = {params.P_ar0[v], 0, 0};
    state_[v].phase = Phase::iso_contraction;
  }
  bcs_.relax(solid.fibre_strains(x_));
  sum_.preload_distance = (x_ - mesh.points).colwise().norm().maxCoeff();
  if (options.reference && sum_.preload_distance > 0.05 * units::mm)
    spdlog::warn(
        "the preloaded reference lies up to {:.3f} mm from the image's mesh: it was unloaded "
        "with other passive parameters or end-diastolic pressures (heart-unload)",
        sum_.preload_distance / units::mm);
  for (int v = 0; v < nv_; ++v) {
    V_[v] = cavity_volume(cavities_[v], x_);
    spdlog::info(
        "{} preloaded to {:.3f} kPa: volume {:.2f} mL (image mesh {:.2f} mL{}); P_ar {:.2f} kPa",
        v == 0 ? "LV" : "RV", P_[v] / units::kPa, V_[v] / units::mL,
        cavity_volume(cavities_[v], mesh.points) / units::mL,
        options.reference ? fmt::format(", unloaded reference {:.2f} mL",
                                        cavity_volume(cavities_[v], model_.reference()) / units::mL)
                          : std::string(),
        params.P_ar0[v] / units::kPa);
  }
  solid.set_fibre_stress(&bcs_);
  set_tolerances();
  result_.curves.set_columns({"t_s", "V_LV_mL", "V_RV_mL", "P_LV_kPa", "P_RV_kPa", "Par_LV_kPa",
                              "Par_RV_kPa", "Pat_LV_kPa", "Pat_RV_kPa", "q_LV_mL_s", "q_RV_mL_s",
                              "phase_LV", "phase_RV"});
  add_row(0, nullptr);
  v_n_ = v_prev_ = Points::Zero(3, mesh.points.cols());
  x_prev_ = x_;
  for (int v = 0; v < 2; ++v) V_prev_[v] = V_[v], P_prev_[v] = P_[v], state_prev_[v] = state_[v];
  sum_.ventricles = nv_;
  e1d_ = solid.fibre_strains(x_);
  sigma_.assign(mesh.tets.size(), 0.0);  // relaxed: no stress
  stored_ = solid.stored_energy(x_);
  boundary_ = model_.mechanics->boundary_energy(x_);
  level_ = sc_.start_level;
  start_beat();
  advance_history(Trial{});
}

void BeatRun::set_tolerances() {
  // Fixed tolerances for the whole run (results must vary smoothly with the parameters): the
  // forces of 10 kPa on the cavities times 1e-4, or what round-off leaves; volumes to 1e-6.
  // On the 20k phantom (docs/beat_time.md) these move every observation by less than 1e-5 of
  // itself against 1e-9 and 1e-10, at 56% of the Newton iterations; 1e-2 moves the peak
  // pressure by 0.5%.
  mech::Mechanics& mech = *model_.mechanics;
  mech.evaluate(x_, 1.0, nullptr, true);
  double F = 0;
  for (int v = 0; v < nv_; ++v) {
    F += 10 * units::kPa * mech.matrix().restrict(cavity_volume_gradient(cavities_[v], x_)).norm();
    vol_tol_ = std::max(vol_tol_, 1e-6 * V_[v]);
  }
  const double roundoff = 100 * std::numeric_limits<double>::epsilon() *
                          mech.matrix().diagonal().cwiseAbs().maxCoeff() * x_.cwiseAbs().maxCoeff();
  force_tol_ = std::max(1e-4 * F, roundoff);
  sum_.force_tolerance = force_tol_;
}

void BeatRun::add_row(double t, const circulation::Outflow* o) {
  auto fmt_num = [](double v) { return io::format_number(v, 10); };
  std::vector<std::string> row = {fmt_num(t)};
  auto per = [&](auto value) {
    for (int v = 0; v < 2; ++v) row.push_back(v < nv_ ? fmt_num(value(v)) : "");
  };
  per([&](int v) { return V_[v] / units::mL; });
  per([&](int v) { return P_[v] / units::kPa; });
  per([&](int v) { return (o ? o[v].P_ar : state_[v].artery.P) / units::kPa; });
  per([&](int v) { return (o ? o[v].P_at : P_[v]) / units::kPa; });
  per([&](int v) { return (o ? o[v].q : 0.0) / (units::mL / units::s); });
  for (int v = 0; v < 2; ++v)
    row.push_back(v < nv_ ? std::string(circulation::phase_name(state_[v].phase)) : "");
  result_.curves.add_row(row);
}

void BeatRun::start_beat() {
  sum_.energy = {};
  BeatFigures b{};
  for (int v = 0; v < nv_; ++v) {
    b.EDV[v] = b.ESV[v] = V_[v], b.peak[v] = P_[v], b.work[v] = 0;
    b.ejection_time[v] = 0;
    b.ejection_start[v] = state_[v].phase == Phase::ejection ? 0 : -1;
  }
  beats_.push_back(b);
}

BeatRun::Trial BeatRun::begin(int level) {
  Trial s;
  // 2^level ticks, less where the grid position is not a multiple of that.
  s.level = level;
  while (s.level > 0 && tick_ % (1L << s.level) != 0) --s.level;
  s.end_tick = tick_ + (1L << s.level);
  s.t0 = tick_ * sc_.tick, s.t1 = s.end_tick * sc_.tick, s.dt = s.t1 - s.t0;
  s.t_in_beat = (s.end_tick % sc_.ticks_per_beat) * sc_.tick;
  // One backward Euler step of length w.h from the blended start (heart/beat/time_scheme.h).
  const StepWeights& w = s.w = step_weights(params_.scheme, s.dt, h_prev_);
  s.inertia = {mass_, w.start(x_, x_prev_), w.start(v_n_, v_prev_), w.h, 0};
  for (int v = 0; v < nv_; ++v) {
    s.V0[v] = w.start(V_[v], V_prev_[v]);
    const circulation::WindkesselState &a = state_[v].artery, &b = state_prev_[v].artery;
    s.s0[v] = {{w.start(a.P, b.P), w.start(a.q, b.q), w.start(a.qdot, b.qdot)}, state_[v].phase};
  }
  mech::Solid& solid = *model_.solid;
  solid.set_viscosity(params_.passive.viscosity, w.h, x_, x_prev_, w.now, w.before);
  // The controls over the step (backward Euler: its end value is the step's mean), or over
  // a step's width centred on t_{n+1} (BDF2 evaluates at t_{n+1}: a mean over the step
  // would lag the contraction by h/2, a first-order error).
  if (w.before != 0)
    bcs_.begin_step(s.t1 - 0.5 * s.dt, s.t1 + 0.5 * s.dt, w, td_, tr_, params_.period);
  else
    bcs_.begin_step(s.t0, s.t1, w, td_, tr_, params_.period);
  // The mixed pressures linearised afresh at the step's predictor: the last step's last
  // tangent was at an iterate within the (loose) tolerance, not at its accepted state, and a
  // tangent linearised there stalls Newton near the tolerance (the passive filling test).
  solid.reset_linearisation();
  // Predictor: constant acceleration and linear pressures from the last two steps (constant
  // velocity on the first; the state itself if the prediction inverts an element).
  s.x = x_ + s.dt * v_n_;
  std::copy(P_, P_ + 2, s.P);
  if (h_prev_ > 0) {
    s.x += (0.5 * s.dt * s.dt / h_prev_) * (v_n_ - v_prev_);
    for (int v = 0; v < nv_; ++v) s.P[v] += (P_[v] - P_prev_[v]) * s.dt / h_prev_;
  }
  if (!std::isfinite(model_.mechanics->evaluate(s.x, 1.0, nullptr, false))) {
    s.x = x_;
    std::copy(P_, P_ + 2, s.P);
  }
  return s;
}

void BeatRun::reject(const Trial& s, const std::string& why) {
  ++sum_.rejected_steps;
  level_ = s.level - 1;
  spdlog::debug("t = {:.4f} s: step of {:.3f} ms rejected ({}), halved", s.t1, s.dt / units::ms,
                why);
}

bool BeatRun::solve(Trial& s) {
  mech::Mechanics& mech = *model_.mechanics;
  mech.set_inertia(&s.inertia);
  const Coupled coupled{mech,
                        *model_.solver,
                        cavities_,
                        circ_,
                        s.s0,
                        s.V0,
                        s.t_in_beat,
                        s.w.h,
                        force_tol_,
                        vol_tol_,
                        options_.model.newton.max_iterations};
  try {
    s.report = coupled.solve(s.x, s.P);
  } catch (const RuntimeError& e) {
    mech.set_inertia(nullptr);
    // The first failure at this time says the most (the full step's inverted elements).
    if (first_failure_.empty())
      first_failure_ = fmt::format("the beat stopped at t = {:.4f} s (step {}, {:.3f} ms): {}",
                                   s.t1, steps_ + 1, s.dt / units::ms, e.what());
    if (s.level > 0) {
      // Tried again as halves (the state is as it was).
      reject(s, e.what());
      return false;
    }
    if (first_failure_.find(e.what()) != std::string::npos) fail_runtime("{}", first_failure_);
    fail_runtime("{}; halved to {:.3f} ms, from t = {:.4f} s: {}", first_failure_, s.dt / units::ms,
                 s.t0, e.what());
  }
  first_failure_.clear();
  mech.set_inertia(nullptr);
  sum_.step_iterations += s.report.iterations;
  sum_.stalled_steps += s.report.stalled;
  for (int v = 0; v < nv_; ++v) s.V1[v] = cavity_volume(cavities_[v], s.x);
  if (sc_.adaptive() && history_ == 3) {
    for (int v = 0; v < nv_; ++v)
      s.error = std::max(s.error, std::abs(bdf2_error(hist_t_, hist_V_[v], s.t1, s.V1[v])) /
                                      (sc_.tolerance * beats_.front().EDV[v]));
    if (s.error > 1 && s.level > 0) {
      reject(s, "volume error");
      return false;
    }
  }
  return true;
}

void BeatRun::accept(Trial& s) {
  ++steps_;
  sum_.max_final_residual = std::max(sum_.max_final_residual, s.report.residuals.back());
  // Circulation and valve events.
  circulation::Outflow out[2];
  BeatFigures& b = beats_.back();
  for (int v = 0; v < nv_; ++v) {
    const double Pn = P_[v];
    const Phase before = state_[v].phase;
    const double V1 = s.V1[v];
    P_prev_[v] = P_[v];
    P_[v] = s.P[v];
    out[v] = circulation::ventricle_outflow(*circ_[v], s.s0[v], P_[v], s.t_in_beat, s.w.h);
    state_prev_[v] = state_[v];
    state_[v] = circulation::ventricle_advance(*circ_[v], s.s0[v], out[v], s.w.h);
    if (state_[v].phase != before) {
      // The crossing of the threshold pressure, interpolated in the step.
      const double threshold = (before == Phase::filling || state_[v].phase == Phase::filling)
                                   ? out[v].P_at
                                   : out[v].P_open;
      const double theta =
          std::clamp((threshold - Pn) / (P_[v] - Pn == 0 ? 1 : P_[v] - Pn), 0.0, 1.0);
      const double t = s.t0 + theta * s.dt;
      sum_.events.push_back(fmt::format("{:.5f} {} {}", t, v == 0 ? "LV" : "RV",
                                        circulation::phase_name(state_[v].phase)));
      spdlog::info("t = {:.4f} s: {} enters {} at {:.2f} kPa", t, v == 0 ? "LV" : "RV",
                   circulation::phase_name(state_[v].phase), threshold / units::kPa);
      const double te = s.t_in_beat - s.dt + theta * s.dt;
      if (state_[v].phase == Phase::ejection) b.ejection_start[v] = te;
      if (before == Phase::ejection && b.ejection_start[v] >= 0) {
        b.ejection_time[v] += te - b.ejection_start[v];
        b.ejection_start[v] = -1;
      }
    }
    b.work[v] += 0.5 * (P_[v] + Pn) * (V_[v] - V1);  // -(integral of P dV) over the loop
    sum_.energy.pressure_work += 0.5 * (P_[v] + Pn) * (V1 - V_[v]);
    V_prev_[v] = V_[v];
    V_[v] = V1;
    b.ESV[v] = std::min(b.ESV[v], V1);
    b.peak[v] = std::max(b.peak[v], P_[v]);
  }
  keep_energy(s);  // and the active states and velocities
  x_prev_ = std::move(x_);
  x_ = std::move(s.x);
  // BDF2 keeps its history across valve events: a restart there (a backward Euler step
  // after each) would hold the volume better in the first isovolumetric steps, but the step
  // it falls on moves with the parameters, and the observations would jump.
  h_prev_ = s.dt;
  tick_ = s.end_tick;
  advance_history(s);
  if (sc_.adaptive()) {
    // The next step: twice as long when the error allows it (an error of h^3, with a margin),
    // within the frame's grid.
    level_ = s.level;
    if (history_ == 3 && s.error * 8 < 0.5) ++level_;
    level_ = std::clamp(level_, 0, sc_.max_level);
  } else {
    level_ = sc_.max_level;  // back to the fixed step once the grid allows (after halvings)
  }
  if (tick_ > total_ticks_ - sc_.ticks_per_beat && V_[0] <= es_volume_) {
    es_volume_ = V_[0];
    result_.x_end_systole = x_;
  }
  add_row(s.t1, out);
  if (options_.on_step) options_.on_step(steps_, s.t1, x_);
  spdlog::debug(
      "t = {:.4f} s: {} Newton iterations, P_LV {:.3f} kPa, V_LV {:.3f} mL, mean tau_c "
      "{:.2f} kPa",
      s.t1, s.report.iterations, P_[0] / units::kPa, V_[0] / units::mL,
      bcs_.mean_tension() / units::kPa);
  if (tick_ % sc_.ticks_per_beat == 0 && tick_ < total_ticks_) start_beat();
}

void BeatRun::keep_energy(const Trial& s) {
  const mech::Solid& solid = *model_.solid;
  const std::vector<double> e1 = solid.fibre_strains(s.x), sigma1 = bcs_.end_step(e1);
  const Points v1 = (s.x - s.inertia.x_n) / s.w.h;
  EnergyBalance& E = sum_.energy;
  for (std::size_t c = 0; c < e1.size(); ++c)
    E.active_work -= solid.cell_volumes()[c] * 0.5 * (sigma_[c] + sigma1[c]) * (e1[c] - e1d_[c]);
  sigma_ = sigma1;
  // The step's eta |dE/dt|^2 h, from the solid's over its h_eff.
  E.viscous_dissipation += solid.viscous_dissipation(s.x) * s.dt / s.w.h;
  const double stored1 = solid.stored_energy(s.x);
  const double boundary1 = model_.mechanics->boundary_energy(s.x);
  E.stored_change += stored1 - stored_;
  E.boundary_change += boundary1 - boundary_;
  for (Eigen::Index n = 0; n < v1.cols(); ++n)
    E.kinetic_change += 0.5 * mass_[n] * (v1.col(n).squaredNorm() - v_n_.col(n).squaredNorm());
  const mech::NodeSprings& springs = model_.constraints.springs;
  for (std::size_t i = 0; i < springs.damping.size(); ++i)
    E.boundary_dissipation += springs.damping[i] * s.dt * v1.col(springs.nodes[i]).squaredNorm();
  stored_ = stored1;
  boundary_ = boundary1;
  e1d_ = e1;
  v_prev_ = std::move(v_n_);
  v_n_ = v1;
}

void BeatRun::advance_history(const Trial& s) {
  if (history_ == 3) {
    for (int k = 0; k < 2; ++k) {
      hist_t_[k] = hist_t_[k + 1];
      for (int v = 0; v < nv_; ++v) hist_V_[v][k] = hist_V_[v][k + 1];
    }
    --history_;
  }
  hist_t_[history_] = s.t1;
  for (int v = 0; v < nv_; ++v) hist_V_[v][history_] = V_[v];
  ++history_;
}

void BeatRun::step() {
  Trial s = begin(level_);
  if (solve(s)) accept(s);
}

BeatResult BeatRun::finish() {
  // Summary of the last beat.
  const BeatFigures& last = beats_.back();
  for (int v = 0; v < nv_; ++v) {
    sum_.EDV[v] = last.EDV[v];
    sum_.ESV[v] = last.ESV[v];
    sum_.EF[v] = (last.EDV[v] - last.ESV[v]) / last.EDV[v];
    sum_.peak_P[v] = last.peak[v];
    sum_.stroke_work[v] = last.work[v];
    sum_.power[v] = last.work[v] / params_.period;
    sum_.volume_return[v] = (V_[v] - last.EDV[v]) / last.EDV[v];
    sum_.ejection_time[v] = last.ejection_time[v];
  }
  if (beats_.size() > 1) {
    const BeatFigures& prev = beats_[beats_.size() - 2];
    for (int v = 0; v < nv_; ++v)
      sum_.beat_change =
          std::max({sum_.beat_change, std::abs(last.EDV[v] - prev.EDV[v]) / prev.EDV[v],
                    std::abs(last.ESV[v] - prev.ESV[v]) / prev.ESV[v]});
  }
  sum_.steps = steps_;
  sum_.solver = model_.solver->totals();
  sum_.seconds = clock_.seconds();
  result_.x = x_;
  return std::move(result_);
}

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
  if (options.beats < 1) fail_input("--beats must be at least 1");
  BeatRun run(mesh, surfaces, params, options, source);
  while (!run.done()) run.step();
  return run.finish();
}

}  // namespace heart::beat
