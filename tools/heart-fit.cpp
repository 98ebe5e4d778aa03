// heart-fit: the derivative-free baseline for the UT calibration. NLopt's BOBYQA or
// Nelder-Mead on the same observations, from the same X0, with one simulation per evaluation,
// each a run folder (runs/NNN/params.yaml, curves.csv, log, status) like the sigma points.
// A run folder whose params.yaml and curves.csv are already there is reused, so an
// interrupted fit resumes (the optimiser is deterministic).
#include <spdlog/spdlog.h>

#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/design.h"
#include "heart/calibrate/optimiser.h"
#include "heart/calibrate/run_results.h"
#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/io/csv.h"

using namespace heart;
using namespace heart::calibrate;

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-fit",
      "Derivative-free calibration (NLopt BOBYQA or Nelder-Mead), the baseline for heart-ut:\n"
      "the same parameters, coordinates (ln x scaled by half the range), bounds (the ranges)\n"
      "and observations; the objective is the sum of squared relative errors. Each evaluation\n"
      "runs --simulate with --params runs/NNN/params.yaml -o runs/NNN/curves.csv appended.\n"
      "Writes history.csv (every evaluation: parameters, observations, errors) and the best\n"
      "parameter set.",
      "  heart-fit --calibrate active.sigma0,active.mu,passive.K,lv.R_p --observed volumes.csv \\\n"
      "            --simulate 'heart-simulate --mesh ep/activated.vtu --surfaces "
      "mesh/surfaces.vtp' -o fit");
  auto& app = tool.app();
  std::string params, keys, observed, observe = "LV.V_min,LV.q_max,LV.q_min", command, out_dir;
  FitOptions o;
  app.add_option("--params", params, "X0 (YAML; defaults for the rest)");
  app.add_option("--calibrate", keys, "Schema keys, comma-separated")->required();
  app.add_option("--observed", observed, "Observed volume curve (volumes.csv)")->required();
  app.add_option("--observe", observe, "Observations")->capture_default_str();
  app.add_option("--simulate", command, "The simulation command (heart-simulate with its mesh)")
      ->required();
  app.add_option("--method", o.method, "bobyqa or neldermead")
      ->check(CLI::IsMember({"bobyqa", "neldermead"}))
      ->capture_default_str();
  app.add_option("--max-evals", o.max_evaluations, "Evaluation budget")->capture_default_str();
  app.add_option("--tol", o.tolerance_pct, "Stop when every observation is within this %")
      ->capture_default_str();
  app.add_option("--initial-step", o.initial_step, "First step, in prior standard deviations")
      ->capture_default_str();
  app.add_option("-o,--output", out_dir, "Folder for the runs, history.csv, params.yaml")
      ->required();
  return tool.run(argc, argv, [&] {
    const auto& schema = beat::beat_schema();
    const ParameterSpace space = space_from_keys(keys, schema);
    const auto obs_keys = parse_observation_keys(observe);
    const ObservedCurves data = read_observed(observed, std::nullopt, std::nullopt);
    io::Parameters base =
        params.empty() ? io::Parameters(schema) : io::read_parameters(params, schema);
    base.set_si("beat.period", data.period);
    base.set_si("beat.frames", static_cast<double>(data.t.size()));
    const std::filesystem::path dir(out_dir);
    const Simulate simulate = [&](std::size_t k, const io::Parameters& p) {
      return run_in_folder(dir / run_name(k), p, command);
    };
    const FitResult r = fit_observations(space, base, data, obs_keys, o, simulate);
    const FitEvaluation& best = r.history[r.best];
    spdlog::info("{} after {} evaluations: best max error {:.3f}% (evaluation {})", r.stop_reason,
                 r.history.size(), best.max_error_pct, r.best);
    io::Table h;
    std::vector<std::string> cols = {"evaluation"};
    for (const auto& v : space.parameters()) cols.push_back(v.key + "_" + v.unit);
    for (const auto& k : obs_keys) cols.push_back(k.column());
    for (const auto& k : obs_keys) cols.push_back(k.name() + "_error_pct");
    cols.insert(cols.end(), {"objective", "max_error_pct", "best_max_error_pct"});
    h.set_columns(cols);
    double best_so_far = 1e300;
    for (std::size_t k = 0; k < r.history.size(); ++k) {
      const auto& e = r.history[k];
      best_so_far = std::min(best_so_far, e.max_error_pct);
      std::vector<std::string> row = {std::to_string(k)};
      for (std::size_t i = 0; i < space.size(); ++i)
        row.push_back(io::format_number(space[i].to_unit(space[i].to_x(e.theta[Eigen::Index(i)]))));
      for (Eigen::Index i = 0; i < e.z.size(); ++i) row.push_back(io::format_number(e.z[i]));
      for (Eigen::Index i = 0; i < e.z.size(); ++i)
        row.push_back(io::format_number(e.error_pct[i], 6));
      row.insert(row.end(),
                 {io::format_number(e.objective, 6), io::format_number(e.max_error_pct, 6),
                  io::format_number(best_so_far, 6)});
      h.add_row(row);
    }
    cli::OutputFiles out;
    io::write_csv(out.add(dir / "history.csv"), h);
    io::write_parameters(out.add(dir / "params.yaml"), space.apply(base, best.theta));
    out.commit();
  });
}
