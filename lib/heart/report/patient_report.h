#pragma once
// The patient's report (heart-report): what a calibration found and how well, from the files
// of the patient folder, as Markdown and a self-contained HTML page with gnuplot figures:
//  - the observed, X0 and calibrated volume curves and flows per ventricle (the paper's Figs.
//    10-11) and their pressure-volume loops;
//  - the error table (Table 3: each observation at X0 and calibrated), the time shifts;
//  - the parameters (Table 2: X0, X_new, bounds, Table 1 range, prior and posterior spread)
//    and their posterior correlation, and each UT iteration's centre error;
//  - the mesh quality, activation and unloading summaries, the runs (how many, how long,
//    which failed and what they said);
//  - a mid-ventricular slice of the label image with the mesh's contours at end-diastole and
//    the calibrated end-systole (Fig. 12 in spirit);
//  - the sensitivity figures of any sweep.
// Every number is read or recomputed (the errors, by the calibration's own functions) from the
// folder's files; a part whose files are missing is left out and the report says so.
#include <filesystem>
#include <string>
#include <vector>

#include "heart/cli/output_files.h"

namespace heart::report {

struct PatientReportOptions {
  std::filesystem::path patient;   // the folder (calibration/, mesh/, ep/, ... below it)
  std::filesystem::path observed;  // the observed volume curve (volumes.csv)
  std::filesystem::path labels;    // the label image for the slice figure (empty: none)
  std::filesystem::path out_dir;   // report.md, report.html, figures/
  std::string observe = "LV.V_min,LV.q_max,LV.q_min";  // the calibrated observations
};

// The files written (through out), report.md first. InputError when the patient folder has
// no calibration (calibration/verify/curves.csv) or the observed curve is unreadable.
std::vector<std::filesystem::path> write_patient_report(const PatientReportOptions& options,
                                                        cli::OutputFiles& out);

}  // namespace heart::report

namespace heart::report {

// The cohort table and figure over patients that have a calibration: one row per patient with
// the observed and calibrated EDV, ESV, EF, V_min, q_max, q_min of each ventricle observed,
// their errors, the calibrated parameters, and the wall time from `times` (a CSV
// patient,seconds; may be empty); cohort.csv, cohort.md and cohort.png (the errors per
// observation across patients, the paper's Fig. 13) in out_dir.
std::vector<std::filesystem::path> write_cohort_report(
    const std::vector<std::filesystem::path>& patients, const std::filesystem::path& times,
    const std::filesystem::path& out_dir, cli::OutputFiles& out);

}  // namespace heart::report
