#include "heart/calibrate/calibration.h"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "heart/calibrate/run_results.h"
#include "heart/core/error.h"
#include "heart/io/files.h"
#include "heart/io/yaml_files.h"

namespace heart::calibrate {

RunObservations observe_runs(const std::filesystem::path& folder, const Study& study,
                             const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                             bool shift) {
  std::vector<RunOutcome> outcomes;
  for (std::size_t j = 0; j < study.runs.size(); ++j)
    outcomes.push_back(run_outcome(folder / run_name(j)));
  require_all_succeeded(outcomes, folder.string());
  RunObservations r;
  r.Z.resize(static_cast<Eigen::Index>(keys.size()), static_cast<Eigen::Index>(outcomes.size()));
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    const SimulatedObservations s = simulated_values(*outcomes[j].curves, data, keys, shift);
    r.Z.col(static_cast<Eigen::Index>(j)) = s.z;
    r.shift_s.push_back(s.shift_s);
  }
  return r;
}

Eigen::VectorXd relative_errors_pct(const Eigen::VectorXd& z, const Eigen::VectorXd& z_obs) {
  Eigen::VectorXd e(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i)
    e[i] = z_obs[i] != 0 ? 100 * (z[i] - z_obs[i]) / std::abs(z_obs[i]) : 0;
  return e;
}

IterationResult ut_iteration(const std::filesystem::path& folder, const Study& study,
                             const ObservedCurves& data, const std::vector<ObservationKey>& keys,
                             const IterationOptions& options) {
  if (study.kind != "sigma")
    fail_input("{}: a '{}' design, not sigma points (made by heart-ut sigma)", folder.string(),
               study.kind);
  const UtWeights w = ut_weights(static_cast<int>(study.space.size()), study.ut);
  const Eigen::MatrixXd C = study.covariance();
  const Eigen::MatrixXd sigma = sigma_points(study.space.theta(study.base), C, w);
  const Eigen::MatrixXd listed = study.sigma_matrix();
  if (listed.cols() != sigma.cols())
    fail_input("{}/design.csv lists {} runs; {} parameters need 2n+1 = {}", folder.string(),
               listed.cols(), study.space.size(), sigma.cols());
  if ((listed - sigma).cwiseAbs().maxCoeff() > 1e-8 * (1 + sigma.cwiseAbs().maxCoeff()))
    fail_input(
        "{}/design.csv does not list the sigma points of design.yaml and base.yaml: the "
        "folder was edited; run heart-ut sigma again",
        folder.string());
  IterationResult r(study.base.schema());
  r.runs = observe_runs(folder, study, data, keys, options.shift);
  r.z_obs = observed_values(data, keys);
  UpdateOptions update = options.update;
  Eigen::VectorXd z_centre = r.runs.Z.col(0);
  if (!options.fine_centre.empty()) {
    RunOutcome fine = run_outcome(options.fine_centre);
    require_all_succeeded({fine}, "the fine centre run");
    update.fine_centre = simulated_values(*fine.curves, data, keys, options.shift).z;
    z_centre = update.fine_centre;
    const Eigen::VectorXd d = relative_errors_pct(update.fine_centre, r.runs.Z.col(0));
    std::string diff;
    for (Eigen::Index i = 0; i < d.size(); ++i) diff += fmt::format(" {:+.2f}%", d[i]);
    spdlog::info("multi-fidelity: the fine model's centre ({}) against the coarse one:{}",
                 options.fine_centre.string(), diff);
    if (!options.previous.empty()) {
      const Study prev = read_study(options.previous, study.base.schema());
      RunOutcome prev_fine = run_outcome(options.previous / "fine");
      require_all_succeeded({prev_fine}, "the previous iteration's fine centre run");
      update.previous_theta = study.space.theta(prev.base);
      update.previous_fine = simulated_values(*prev_fine.curves, data, keys, options.shift).z;
    }
  }
  r.z_centre = z_centre;
  r.centre_error_pct = relative_errors_pct(z_centre, r.z_obs);
  r.update = ut_update(sigma, r.runs.Z, r.z_obs, C, w, update);
  if (r.update.secant_mismatch > 0)
    spdlog::info(
        "the coarse Jacobian missed the fine model's change over the last step by {:.1f}%: "
        "corrected (Broyden)",
        100 * r.update.secant_mismatch);
  r.converged = options.tolerance_pct > 0 &&
                r.centre_error_pct.cwiseAbs().maxCoeff() <= options.tolerance_pct;
  const Eigen::VectorXd theta_new = r.converged ? sigma.col(0) : r.update.theta_new;
  r.params_new = study.space.apply(study.base, theta_new, &r.clipped);
  const double factor = options.spread == SpreadPolicy::fixed
                            ? options.spread_factor
                            : std::clamp(r.update.step_norm, 0.1, 1.0);
  r.sd_next = study.sd * factor;
  return r;
}

