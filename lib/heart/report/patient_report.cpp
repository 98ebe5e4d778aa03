#include "heart/report/patient_report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/calibration.h"
#include "heart/calibrate/observation_vector.h"
#include "heart/calibrate/run_results.h"
#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/csv.h"
#include "heart/io/image_files.h"
#include "heart/io/parameters.h"
#include "heart/io/vtk_files.h"
#include "heart/report/document.h"
#include "heart/report/gnuplot.h"

namespace heart::report {
namespace {

namespace fs = std::filesystem;
using calibrate::ObservationKey;

std::string num(double v, int digits = 4) {
  return fmt::format("{:.{}g}", v, digits);
}

std::optional<io::Table> table_if(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  return io::read_csv(path);
}

// The quantity,value rows of a summary file as table rows.
std::vector<std::vector<std::string>> quantity_rows(const io::Table& t) {
  std::vector<std::vector<std::string>> rows;
  const auto& q = t.text("quantity");
  const auto& v = t.text("value");
  for (std::size_t i = 0; i < q.size(); ++i) rows.push_back({q[i], v[i]});
  return rows;
}

// The study folders ut1, ut2, ... that exist.
std::vector<fs::path> iterations(const fs::path& cal) {
  std::vector<fs::path> out;
  for (int k = 1; fs::exists(cal / fmt::format("ut{}", k) / "design.csv"); ++k)
    out.push_back(cal / fmt::format("ut{}", k));
  return out;
}

// A simulated run on the data's time axis: its full curve shifted by shift_s, wrapped into
// one period and sorted (for drawing), per ventricle V (mL) and P (kPa).
struct Shifted {
  std::vector<double> t;
  std::map<std::string, std::vector<double>> col;
};
Shifted shifted(const io::Table& curves, double shift, double period,
                const std::vector<std::string>& columns) {
  const auto t = curves.numbers("t_s");
  std::vector<std::size_t> order;
  std::vector<double> ts;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= period - 1e-9) break;  // one beat (the first)
    ts.push_back(std::fmod(std::fmod(t[k] + shift, period) + period, period));
    order.push_back(k);
  }
  std::vector<std::size_t> idx(ts.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return ts[a] < ts[b]; });
  Shifted s;
  for (std::size_t i : idx) s.t.push_back(ts[i]);
  for (const auto& c : columns) {
    if (!curves.has(c)) continue;
    const auto v = curves.numbers(c);
    auto& out = s.col[c];
    for (std::size_t i : idx) out.push_back(v[order[i]]);
  }
  return s;
}

// -dV/dt (mL/s) of a volume column at the data's frames, differentiated as the data are.
std::vector<double> frame_flows(const std::vector<double>& t, const std::vector<double>& V_mL,
                                double period) {
  Curve c{t, V_mL, period};
  return outflow(c);
}

struct RunCurves {
  std::string name;  // X0, calibrated
  calibrate::RunErrors errors;
  io::Table curves;
};

