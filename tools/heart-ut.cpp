// heart-ut: Unscented Transform calibration of the beat's parameters (paper, section 2.4).
//   sigma   the 2n+1 sigma-point runs around X0 (or around the last iteration's X_new)
//   update  the observations of those runs, eq. 7, X_new and the next iteration's spread
//   errors  a verification run against the observed curve (Table 3) and its shifted curves
#include <spdlog/spdlog.h>

#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/calibration.h"
#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/io/csv.h"

namespace {

using namespace heart;
using namespace heart::calibrate;

struct DataArgs {
  std::string observed, observe = "LV.V_min,LV.q_max,LV.q_min";
  std::optional<double> period;
  std::optional<int> harmonics;
  bool no_shift = false;

  void add_to(CLI::App* app, bool required = true) {
    auto* o = app->add_option("--observed", observed,
                              "Observed volume curve (volumes.csv: t_s, V_LV_mL, V_RV_mL at the "
                              "image frames, one beat)");
    if (required) o->required();
    app->add_option("--observe", observe,
                    "Observations, comma-separated: LV. or RV. with V_min, q_max, q_min, EDV, ESV, "
                    "EF, P_max")
        ->capture_default_str();
    app->add_option("--period", period,
                    "Heart period of the observed curve in s (default: from "
                    "its frames)");
    app->add_option("--smooth-harmonics", harmonics,
                    "Differentiate both curves through a Fourier fit of N harmonics");
    app->add_flag("--no-shift", no_shift,
                  "Compare at the simulation's own times (no time shift onto the data)");
  }
  ObservedCurves data() const { return read_observed(observed, period, harmonics); }
};

void sigma(const std::string& params, const std::string& calibrate_keys,
           const std::string& space_file, const std::string& previous, const std::string& observed,
           const UtSettings& ut, const std::string& output) {
  const auto& schema = beat::beat_schema();
  Study study(schema);
  if (!previous.empty()) {
    if (!params.empty() || !calibrate_keys.empty() || !space_file.empty())
      fail_input(
          "--previous continues a calibration: --params, --calibrate and --space come "
          "from it");
    study = next_study(previous, schema);
    spdlog::info("iteration {} from {}: sigma points around its X_new", study.iteration, previous);
  } else {
    if (calibrate_keys.empty() == space_file.empty())
      fail_input("give --calibrate KEYS or --space FILE (one of them)");
    const ParameterSpace space = space_file.empty() ? space_from_keys(calibrate_keys, schema)
                                                    : read_space(space_file, schema);
    io::Parameters base =
        params.empty() ? io::Parameters(schema) : io::read_parameters(params, schema);
    if (!observed.empty()) {
      // The beat is simulated over the observed period and sampled at its frames.
      const ObservedCurves d = read_observed(observed, std::nullopt, std::nullopt);
      base.set_si("beat.period", d.period);
      base.set_si("beat.frames", static_cast<double>(d.t.size()));
      spdlog::info("{}: {} frames over {:.4g} s: beat.period and beat.frames set from it", observed,
                   d.t.size(), d.period);
    }
    study = sigma_design(space, base, space.prior_sd(), ut);
  }
  const UtWeights w = ut_weights(static_cast<int>(study.space.size()), study.ut);
  spdlog::info(
      "{} parameters, {} runs; alpha {}, beta {}, kappa {}: gamma {:.4g}, Wm0 {:.6g}, Wc0 {:.6g}, "
      "Wi {:.6g}",
      study.space.size(), study.runs.size(), study.ut.alpha, study.ut.beta, study.ut.kappa, w.gamma,
      w.wm0, w.wc0, w.wi);
  cli::OutputFiles out;
  write_study(study, output, out);
  out.commit();
}

}  // namespace

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-ut",
      "Unscented Transform calibration (Marchesseau et al., section 2.4, eqs. 6-8).\n"
      "  sigma   writes a study folder: design.yaml, base.yaml (X0), design.csv and one run\n"
      "          folder per sigma point (runs/NNN/params.yaml, 2n+1 of them), with C_X from\n"
      "          the parameters' ranges (sd: half the range, in ln x for positive ranges)\n"
      "  update  reads the runs' curves.csv, the observed curve, and writes X_new (eq. 7) with\n"
      "          the covariances, the posterior correlation and the next iteration's spread\n"
      "  errors  compares a verification run with the observed curve (the paper's Table 3)",
      "  heart-ut sigma --params X0.yaml --calibrate active.sigma0,active.mu,passive.K,lv.R_p \\\n"
      "                 --observed volumes.csv -o ut1\n"
      "  (run heart-simulate --params ut1/runs/NNN/params.yaml ... -o ut1/runs/NNN/curves.csv)\n"
      "  heart-ut update ut1 --observed volumes.csv -o ut1/params_new.yaml\n"
      "  heart-ut sigma --previous ut1 -o ut2\n"
      "  heart-ut errors verify/curves.csv --observed volumes.csv -o errors.csv --aligned "
      "curves.csv");
  auto& app = tool.app();
  app.require_subcommand(1);
  app.fallthrough();  // --quiet, --verbose after the subcommand too

  auto* s = app.add_subcommand("sigma", "Write the 2n+1 sigma-point runs");
  std::string params, keys, space_file, previous, observed_for_sigma, out_dir;
  UtSettings ut;
  s->add_option("--params", params, "X0: the base parameter set (YAML; defaults for the rest)");
  s->add_option("--calibrate", keys,
                "Schema keys to calibrate, comma-separated (the paper's X4: "
                "active.sigma0,active.mu,passive.K,lv.R_p)");
  s->add_option("--space", space_file, "Space file (YAML) with the keys and their own ranges");
  s->add_option("--previous", previous, "Continue from this iteration's folder (after update)");
  s->add_option("--observed", observed_for_sigma,
                "Observed curve: beat.period and beat.frames are set from it");
  s->add_option("--alpha", ut.alpha, "Spread of the sigma points")->capture_default_str();
  s->add_option("--beta", ut.beta, "Prior distribution (2: Gaussian)")->capture_default_str();
  s->add_option("--kappa", ut.kappa, "Secondary scaling")->capture_default_str();
  s->add_option("-o,--output", out_dir, "Study folder to write")->required();

  auto* u = app.add_subcommand("update", "X_new from the runs' observations (eq. 7)");
  std::string study_dir, params_out, form = "paper", spread = "follow";
  DataArgs data_args;
  IterationOptions it;
  double noise_pct = 0.1;
  u->add_option("study", study_dir, "Study folder written by heart-ut sigma")->required();
  data_args.add_to(u);
  u->add_option("--noise", noise_pct,
                "Observation noise R: standard deviation in % of each observed value")
      ->capture_default_str();
  u->add_option("--form", form,
                "paper: eqs. 6-8 about the UT mean; centred: about the centre run (Gauss-Newton)")
      ->check(CLI::IsMember({"paper", "centred"}))
      ->capture_default_str();
  u->add_option("--damping", it.update.damping, "Levenberg-Marquardt damping of Cov(Z,Z) (0: none)")
      ->capture_default_str();
  it.update.max_step = 1;
  u->add_option("--max-step", it.update.max_step,
                "Limit the step to this many prior standard deviations (0: none); the prior's "
                "own spread by default, which a linearisation from the sigma points cannot "
                "be trusted beyond")
      ->capture_default_str();
  u->add_option("--tol", it.tolerance_pct,
                "Converged when the centre run is within this % of every observation")
      ->capture_default_str();
  u->add_option("--spread", spread, "Next iteration's spread: follow (the step) or fixed")
      ->check(CLI::IsMember({"follow", "fixed"}))
      ->capture_default_str();
  u->add_option("--spread-factor", it.spread_factor, "With --spread fixed: sd_next = F sd")
      ->capture_default_str();
  std::string fine_centre;
  u->add_option("--fine-centre", fine_centre,
                "Multi-fidelity: the run folder of the centre (runs/000's parameters) on the fine "
                "mesh; the sigma points' covariances stay the coarse model's");
  std::string previous_iteration;
  u->add_option("--previous", previous_iteration,
                "Multi-fidelity from the second iteration: the previous iteration's folder (its "
                "fine/ run), to correct the coarse Jacobian by the fine model's last step");
  u->add_option("-o,--output", params_out,
                "X_new as a complete parameter file (default: "
                "STUDY/params_new.yaml)");

  auto* c =
      app.add_subcommand("check",
                         "Whether a study's centre run (the last X_new) already matches: prints "
                         "'converged' or 'not converged' on stdout");
  std::string check_dir;
  double check_tol = 0.5;
  DataArgs check_args;
  c->add_option("study", check_dir, "Study folder whose runs/000 has run, or a run folder")
      ->required();
  check_args.add_to(c);
  c->add_option("--tol", check_tol, "Tolerance, % of each observation")->capture_default_str();

  auto* e = app.add_subcommand("errors", "A verification run's errors against the data");
  std::string curves, errors_out, aligned_out;
  DataArgs verify_args;
  verify_args.observe = "LV.V_min,LV.q_max,LV.q_min";
  e->add_option("curves", curves, "The verification run's folder or its curves.csv")->required();
  verify_args.add_to(e);
  e->add_option("-o,--output", errors_out, "errors.csv: observation,observed,simulated,error_pct")
      ->required();
  e->add_option("--aligned", aligned_out,
                "The run's curves shifted onto the observed frame times (CSV)");

  return tool.run(argc, argv, [&] {
    if (s->parsed())
      return sigma(params, keys, space_file, previous, observed_for_sigma, ut, out_dir);
    const auto& schema = beat::beat_schema();
    if (c->parsed()) {
      const auto obs_keys = parse_observation_keys(check_args.observe);
      const ObservedCurves data = check_args.data();
      // A study (its runs/000) or a run folder itself (a fine centre run).
      const std::filesystem::path dir(check_dir);
      const RunErrors e = run_errors(
          std::filesystem::exists(dir / "design.csv") ? dir / run_name(0) : dir, check_args.data(),
          parse_observation_keys(check_args.observe), !check_args.no_shift);
      const Eigen::VectorXd& err = e.error_pct;
      for (std::size_t i = 0; i < e.keys.size(); ++i)
        spdlog::info("{}: centre run {:+.3f}%", e.keys[i].name(), err[Eigen::Index(i)]);
      const bool ok = err.cwiseAbs().maxCoeff() <= check_tol;
      fmt::print("{}\n", ok ? "converged" : "not converged");
      return;
    }
    if (u->parsed()) {
      const Study study = read_study(study_dir, schema);
      const auto obs_keys = parse_observation_keys(data_args.observe);
      const ObservedCurves data = data_args.data();
      it.shift = !data_args.no_shift;
      it.fine_centre = fine_centre;
      it.previous = previous_iteration;
      if (!previous_iteration.empty() && fine_centre.empty())
        fail_input(
            "--previous corrects the coarse Jacobian of a multi-fidelity update: it needs "
            "--fine-centre");
      it.update.form = form == "centred" ? UpdateForm::centred : UpdateForm::paper;
      it.spread = spread == "fixed" ? SpreadPolicy::fixed : SpreadPolicy::follow;
      if (!(noise_pct >= 0)) fail_input("--noise must be >= 0 (got {})", noise_pct);
      it.update.noise_sd = observed_values(data, obs_keys).cwiseAbs() * (noise_pct / 100);
      const IterationResult r = ut_iteration(study_dir, study, data, obs_keys, it);
      for (std::size_t i = 0; i < obs_keys.size(); ++i)
        spdlog::info("{}: observed {:.5g} {}, centre run {:.5g}, error {:+.3f}%{}, UT mean {:.5g}",
                     obs_keys[i].name(), r.z_obs[Eigen::Index(i)], obs_keys[i].unit(),
                     r.z_centre[Eigen::Index(i)], r.centre_error_pct[Eigen::Index(i)],
                     fine_centre.empty() ? "" : " (fine centre)", r.update.z_mean[Eigen::Index(i)]);
      spdlog::info("Cov(Z,Z) + R: condition number {:.3g}; step {:.3g} prior sd{}",
                   r.update.condition, r.update.step_norm,
                   r.update.step_limited ? " (limited)" : "");
      for (std::size_t i = 0; i < study.space.size(); ++i) {
        const auto& v = study.space[i];
        spdlog::info("{}: {:.6g} -> {:.6g} {}", v.key, v.to_unit(study.base.si(v.key)),
                     v.to_unit(r.params_new.si(v.key)), v.unit);
      }
      for (const auto& k : r.clipped) spdlog::warn("{} clipped into its accepted bounds", k);
      if (r.converged)
        spdlog::info("converged: the centre run is within {}% of every observation",
                     it.tolerance_pct);
      cli::OutputFiles out;
      write_iteration(study_dir, study, obs_keys, r,
                      params_out.empty() ? std::filesystem::path(study_dir) / "params_new.yaml"
                                         : std::filesystem::path(params_out),
                      out);
      out.commit();
      return;
    }
    // errors
    const ObservedCurves data = verify_args.data();
    const RunErrors e = run_errors(
        curves, data, with_volume_summaries(parse_observation_keys(verify_args.observe), data),
        !verify_args.no_shift);
    for (std::size_t i = 0; i < e.keys.size(); ++i)
      spdlog::info("{}: observed {:.5g} {}, simulated {:.5g}, error {:+.3f}%", e.keys[i].name(),
                   e.z_obs[Eigen::Index(i)], e.keys[i].unit(), e.sim.z[Eigen::Index(i)],
                   e.error_pct[Eigen::Index(i)]);
    cli::OutputFiles out;
    io::write_csv(out.add(errors_out), e.table());
    if (!aligned_out.empty()) io::write_csv(out.add(aligned_out), e.sim.aligned);
    out.commit();
  });
}