namespace {

void write_yaml(const std::filesystem::path& path, const YAML::Emitter& y) {
  std::ofstream f = io::open_output(path);
  f << "# heartcal: the UT iteration's outcome, read by heart-ut sigma --previous\n"
    << y.c_str() << "\n";
  io::close_output(f, path);
}

}  // namespace

void write_iteration(const std::filesystem::path& folder, const Study& study,
                     const std::vector<ObservationKey>& keys, const IterationResult& r,
                     const std::filesystem::path& params_out, cli::OutputFiles& out) {
  const auto n = static_cast<Eigen::Index>(study.space.size());
  const auto m = static_cast<Eigen::Index>(keys.size());
  {
    io::Table t;
    std::vector<double> ids;
    for (Eigen::Index j = 0; j < r.runs.Z.cols(); ++j) ids.push_back(double(j));
    t.add("run", ids);
    t.add("shift_s", r.runs.shift_s);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::VectorXd row = r.runs.Z.row(i);
      t.add(keys[size_t(i)].column(), std::vector<double>(row.data(), row.data() + row.size()));
    }
    io::write_csv(out.add(folder / "observations.csv"), t);
  }
  const Eigen::VectorXd theta_new = study.space.theta(r.params_new);
  {
    io::Table t;
    t.set_columns({"parameter", "unit", "x0", "x_new", "change_pct", "prior_sd", "posterior_sd",
                   "transform"});
    for (Eigen::Index i = 0; i < n; ++i) {
      const VariedParameter& v = study.space[size_t(i)];
      const double x0 = v.to_unit(study.base.si(v.key)), x1 = v.to_unit(r.params_new.si(v.key));
      const double post = std::sqrt(std::max(0.0, r.update.posterior(i, i)));
      t.add_row({v.key, v.unit, io::format_number(x0), io::format_number(x1),
                 io::format_number(x0 != 0 ? 100 * (x1 - x0) / std::abs(x0) : 0, 6),
                 io::format_number(study.sd[i], 8), io::format_number(post, 8),
                 v.transform == Transform::log ? "log" : "linear"});
    }
    io::write_csv(out.add(folder / "update.csv"), t);
  }
  {
    io::Table t;
    t.set_columns(
        {"observation", "unit", "observed", "centre", "ut_mean", "predicted", "centre_error_pct"});
    for (Eigen::Index i = 0; i < m; ++i)
      t.add_row({keys[size_t(i)].name(), keys[size_t(i)].unit(), io::format_number(r.z_obs[i]),
                 io::format_number(r.z_centre[i]), io::format_number(r.update.z_mean[i]),
                 io::format_number(r.update.predicted[i]),
                 io::format_number(r.centre_error_pct[i], 6)});
    io::write_csv(out.add(folder / "update_observations.csv"), t);
  }
  {
    const Eigen::MatrixXd corr = correlation(r.update.posterior);
    io::Table t;
    std::vector<std::string> names;
    for (Eigen::Index i = 0; i < n; ++i) names.push_back(study.space[size_t(i)].key);
    t.add_text("parameter", names);
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::VectorXd c = corr.col(j);
      t.add(names[size_t(j)], std::vector<double>(c.data(), c.data() + c.size()), 6);
    }
    io::write_csv(out.add(folder / "posterior_correlation.csv"), t);
  }
  {
    YAML::Emitter y;
    y << YAML::BeginMap;
    y << YAML::Key << "iteration" << YAML::Value << study.iteration;
    y << YAML::Key << "converged" << YAML::Value << r.converged;
    y << YAML::Key << "centre_max_error_pct" << YAML::Value
      << io::format_number(r.centre_error_pct.cwiseAbs().maxCoeff(), 8);
    y << YAML::Key << "step_norm_sd" << YAML::Value << io::format_number(r.update.step_norm, 8);
    y << YAML::Key << "step_limited" << YAML::Value << r.update.step_limited;
    y << YAML::Key << "condition_cov_zz" << YAML::Value << io::format_number(r.update.condition, 6);
    y << YAML::Key << "sd_next" << YAML::Value << YAML::BeginMap;
    for (Eigen::Index i = 0; i < n; ++i)
      y << YAML::Key << study.space[size_t(i)].key << YAML::Value
        << fmt::format("{}", r.sd_next[i]);
    y << YAML::EndMap;
    y << YAML::Key << "theta_new" << YAML::Value << YAML::BeginMap;
    for (Eigen::Index i = 0; i < n; ++i)
      y << YAML::Key << study.space[size_t(i)].key << YAML::Value
        << fmt::format("{}", theta_new[i]);
    y << YAML::EndMap << YAML::EndMap;
    write_yaml(out.add(folder / "update.yaml"), y);
  }
  io::write_parameters(out.add(params_out), r.params_new);
}