fs::path add_curves_figure(const calibrate::ObservedCurves& data,
                           const std::vector<RunCurves>& runs,
                           const std::vector<std::string>& sides, const fs::path& final_path,
                           cli::OutputFiles& out, fs::path& temp) {
  std::ostringstream s;
  temp = out.add(final_path);
  s << png_output(temp, 1200, 360 * int(sides.size()) + 100);
  const double T = data.period;
  // Observed: frame times, volumes and flows per side.
  std::vector<std::vector<double>> obs;
  std::map<std::string, std::vector<double>> oq;
  for (const auto& side : sides)
    oq[side] = frame_flows(data.t, data.table.numbers("V_" + side + "_mL"), T);
  for (std::size_t k = 0; k < data.t.size(); ++k) {
    std::vector<double> row = {data.t[k]};
    for (const auto& side : sides) {
      row.push_back(data.table.numbers("V_" + side + "_mL")[k]);
      row.push_back(oq[side][k]);
    }
    obs.push_back(row);
  }
  s << data_block("OBS", obs);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    std::vector<std::string> cols;
    for (const auto& side : sides) cols.push_back("V_" + side + "_mL");
    const Shifted sh = shifted(runs[r].curves, runs[r].errors.sim.shift_s, T, cols);
    std::vector<std::vector<double>> rows;
    for (std::size_t k = 0; k < sh.t.size(); ++k) {
      std::vector<double> row = {sh.t[k]};
      for (const auto& c : cols) row.push_back(sh.col.at(c)[k]);
      rows.push_back(row);
    }
    s << data_block(fmt::format("R{}", r), rows);
    // The run's flows at the frames, as the data's.
    std::vector<std::vector<double>> fr;
    std::map<std::string, std::vector<double>> q;
    for (const auto& side : sides)
      q[side] = frame_flows(data.t, runs[r].errors.sim.aligned.numbers("V_" + side + "_mL"), T);
    for (std::size_t k = 0; k < data.t.size(); ++k) {
      std::vector<double> row = {data.t[k]};
      for (const auto& side : sides) row.push_back(q[side][k]);
      fr.push_back(row);
    }
    s << data_block(fmt::format("Q{}", r), fr);
  }
  s << "set multiplot layout " << sides.size() << ",2\nset grid\nset key top right\n"
    << "set xrange [0:" << T << "]\nset xlabel 't (s)'\n";
  const char* styles[] = {"lc rgb '#1f77b4' lw 2 dt 2", "lc rgb '#d62728' lw 2"};
  for (std::size_t i = 0; i < sides.size(); ++i) {
    s << "set ylabel '" << sides[i] << " volume (mL)'\nplot $OBS using 1:" << 2 + 2 * i
      << " with points pt 7 ps 0.8 lc rgb 'black' title 'observed'";
    for (std::size_t r = 0; r < runs.size(); ++r)
      s << ", $R" << r << " using 1:" << 2 + i << " with lines " << styles[r % 2] << " title '"
        << runs[r].name << "'";
    s << "\nset ylabel '" << sides[i] << " outflow -dV/dt (mL/s)'\nplot $OBS using 1:" << 3 + 2 * i
      << " with points pt 7 ps 0.8 lc rgb 'black' title 'observed'";
    for (std::size_t r = 0; r < runs.size(); ++r)
      s << ", $Q" << r << " using 1:" << 2 + i << " with linespoints pt 6 ps 0.6 " << styles[r % 2]
        << " title '" << runs[r].name << "'";
    s << "\n";
  }
  s << "unset multiplot\n";
  run_gnuplot(s.str(), "the report's volume curves");
  return final_path;
}

void add_pv_figure(const std::vector<RunCurves>& runs, const std::vector<std::string>& sides,
                   const fs::path& temp) {
  std::ostringstream s;
  s << png_output(temp, 1200, 500);
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t i = 0; i < sides.size(); ++i) {
      const auto& c = runs[r].curves;
      const std::string V = "V_" + sides[i] + "_mL", P = "P_" + sides[i] + "_kPa";
      if (!c.has(V) || !c.has(P)) continue;
      const auto v = c.numbers(V), p = c.numbers(P);
      std::vector<std::vector<double>> rows;
      for (std::size_t k = 0; k < v.size(); ++k) rows.push_back({v[k], p[k]});
      s << data_block(fmt::format("P{}_{}", r, i), rows);
    }
  s << "set multiplot layout 1," << sides.size() << "\nset grid\nset key top right\n";
  const char* styles[] = {"lc rgb '#1f77b4' lw 2 dt 2", "lc rgb '#d62728' lw 2"};
  for (std::size_t i = 0; i < sides.size(); ++i) {
    s << "set xlabel '" << sides[i] << " volume (mL)'\nset ylabel '" << sides[i]
      << " pressure (kPa)'\nplot ";
    for (std::size_t r = 0; r < runs.size(); ++r)
      s << (r ? ", " : "") << "$P" << r << "_" << i << " using 1:2 with lines " << styles[r % 2]
        << " title '" << runs[r].name << "'";
    s << "\n";
  }
  s << "unset multiplot\n";
  run_gnuplot(s.str(), "the report's pressure-volume loops");
}

