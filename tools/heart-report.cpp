// heart-report: the patient's calibration report (Markdown and self-contained HTML).
#include <spdlog/spdlog.h>

#include "heart/cli/output_files.h"
#include "heart/cli/tool.h"
#include "heart/core/error.h"
#include "heart/report/patient_report.h"

int main(int argc, char** argv) {
  heart::cli::Tool tool(
      "heart-report",
      "The report of a patient's calibration, from the files of its folder: observed, X0 and\n"
      "calibrated volume curves and flows, pressure-volume loops, the error table (the paper's\n"
      "Table 3), the parameters with their bounds and posterior spread and correlation (Table\n"
      "2), each UT iteration, the runs and their failures, the mesh quality, activation and\n"
      "unloading summaries, a mid-ventricular slice of the labels with the mesh at\n"
      "end-diastole and at the calibrated end-systole, and any sweep's figures. Writes\n"
      "report.md with figures/*.png beside it, and report.html with the figures embedded.\n"
      "--cohort: the table (cohort.csv, cohort.md) and figure (cohort.png: each\n"
      "observation's error across patients) of several calibrated patients.",
      "  heart-report patients/a --observed patients/a/volumes/volumes.csv \\\n"
      "               --labels patients/a/labels.mha -o patients/a/report\n"
      "  heart-report --cohort patients/a patients/b --times times.csv -o cohort");
  auto& app = tool.app();
  heart::report::PatientReportOptions o;
  std::vector<std::string> patients;
  std::string observed, labels, out_dir, times;
  bool cohort = false;
  app.add_option("patient", patients,
                 "The patient folder (calibration/, mesh/, ep/ below it); with --cohort, every "
                 "patient's")
      ->required();
  app.add_flag("--cohort", cohort, "The cohort table and figure of the patients given");
  app.add_option("--times", times, "Cohort: wall time per patient (CSV patient,seconds)");
  app.add_option("--observed", observed, "The observed volume curve (volumes.csv)");
  app.add_option("--labels", labels, "The label image, for the slice figure");
  app.add_option("--observe", o.observe, "The observations the calibration matched")
      ->capture_default_str();
  app.add_option("-o,--output", out_dir, "The report's folder")->required();
  return tool.run(argc, argv, [&] {
    using heart::fail_input;
    heart::cli::OutputFiles out;
    if (cohort) {
      const auto files = heart::report::write_cohort_report(
          std::vector<std::filesystem::path>(patients.begin(), patients.end()), times, out_dir,
          out);
      out.commit();
      spdlog::info("cohort of {}: {}", patients.size(), files.front().string());
      return;
    }
    if (patients.size() != 1) fail_input("one patient folder (or --cohort for several)");
    if (observed.empty()) fail_input("--observed is required");
    o.patient = patients.front();
    o.observed = observed;
    o.labels = labels;
    o.out_dir = out_dir;
    const auto files = heart::report::write_patient_report(o, out);
    out.commit();
    spdlog::info("report: {} ({} files)", files.front().string(), files.size());
  });
}