RunErrors run_errors(const std::filesystem::path& run, const ObservedCurves& data,
                     const std::vector<ObservationKey>& keys, bool shift) {
  io::Table curves;
  if (std::filesystem::is_directory(run)) {
    RunOutcome outcome = run_outcome(run);
    require_all_succeeded({outcome}, run.string());
    curves = std::move(*outcome.curves);
  } else {
    curves = io::read_csv(run);
  }
  RunErrors e;
  e.keys = keys;
  e.sim = simulated_values(curves, data, keys, shift);
  e.z_obs = observed_values(data, keys);
  e.error_pct = relative_errors_pct(e.sim.z, e.z_obs);
  return e;
}

io::Table RunErrors::table() const {
  io::Table t;
  t.set_columns({"observation", "observed", "simulated", "error_pct"});
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto k = Eigen::Index(i);
    t.add_row({keys[i].column(), io::format_number(z_obs[k]), io::format_number(sim.z[k]),
               io::format_number(error_pct[k], 6)});
  }
  t.add_row({"time_shift_s", "", io::format_number(sim.shift_s), ""});
  return t;
}

std::vector<ObservationKey> with_volume_summaries(std::vector<ObservationKey> keys,
                                                  const ObservedCurves& data) {
  for (const char* side : {"LV", "RV"}) {
    if (!data.table.has(std::string("V_") + side + "_mL")) continue;
    for (const char* q : {"EDV", "ESV", "EF"}) {
      const ObservationKey k{side, q};
      if (std::none_of(keys.begin(), keys.end(),
                       [&](const ObservationKey& a) { return a.name() == k.name(); }))
        keys.push_back(k);
    }
  }
  return keys;
}

Study next_study(const std::filesystem::path& previous, const io::ParameterSchema& schema) {
  return io::with_yaml_errors((previous / "update.yaml").string(), [&] {
    const Study prev = read_study(previous, schema);
    const auto path = previous / "update.yaml";
    if (!std::filesystem::exists(path))
      fail_input("{}: missing; run heart-ut update on {} first", path.string(), previous.string());
    const YAML::Node root = io::load_yaml_file(path);
    Eigen::VectorXd sd(static_cast<Eigen::Index>(prev.space.size()));
    Eigen::VectorXd theta(sd.size());
    for (std::size_t i = 0; i < prev.space.size(); ++i) {
      const std::string& key = prev.space[i].key;
      if (!root["sd_next"][key] || !root["theta_new"][key])
        fail_input("{}: no sd_next or theta_new for {}", path.string(), key);
      sd[static_cast<Eigen::Index>(i)] = root["sd_next"][key].as<double>();
      theta[static_cast<Eigen::Index>(i)] = root["theta_new"][key].as<double>();
    }
    const io::Parameters base = prev.space.apply(prev.base, theta);
    return sigma_design(prev.space, base, sd, prev.ut, prev.iteration + 1);
  });
}

}  // namespace heart::calibrate
