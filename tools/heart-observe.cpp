// heart-observe: the observations of a volume curve (V_min, q_max, q_min, EDV, ESV, EF), and
// the time shift and relative errors against a reference curve (paper, section 2.4, Table 3).
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/io/csv.h"
#include "heart/observe/observations.h"
#include "heart/observe/volume_table.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-observe",
      "Observations of ventricular volume curves: V_min, q_max, q_min (q = -dV/dt), EDV (max V),\n"
      "ESV (min V) and EF, for each of V_LV_mL and V_RV_mL present in the input CSV (any table\n"
      "with t_s: heart-volumes' volumes.csv or heart-simulate's curves.csv).\n"
      "The curve is one beat and periodic unless --non-periodic; its period is --period, or the\n"
      "number of samples times their (even) spacing. q is a periodic central difference, or the\n"
      "derivative of a least-squares Fourier series with --smooth-harmonics N.\n"
      "To compare a finely stepped simulation with image data, sample it at the image frames\n"
      "first (--resample-frames N), so that both flows are computed the same way; otherwise\n"
      "q_max and q_min are biased.\n"
      "With --reference, also the time shift (s) that best aligns the input's volume curve with\n"
      "the reference's (least squares over one period, periodic, sub-frame) and the relative\n"
      "error of each observation against the reference's, in percent.",
      "  heart-observe volumes.csv -o observations.csv\n"
      "  heart-observe curves.csv --period 0.93 --resample-frames 30 --reference volumes.csv \\\n"
      "                -o observations.csv");
  auto& app = tool.app();
  std::string input, output, reference;
  std::optional<double> period;
  std::optional<int> harmonics, frames;
  bool non_periodic = false;
  app.add_option("curve", input, "CSV with t_s and V_LV_mL and/or V_RV_mL")->required();
  app.add_option("-o,--output", output, "observations.csv to write")->required();
  app.add_option("--period", period, "Heart period in s");
  app.add_flag("--non-periodic", non_periodic,
               "The curve does not close (one simulated beat, prospective gating)");
  app.add_option("--resample-frames", frames, "Sample at N evenly spaced frames over the period");
  app.add_option("--smooth-harmonics", harmonics, "Differentiate a Fourier fit of N harmonics");
  app.add_option("--reference", reference, "Reference (observed) curve CSV");
  std::string frames_out;
  double noise_pct = 0;
  unsigned seed = 1;
  app.add_option("--frames-out", frames_out,
                 "Also write the curve sampled at the --resample-frames frames as volumes.csv "
                 "(synthetic image data from a simulated beat)");
  app.add_option("--noise", noise_pct,
                 "With --frames-out: add Gaussian noise of this standard deviation (% of each "
                 "frame's volume)");
  app.add_option("--seed", seed, "Seed of --noise")->capture_default_str();

  return tool.run(argc, argv, [&] {
    using namespace heart;
    if (non_periodic && harmonics)
      fail_input("--smooth-harmonics needs a periodic curve, not --non-periodic");
    const io::Table table = io::read_csv(input);
    std::optional<io::Table> ref_table;
    if (!reference.empty()) ref_table = io::read_csv(reference);

    io::Table out;
    std::vector<std::string> row_names;
    std::vector<double> row;
    std::optional<double> shift;
    std::vector<std::pair<std::string, double>> errors;
    const FlowOptions options{frames, harmonics};
    int present = 0;
    for (const std::string side : {"LV", "RV"}) {
      if (!table.has("V_" + side + "_mL")) continue;
      ++present;
      const FlowCurve f = flow_curve(read_volume_curve(table, side, period, non_periodic), options);
      const auto values = named_values(observe(f));
      for (const auto& v : values) {
        row_names.push_back(side + "_" + v.name + "_" + v.unit);
        row.push_back(v.value);
      }
      if (!ref_table) continue;
      if (!ref_table->has("V_" + side + "_mL")) {
        spdlog::warn("{} has no V_{}_mL: no {} errors", reference, side, side);
        continue;
      }
      // The reference is data at its own frames: same differentiation, no resampling.
      const FlowCurve r = flow_curve(read_volume_curve(*ref_table, side, period, non_periodic),
                                     {std::nullopt, harmonics});
      const auto ref_values = named_values(observe(r));
      for (std::size_t i = 0; i < values.size(); ++i) {
        const double denom = std::abs(ref_values[i].value);
        errors.emplace_back(
            side + "_" + values[i].name + "_rel_err_pct",
            denom > 0 ? 100 * std::abs(values[i].value - ref_values[i].value) / denom : 0.0);
      }
      if (!shift) {
        if (non_periodic) fail_input("a time shift needs periodic curves, not --non-periodic");
        if (std::abs(*f.volume.period - *r.volume.period) > 1e-3 * *r.volume.period)
          spdlog::warn("periods differ: {} s ({}) and {} s ({}); the reference's is used",
                       *f.volume.period, input, *r.volume.period, reference);
        shift = best_time_shift(f.volume, r.volume);
        spdlog::info("time shift: the input delayed by {:.4f} s matches {} best", *shift,
                     reference);
      }
    }
    if (!present) fail_input("{}: no column V_LV_mL or V_RV_mL", input);
    std::optional<io::Table> frame_table;
    if (!frames_out.empty()) {
      if (!frames || non_periodic)
        fail_input("--frames-out needs --resample-frames N on a periodic curve");
      if (!(noise_pct >= 0)) fail_input("--noise must be >= 0 (got {})", noise_pct);
      std::vector<VentricleVolumes> sides;
      std::optional<double> frame_period;
      std::vector<double> t;
      for (const std::string side : {"LV", "RV"}) {
        if (!table.has("V_" + side + "_mL")) continue;
        const Curve c = resample_frames(read_volume_curve(table, side, period, false), *frames);
        sides.push_back({side, add_noise(c.v, noise_pct / 100, seed + sides.size())});
        t = c.t;
        frame_period = c.period;
      }
      frame_table = volume_table(t, frame_period, sides);
    }
    for (std::size_t i = 0; i < row.size(); ++i) out.add(row_names[i], {row[i]});
    if (shift) out.add("time_shift_s", {*shift});
    for (const auto& [name, value] : errors) out.add(name, {value});

    cli::OutputFiles files;
    io::write_csv(files.add(output), out);
    if (frame_table) io::write_csv(files.add(frames_out), *frame_table);
    files.commit();
  });
}
