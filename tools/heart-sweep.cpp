// heart-sweep: sensitivity sweeps over the beat's parameters (paper, sections 2.3, 3.2).
//   plan     a design as a study folder (one run folder per parameter set)
//   collect  every run's observations into one table (failed runs listed, not dropped)
//   analyse  normalised sensitivities (one-at-a-time), the SVD of Cov(X, Z) and a ranked
//            parameter subset (sigma points), and the figures
#include <spdlog/spdlog.h>

#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/collect.h"
#include "heart/calibrate/sensitivity.h"
#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/io/csv.h"
#include "heart/report/gnuplot.h"
#include "heart/report/sweep_figures.h"

namespace {

using namespace heart;
using namespace heart::calibrate;

void plan(const std::string& params, const std::string& keys, const std::string& space_file,
          const std::string& design, int levels, const UtSettings& ut, const std::string& out_dir) {
  const auto& schema = beat::beat_schema();
  if (!keys.empty() && !space_file.empty()) fail_input("give --parameters or --space, not both");
  const ParameterSpace space = !space_file.empty() ? read_space(space_file, schema)
                               : !keys.empty()     ? space_from_keys(keys, schema)
                                                   : space_with_all_ranges(schema);
  const io::Parameters base =
      params.empty() ? io::Parameters(schema) : io::read_parameters(params, schema);
  const Study s = design == "oat"    ? one_at_a_time_design(space, base, levels)
                  : design == "grid" ? grid_design(space, base, levels)
                                     : sigma_design(space, base, space.prior_sd(), ut);
  spdlog::info("{} design over {} parameters: {} runs in {}/runs", design, space.size(),
               s.runs.size(), out_dir);
  cli::OutputFiles out;
  write_study(s, out_dir, out);
  out.commit();
}

void collect(const std::string& folder, const std::string& output) {
  const Study s = read_study(folder, beat::beat_schema());
  const Collected c = collect_runs(folder, s);
  for (std::size_t j = 0; j < c.status.size(); ++j)
    if (c.status[j] != "ok") spdlog::warn("{}/{}: {}", folder, run_name(j), c.status[j]);
  spdlog::info("{} of {} runs collected{}", s.runs.size() - std::size_t(c.failed), s.runs.size(),
               c.failed ? " (the others are listed with their status)" : "");
  cli::OutputFiles out;
  io::write_csv(out.add(output.empty() ? std::filesystem::path(folder) / "observations.csv"
                                       : std::filesystem::path(output)),
                c.table);
  out.commit();
}

void analyse(const std::string& folder, const std::string& out_dir_arg, bool figures) {
  const Study s = read_study(folder, beat::beat_schema());
  const std::filesystem::path out_dir = out_dir_arg.empty()
                                            ? std::filesystem::path(folder) / "analysis"
                                            : std::filesystem::path(out_dir_arg);
  const Collected c = read_collected(std::filesystem::path(folder) / "observations.csv");
  if (c.status.size() != s.runs.size())
    fail_input("{}/observations.csv has {} runs, the design {}: collect again", folder,
               c.status.size(), s.runs.size());
  cli::OutputFiles out;
  if (s.kind == "oat") {
    io::Table t;
    t.set_columns({"parameter", "observation", "dlnZ_dlnX", "range_effect_pct", "levels"});
    for (const auto& o : oat_sensitivities(s, c.Z))
      t.add_row({s.space[std::size_t(o.parameter)].key, c.keys[std::size_t(o.observation)].name(),
                 io::format_number(o.dlnz_dlnx, 6), io::format_number(o.range_pct, 6),
                 std::to_string(o.levels_used)});
    io::write_csv(out.add(out_dir / "sensitivities.csv"), t);
  } else if (s.kind == "sigma") {
    // The SVD on the paper's observations and on both ventricles' volumes and flows.
    for (const auto& [name, list] :
         {std::pair{"lv", "LV.V_min,LV.q_max,LV.q_min"},
          std::pair{"both", "LV.V_min,LV.q_max,LV.q_min,RV.V_min,RV.q_max,RV.q_min"}}) {
      const auto keys = parse_observation_keys(list);
      const SvdAnalysis a = svd_analysis(s, c.rows(keys));
      io::Table sv;
      sv.set_columns({"index", "singular_value", "parameters_loading (|U| > 0.3)"});
      for (Eigen::Index k = 0; k < a.singular.size(); ++k) {
        std::string load;
        for (Eigen::Index i = 0; i < a.U.rows(); ++i)
          if (std::abs(a.U(i, k)) > 0.3)
            load += (load.empty() ? "" : " ") + s.space[std::size_t(i)].key + "(" +
                    io::format_number(a.U(i, k), 2) + ")";
        sv.add_row({std::to_string(k + 1), io::format_number(a.singular[k], 6), load});
      }
      io::write_csv(out.add(out_dir / fmt::format("svd_{}.csv", name)), sv);
      io::Table rank;
      rank.set_columns({"rank", "parameter", "total_effect", "independent_effect", "suggested"});
      for (std::size_t k = 0; k < a.order.size(); ++k) {
        rank.add_row({std::to_string(k + 1), s.space[std::size_t(a.order[k])].key,
                      io::format_number(a.total_effect[Eigen::Index(k)], 6),
                      io::format_number(a.independent_effect[Eigen::Index(k)], 6),
                      int(k) < a.suggested ? "yes" : "no"});
        if (int(k) < a.suggested)
          spdlog::info("{} observations: rank {} {} (effect {:.3g}, independent {:.3g})", name,
                       k + 1, s.space[std::size_t(a.order[k])].key, a.total_effect[Eigen::Index(k)],
                       a.independent_effect[Eigen::Index(k)]);
      }
      io::write_csv(out.add(out_dir / fmt::format("ranking_{}.csv", name)), rank);
    }
  }
  if (figures && s.kind == "oat") report::oat_figures(folder, s, out_dir / "figures", out);
  if (figures && s.kind == "grid") report::grid_figure(s, c, out_dir / "figures", out);
  out.commit();
  spdlog::info("analysis in {}", out_dir.string());
}

}  // namespace

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-sweep",
      "Sensitivity sweeps over the beat's parameters (Marchesseau et al., sections 2.3, 3.2).\n"
      "  plan     writes a study folder: one run per parameter set (runs/NNN/params.yaml) and\n"
      "           design.csv. Designs: oat (one at a time over each range, --levels), grid (two\n"
      "           parameters, Fig. 9), sigma (the 2n+1 UT points used for the SVD, 33 runs for\n"
      "           all 16 parameters). Parameters and ranges from --parameters KEYS or --space\n"
      "           FILE; default: every parameter with a Table 1 range\n"
      "  collect  reads runs/NNN/curves.csv (or status and log) into observations.csv\n"
      "  analyse  sensitivities.csv (oat), svd_*.csv and ranking_*.csv (sigma), PNG figures",
      "  heart-sweep plan --design oat --levels 5 -o sweep\n"
      "  (run heart-simulate --params sweep/runs/NNN/params.yaml ... for each run)\n"
      "  heart-sweep collect sweep\n"
      "  heart-sweep analyse sweep");
  auto& app = tool.app();
  app.require_subcommand(1);
  app.fallthrough();
  auto* p = app.add_subcommand("plan", "Write a design");
  std::string params, keys, space_file, design = "oat", out_dir;
  int levels = 5;
  UtSettings ut;
  p->add_option("--params", params, "Base parameter set (YAML; defaults for the rest)");
  p->add_option("--parameters", keys, "Schema keys, comma-separated");
  p->add_option("--space", space_file, "Space file (YAML): keys with their ranges and levels");
  p->add_option("--design", design, "oat, grid or sigma")
      ->check(CLI::IsMember({"oat", "grid", "sigma"}))
      ->capture_default_str();
  p->add_option("--levels", levels, "Levels per parameter (oat, grid)")->capture_default_str();
  p->add_option("--alpha", ut.alpha, "UT spread (sigma)")->capture_default_str();
  p->add_option("-o,--output", out_dir, "Study folder")->required();
  auto* c = app.add_subcommand("collect", "Gather the runs' observations");
  std::string folder, output;
  c->add_option("study", folder, "Study folder")->required();
  c->add_option("-o,--output", output, "Table (default STUDY/observations.csv)");
  auto* a = app.add_subcommand("analyse", "Sensitivities, SVD, ranking and figures");
  std::string analysis_dir;
  bool no_figures = false;
  a->add_option("study", folder, "Study folder (collected)")->required();
  a->add_option("-o,--output", analysis_dir, "Folder (default STUDY/analysis)");
  a->add_flag("--no-figures", no_figures, "Tables only");
  return tool.run(argc, argv, [&] {
    if (p->parsed()) return plan(params, keys, space_file, design, levels, ut, out_dir);
    if (c->parsed()) return collect(folder, output);
    analyse(folder, analysis_dir, !no_figures);
  });
}