// The contour segments (in the slice's in-plane mm) where the surface triangles of the given
// tags cut the image plane k = k0, at positions x.
std::vector<std::vector<double>> slice_segments(const Image& image, double k0,
                                                const SurfaceMesh& surfaces, const Points& x,
                                                const std::vector<int>& tags) {
  std::vector<std::vector<double>> rows;
  const auto& tag =
      require_array(surfaces.cell_data, "tag", 1, surfaces.triangles.size(), "surfaces");
  const auto& id = require_array(surfaces.point_data, "mesh_point_id", 1,
                                 static_cast<std::size_t>(surfaces.points.cols()), "surfaces");
  for (std::size_t t = 0; t < surfaces.triangles.size(); ++t) {
    if (std::find(tags.begin(), tags.end(), int(tag.values[t])) == tags.end()) continue;
    Eigen::Vector3d q[3];
    for (int a = 0; a < 3; ++a)
      q[a] = image.point_to_index(x.col(Eigen::Index(id.values[surfaces.triangles[t][a]])));
    std::vector<Eigen::Vector3d> cut;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d &p0 = q[a], &p1 = q[(a + 1) % 3];
      const double d0 = p0.z() - k0, d1 = p1.z() - k0;
      if ((d0 < 0) != (d1 < 0)) cut.push_back(p0 + (p1 - p0) * (d0 / (d0 - d1)));
    }
    if (cut.size() != 2) continue;
    for (const auto& c : cut)
      rows.push_back(
          {c.x() * image.spacing.x() / units::mm, c.y() * image.spacing.y() / units::mm});
    rows.push_back({});
  }
  return rows;
}

void add_slice_figure(const fs::path& labels_path, const TetMesh& mesh, const SurfaceMesh& surf,
                      const std::optional<Points>& es, const fs::path& temp) {
  const Image im = io::read_image(labels_path);
  // The mid-ventricular slice: halfway through the slices the mesh's LV endocardium spans.
  double lo = 1e300, hi = -1e300;
  for (Eigen::Index n = 0; n < mesh.points.cols(); ++n) {
    const double k = im.point_to_index(mesh.points.col(n)).z();
    lo = std::min(lo, k), hi = std::max(hi, k);
  }
  const int k0 = std::clamp(int(std::lround(0.5 * (lo + hi))), 0, im.size[2] - 1);
  std::vector<std::vector<double>> pix;
  for (int j = 0; j < im.size[1]; ++j) {
    for (int i = 0; i < im.size[0]; ++i)
      pix.push_back({i * im.spacing.x() / units::mm, j * im.spacing.y() / units::mm,
                     double(im.data[im.offset(i, j, k0) * im.components])});
    pix.push_back({});
  }
  std::ostringstream s;
  s << png_output(temp, 900, 900 * im.size[1] / std::max(1, im.size[0]) + 60);
  s << data_block("IMG", pix)
    << data_block("ED", slice_segments(im, k0, surf, mesh.points, {1, 2, 3}));
  if (es) s << data_block("ES", slice_segments(im, k0, surf, *es, {1, 2, 3}));
  s << "set size ratio -1\nset palette defined (0 '#202020', 1 '#b0b0b0', 2 '#e8c070', 3 "
       "'#90b8e0')\nunset colorbox\nset xlabel 'i (mm)'\nset ylabel 'j (mm)'\nset title 'slice "
    << k0 << " of " << im.size[2]
    << "'\nset key outside bottom center horizontal\nplot $IMG using 1:2:3 with image "
       "notitle, $ED using 1:2 with lines lc rgb '#00c000' lw 2 title 'mesh at end-diastole'";
  if (es) s << ", $ES using 1:2 with lines lc rgb '#e00000' lw 2 title 'calibrated end-systole'";
  s << "\n";
  run_gnuplot(s.str(), "the report's slice figure");
}

}  // namespace

std::vector<fs::path> write_patient_report(const PatientReportOptions& o, cli::OutputFiles& out) {
  const fs::path P = o.patient, cal = P / "calibration";
  const fs::path verify = cal / "verify";
  if (!fs::exists(verify / "curves.csv"))
    fail_input("{}: no calibration to report (expected {}; run make calibrate first)", P.string(),
               (verify / "curves.csv").string());
  const calibrate::ObservedCurves data =
      calibrate::read_observed(o.observed, std::nullopt, std::nullopt);
  const auto keys =
      calibrate::with_volume_summaries(calibrate::parse_observation_keys(o.observe), data);
  std::vector<std::string> sides;
  for (const char* s : {"LV", "RV"})
    if (data.table.has(std::string("V_") + s + "_mL")) sides.push_back(s);
  const auto its = iterations(cal);
  std::vector<RunCurves> runs;
  if (!its.empty() && fs::exists(its.front() / "runs/000/curves.csv"))
    runs.push_back({"X0", calibrate::run_errors(its.front() / "runs/000", data, keys, true),
                    io::read_csv(its.front() / "runs/000/curves.csv")});
  runs.push_back({"calibrated", calibrate::run_errors(verify, data, keys, true),
                  io::read_csv(verify / "curves.csv")});
  const RunCurves& fit = runs.back();
  std::vector<fs::path> written;
  const fs::path md = o.out_dir / "report.md", html = o.out_dir / "report.html";
  const fs::path figs = o.out_dir / "figures";
  Document doc;
  const std::string name = fs::absolute(P).lexically_normal().filename().string();
  doc.heading(1, "heartcal: " + name);
  doc.paragraph(fmt::format(
      "Calibration of the Bestel-Clement-Sorine model to the observed volume curve {} ({} "
      "frames over {:.3f} s). Every number below is read from, or recomputed by heartcal's own "
      "functions from, the files of {}.",
      o.observed.string(), data.t.size(), data.period, P.string()));

  // Table 3.
  doc.heading(2, "Observations");
  {
    std::vector<std::string> header = {"observation", "observed"};
    for (const auto& r : runs) header.insert(header.end(), {r.name, r.name + " error %"});
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      std::vector<std::string> row = {keys[i].name() + " (" + keys[i].unit() + ")",
                                      num(fit.errors.z_obs[Eigen::Index(i)], 5)};
      for (const auto& r : runs)
        row.insert(row.end(), {num(r.errors.sim.z[Eigen::Index(i)], 5),
                               fmt::format("{:+.2f}", r.errors.error_pct[Eigen::Index(i)])});
      rows.push_back(row);
    }
    std::vector<std::string> shift = {"time shift (s)", ""};
    for (const auto& r : runs) shift.insert(shift.end(), {num(r.errors.sim.shift_s, 4), ""});
    rows.push_back(shift);
    doc.table(header, rows);
    double worst = 0;
    for (std::size_t i = 0; i < calibrate::parse_observation_keys(o.observe).size(); ++i)
      worst = std::max(worst, std::abs(fit.errors.error_pct[Eigen::Index(i)]));
    doc.paragraph(fmt::format(
        "Calibrated on {}: the largest error of those after calibration is {:.2f}%. The other "
        "rows are not fitted; the simulated curves are shifted in time by the periodic shift "
        "that best aligns their volumes with the data, sampled at the data's frames and "
        "differentiated as the data are.",
        o.observe, worst));
  }
  fs::path temp;
  const fs::path curves_png = add_curves_figure(data, runs, sides, figs / "curves.png", out, temp);
  doc.figure(curves_png, "Observed volumes and flows (points), the X0 run and the calibrated run",
             temp);
  written.push_back(curves_png);
  {
    const fs::path pv = figs / "pv_loops.png";
    const fs::path t = out.add(pv);
    add_pv_figure(runs, sides, t);
    doc.figure(pv, "Pressure-volume loops of the X0 and calibrated runs", t);
    written.push_back(pv);
  }

  // Table 2.
  doc.heading(2, "Parameters");
  if (its.empty()) {
    doc.paragraph("No UT iteration folders (calibration/utK): the parameters are not known.");
  } else {
    const io::Table first = io::read_csv(its.front() / "update.csv");
    std::optional<io::Table> last;
    fs::path last_it;
    for (const auto& it : its)
      if (fs::exists(it / "update.csv")) last = io::read_csv(it / "update.csv"), last_it = it;
    const auto& schema = beat::beat_schema();
    const io::Parameters calibrated = io::read_parameters(cal / "params.yaml", schema);
    // A synthetic patient's truth (truth.yaml), shown beside the estimate.
    std::optional<io::Parameters> truth;
    if (fs::exists(P / "truth.yaml")) truth = io::read_parameters(P / "truth.yaml", schema);
    std::vector<std::vector<std::string>> rows;
    const auto& key = first.text("parameter");
    for (std::size_t i = 0; i < key.size(); ++i) {
      const io::ParameterSpec* spec = schema.find(key[i]);
      if (!spec) fail_input("{}: unknown parameter {}", first.source(), key[i]);
      const double unit = units::parse_quantity("1", spec->unit);
      const std::string transform = first.text("transform")[i];
      std::vector<std::string> row = {key[i], spec->unit, first.text("x0")[i],
                                      num(calibrated.si(key[i]) / unit, 5)};
      if (truth) row.push_back(num(truth->si(key[i]) / unit, 5));
      row.insert(row.end(), {fmt::format("{} .. {}", num(spec->min), num(spec->max)),
                             spec->has_range()
                                 ? fmt::format("{} .. {}", num(spec->range_lo), num(spec->range_hi))
                                 : "",
                             first.text("prior_sd")[i] + (transform == "log" ? " (ln)" : ""),
                             last->text("posterior_sd")[i]});
      rows.push_back(row);
    }
    std::vector<std::string> header = {"parameter", "unit", "X0", "calibrated"};
    if (truth) header.push_back("truth");
    header.insert(header.end(), {"accepted", "Table 1 range", "prior sd", "posterior sd"});
    doc.table(header, rows);
    doc.paragraph(
        "Spreads are of ln x for parameters varied in log coordinates (a sd of 0.1 is about "
        "10%). The posterior is that of the last UT update (" +
        last_it.filename().string() +
        "); its correlations show which parameters the data "
        "cannot separate:");
    if (auto corr = table_if(last_it / "posterior_correlation.csv")) {
      std::vector<std::vector<std::string>> crow;
      for (std::size_t i = 0; i < corr->rows(); ++i) {
        std::vector<std::string> r = {corr->text("parameter")[i]};
        for (const auto& k : corr->text("parameter"))
          r.push_back(num(std::stod(corr->text(k)[i]), 3));
        crow.push_back(r);
      }
      std::vector<std::string> h = {""};
      for (const auto& k : corr->text("parameter")) h.push_back(k);
      doc.table(h, crow);
    }
  }

  // The iterations and the runs.
  doc.heading(2, "Runs");
  {
    std::vector<std::vector<std::string>> rows;
    int total = 0, failed = 0;
    double seconds = 0;
    std::vector<std::string> failures;
    auto count = [&](const fs::path& folder) {
      ++total;
      const auto outcome = calibrate::run_outcome(folder);
      if (!outcome.curves) {
        ++failed;
        failures.push_back(folder.lexically_relative(P).string() + ": " + outcome.status);
      }
      if (auto b = table_if(folder / "beat.csv"))
        for (std::size_t i = 0; i < b->rows(); ++i)
          if (b->text("quantity")[i] == "total_s") seconds += std::stod(b->text("value")[i]);
    };
    for (const auto& it : its) {
      const io::Table design = io::read_csv(it / "design.csv");
      int n = 0, bad = 0;
      for (std::size_t r = 0; r < design.rows(); ++r) {
        const fs::path run = it / calibrate::run_name(r);
        if (!fs::exists(run / "status")) continue;
        ++n;
        const int before = failed;
        count(run);
        bad += failed - before;
      }
      if (fs::exists(it / "fine/status")) count(it / "fine");
      std::string centre;
      if (auto u = table_if(it / "update_observations.csv")) {
        double worst = 0;
        for (const auto& e : u->numbers("centre_error_pct")) worst = std::max(worst, std::abs(e));
        centre = fmt::format("{:.2f}", worst);
      }
      rows.push_back({it.filename().string(), std::to_string(n), std::to_string(bad), centre});
    }
    count(verify);
    doc.table({"iteration", "runs", "failed", "largest centre error %"}, rows);
    doc.paragraph(fmt::format(
        "{} beats ran ({} failed), {:.0f} s of simulation in all ({:.1f} s each on average; side "
        "by side with make -j, the wall time is less).",
        total, failed, seconds, total ? seconds / total : 0.0));
    if (!failures.empty()) {
      std::vector<std::vector<std::string>> f;
      for (const auto& s : failures) f.push_back({s});
      doc.table({"failed run: what it said"}, f);
    }
  }

  // The model.
  doc.heading(2, "Model");
  for (const auto& [file, title] :
       {std::pair{P / "mesh/quality.csv", "Mesh quality (mesh/quality.csv)"},
        std::pair{P / "ep/activation.csv", "Activation (ep/activation.csv)"},
        std::pair{P / "ep/unload.csv", "Unloaded reference (ep/unload.csv)"}}) {
    if (auto t = table_if(file)) {
      doc.paragraph(title);
      doc.table({"quantity", "value"}, quantity_rows(*t));
    }
  }
  const fs::path mesh_path = P / "ep/activated.vtu", surf_path = P / "mesh/surfaces.vtp";
  if (!o.labels.empty() && fs::exists(o.labels) && fs::exists(mesh_path) && fs::exists(surf_path)) {
    const TetMesh mesh = io::read_tet_mesh(mesh_path);
    std::optional<Points> es;
    if (fs::exists(verify / "end_systole.vtu"))
      es = displaced_points(mesh.points, io::read_tet_mesh(verify / "end_systole.vtu").point_data,
                            (verify / "end_systole.vtu").string());
    const fs::path slice = figs / "slice.png";
    const fs::path t = out.add(slice);
    add_slice_figure(o.labels, mesh, io::read_surface(surf_path), es, t);
    doc.figure(slice,
               "Mid-ventricular slice of the label image with the mesh's endocardia and "
               "epicardium at end-diastole and at the calibrated run's end-systole",
               t);
    written.push_back(slice);
  } else {
    doc.paragraph(
        "No slice figure: it needs the label image, ep/activated.vtu and "
        "mesh/surfaces.vtp.");
  }

  // Sweeps.
  std::vector<fs::path> sweep_figs;
  if (fs::exists(P / "sensitivity"))
    for (const auto& e : fs::recursive_directory_iterator(P / "sensitivity"))
      if (e.path().extension() == ".png") sweep_figs.push_back(e.path());
  std::sort(sweep_figs.begin(), sweep_figs.end());
  if (!sweep_figs.empty()) {
    doc.heading(2, "Sensitivity");
    for (const auto& f : sweep_figs) doc.figure(f, f.lexically_relative(P).string());
  }

  std::ofstream(out.add(md)) << doc.markdown(o.out_dir);
  std::ofstream(out.add(html)) << doc.html("heartcal: " + name);
  written.insert(written.begin(), {md, html});
  return written;
}

}  // namespace heart::report

namespace heart::report {

std::vector<std::filesystem::path> write_cohort_report(
    const std::vector<std::filesystem::path>& patients, const std::filesystem::path& times,
    const std::filesystem::path& out_dir, cli::OutputFiles& out) {
  namespace fs = std::filesystem;
  if (patients.empty()) fail_input("a cohort needs at least one patient");
  std::map<std::string, std::string> seconds;
  if (!times.empty()) {
    const io::Table t = io::read_csv(times);
    for (std::size_t i = 0; i < t.rows(); ++i) seconds[t.text("patient")[i]] = t.text("seconds")[i];
  }
  // Columns: patient, then per observation of the first patient's errors.csv observed,
  // calibrated and error; then the calibrated parameters; then the wall time.
  std::vector<std::string> observations, parameters;
  struct Row {
    std::string patient;
    std::map<std::string, std::array<std::string, 3>> obs;
    std::map<std::string, std::string> par;
  };
  std::vector<Row> rows;
  for (const auto& p : patients) {
    const fs::path e = p / "calibration/errors.csv", u = p / "calibration/ut1/update.csv";
    if (!fs::exists(e))
      fail_input("{}: no calibration (expected {}: run its calibration first)", p.string(),
                 e.string());
    const io::Table err = io::read_csv(e);
    Row r{p.string(), {}, {}};
    for (std::size_t i = 0; i < err.rows(); ++i) {
      const std::string& o = err.text("observation")[i];
      if (o == "time_shift_s") continue;
      if (std::find(observations.begin(), observations.end(), o) == observations.end())
        observations.push_back(o);
      r.obs[o] = {err.text("observed")[i], err.text("simulated")[i], err.text("error_pct")[i]};
    }
    if (fs::exists(u)) {
      const io::Table up = io::read_csv(u);
      const io::Parameters cal =
          io::read_parameters(p / "calibration/params.yaml", beat::beat_schema());
      for (std::size_t i = 0; i < up.rows(); ++i) {
        const std::string& k = up.text("parameter")[i];
        const std::string& unit = up.text("unit")[i];
        const std::string col = k + "_" + unit;
        if (std::find(parameters.begin(), parameters.end(), col) == parameters.end())
          parameters.push_back(col);
        r.par[col] = io::format_number(cal.si(k) / units::parse_quantity("1", unit), 6);
      }
    }
    rows.push_back(std::move(r));
  }
  io::Table t;
  std::vector<std::string> cols = {"patient"};
  for (const auto& o : observations)
    for (const char* s : {"_observed", "_calibrated", "_error_pct"}) cols.push_back(o + s);
  for (const auto& p : parameters) cols.push_back(p);
  cols.push_back("wall_s");
  t.set_columns(cols);
  Document doc;
  doc.heading(1, "heartcal cohort");
  std::vector<std::vector<std::string>> md;
  for (const Row& r : rows) {
    std::vector<std::string> cells = {r.patient}, mdrow = {r.patient};
    for (const auto& o : observations) {
      const auto it = r.obs.find(o);
      for (int k = 0; k < 3; ++k) cells.push_back(it == r.obs.end() ? "" : it->second[size_t(k)]);
      mdrow.push_back(it == r.obs.end() ? "" : fmt::format("{:+.2f}", std::stod(it->second[2])));
    }
    for (const auto& p : parameters) {
      const auto it = r.par.find(p);
      cells.push_back(it == r.par.end() ? "" : it->second);
    }
    const auto s = seconds.find(r.patient);
    cells.push_back(s == seconds.end() ? "" : s->second);
    mdrow.push_back(s == seconds.end() ? "" : s->second);
    t.add_row(cells);
    md.push_back(mdrow);
  }
  std::vector<fs::path> written = {out_dir / "cohort.csv", out_dir / "cohort.md",
                                   out_dir / "cohort.png"};
  io::write_csv(out.add(written[0]), t);
  // The figure: each observation's error per patient.
  std::ostringstream s;
  const fs::path png_temp = out.add(written[2]);
  s << png_output(png_temp, 1100, 500);
  std::vector<std::vector<double>> pts;
  for (std::size_t o = 0; o < observations.size(); ++o) {
    for (std::size_t p = 0; p < rows.size(); ++p) {
      const auto it = rows[p].obs.find(observations[o]);
      if (it != rows[p].obs.end()) pts.push_back({double(o), std::stod(it->second[2]), double(p)});
    }
  }
  s << data_block("E", pts) << "set grid\nset ylabel 'error after calibration (%)'\nset xtics (";
  for (std::size_t o = 0; o < observations.size(); ++o)
    s << (o ? ", " : "") << "'" << observations[o] << "' " << o;
  s << ") rotate by -30\nset xrange [-0.5:" << observations.size() - 0.5
    << "]\nset palette rgb 33,13,10\nset cbtics 1\nset cblabel 'patient'\nplot $E using 1:2:3 "
       "with points pt 7 ps 1.5 lc palette notitle, 0 with lines lc rgb 'black' notitle\n";
  run_gnuplot(s.str(), "the cohort figure");
  std::vector<std::string> header = {"patient"};
  for (const auto& o : observations) header.push_back(o + " error %");
  header.push_back("wall s");
  doc.paragraph(
      fmt::format("{} patients; every value in cohort.csv, the calibrated "
                  "parameters there too.",
                  rows.size()));
  doc.table(header, md);
  doc.figure(written[2], "Errors after calibration per observation across patients", png_temp);
  std::ofstream(out.add(written[1])) << doc.markdown(out_dir);
  return written;
}

}  // namespace heart::report
