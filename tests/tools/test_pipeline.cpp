// Makefile.pipeline end to end: a synthetic patient from its labels and true parameters to
// the calibrated model and its report, killed in the middle and resumed; the per-folder lock.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include <signal.h>
#include <sys/wait.h>

#include "heart/io/csv.h"
#include "support/test_support.h"

using namespace heart;
namespace fs = std::filesystem;

namespace {

std::string make_command(const fs::path& p, const std::string& bin = HEART_TOOLS_DIR) {
  return fmt::format("make -s -j2 -f {}/Makefile.pipeline BIN={} P={} ", HEART_SOURCE_DIR, bin,
                     p.string());
}

int count_statuses(const fs::path& runs) {
  int n = 0;
  if (fs::exists(runs))
    for (const auto& e : fs::directory_iterator(runs)) n += fs::exists(e.path() / "status");
  return n;
}

}  // namespace

// The phantom at about 5k cells, its beat with parameters 21-29% away from the defaults as the
// data (unloaded at the truth, as an image's heart is filled), the paper's X4 calibrated from
// the defaults by `make all`, which is killed (SIGKILL, the whole process group) once three
// sigma points have run and then run again (through a local Slurm when one starts here): the
// finished runs are not redone, a run repeated locally gives the same bytes, every calibrated
// observation is within 1% (measured: X0 +4.57, -15.57, +11.02%; after two iterations +0.005,
// -0.013, +0.004%), the EDV is the image's, and the report is written.
TEST(PatientPipeline, SyntheticPatientKilledResumedCalibratedAndReported) {
  const fs::path p = test::temp_dir() / "patient";
  fs::create_directories(p);
  const std::string make = make_command(p);
  ASSERT_EQ(test::run_tool("heart-phantom", "-o " + (p / "labels.mha").string()).exit_code, 0);
  std::ofstream(p / "truth.yaml") << "active:\n  sigma0: 8.5 MPa\n  mu: 0.38 MPa.s\n"
                                  << "passive:\n  K: 10 MPa\nlv:\n  R_p: 90 MPa.m^-3.s\n";
  std::ofstream(p / "patient.mk") << "MESH_CELLS = 5000\nVOLUME_INPUT = table\nUNLOAD = yes\n"
                                  << "UT_ITERATIONS = 2\nUT_TOL = 1\n";
  // Start, and kill once three runs of the first iteration have finished.
  const fs::path pid = p / "make.pid", runs = p / "calibration/ut1/runs";
  ASSERT_EQ(std::system(("setsid " + make + "all > " + (p / "killed.log").string() +
                         " 2>&1 < /dev/null & echo $! > " + pid.string())
                            .c_str()),
            0);
  const auto start = std::chrono::steady_clock::now();
  while (count_statuses(runs) < 3) {
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(10))
        << test::read_text(p / "killed.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const pid_t group = std::stoi(test::read_text(pid));
  ASSERT_EQ(::kill(-group, SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  std::map<std::string, fs::file_time_type> finished;
  for (const auto& e : fs::directory_iterator(runs))
    if (fs::exists(e.path() / "status"))
      finished[e.path().filename().string()] = fs::last_write_time(e.path() / "status");
  ASSERT_GE(finished.size(), 3u);
  ASSERT_LT(finished.size(), 9u) << "the kill came too late to test the resume";
  // Resume, through a single-node Slurm when one can be started here (each simulation a job
  // of its own, LAUNCHER=srun), else locally; the test says which.
  const std::string slurm_dir = (test::temp_dir() / "slurm").string();
  const bool slurm = std::system(("HEARTCAL_SLURM_DIR=" + slurm_dir +
                                  " " HEART_SOURCE_DIR "/scripts/slurm-local.sh start > " +
                                  slurm_dir + ".log 2>&1")
                                     .c_str()) == 0;
  const std::string launcher =
      slurm ? "LAUNCHER='env SLURM_CONF=" + slurm_dir + "/slurm.conf srun -n1 --exact --quiet' "
            : "";
  if (!slurm)
    std::cout << "[ NOTE     ] no local Slurm (" << test::read_text(slurm_dir + ".log")
              << "): resumed without it\n";
  const int rc =
      std::system((make + launcher + "all > " + (p / "make.log").string() + " 2>&1").c_str());
  const std::string jobs = slurm ? test::read_text(slurm_dir + "/slurmctld.log") : "";
  if (slurm)
    std::system(
        ("HEARTCAL_SLURM_DIR=" + slurm_dir + " " HEART_SOURCE_DIR "/scripts/slurm-local.sh stop")
            .c_str());
  ASSERT_EQ(rc, 0) << test::read_text(p / "make.log");
  for (const auto& [run, when] : finished)
    EXPECT_EQ(fs::last_write_time(runs / run / "status"), when) << run << " was run again";
  if (slurm) {
    // The 9 - finished runs left of ut1, ut2's 9 (or its centre alone) and the verification.
    std::size_t allocations = 0;
    for (std::size_t at = 0;
         (at = jobs.find("_slurm_rpc_allocate_resources JobId=", at)) != std::string::npos; ++at)
      ++allocations;
    EXPECT_GE(allocations, 9 - finished.size() + 2) << jobs;
  }
  // A run is reproducible to the byte, locally and through Slurm (so the resumed calibration
  // is the uninterrupted one): the last run of the second iteration again, locally.
  const fs::path last = p / "calibration/ut2/runs/000";
  const auto again = test::run_tool(
      "heart-simulate", fmt::format("-q --mesh {0}/ep/activated.vtu --surfaces "
                                    "{0}/mesh/surfaces.vtp --params {1}/params.yaml --unload "
                                    "--unload-start {0}/ep/unloaded.vtu -o {0}/again.csv",
                                    p.string(), last.string()));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(test::read_text(p / "again.csv"), test::read_text(last / "curves.csv"));
  // The calibration and its report.
  const io::Table e = io::read_csv(p / "calibration/errors.csv");
  const auto& name = e.text("observation");
  for (std::size_t k = 0; k < e.rows(); ++k) {
    if (name[k] == "time_shift_s") continue;
    const double err = std::abs(std::stod(e.text("error_pct")[k]));
    if (name[k] == "LV_V_min_mL" || name[k] == "LV_q_max_mL_s" || name[k] == "LV_q_min_mL_s") {
      EXPECT_LT(err, 1.0) << name[k];
    }
    if (name[k] == "LV_EDV_mL") {
      EXPECT_LT(err, 0.2) << name[k];  // every run starts from its own unloaded reference
    }
  }
  for (const char* f :
       {"calibration/params.yaml", "calibration/curves.csv", "calibration/ut1/update.csv",
        "calibration/ut2/posterior_correlation.csv", "calibration/verify/end_systole.vtu",
        "ep/unloaded.vtu", "report/report.html", "report/figures/curves.png",
        "report/figures/pv_loops.png", "report/figures/slice.png"})
    EXPECT_TRUE(fs::exists(p / f)) << f;
  const std::string md = test::read_text(p / "report/report.md");
  for (const char* s : {"| LV.V_min (mL) |", "| active.sigma0 | MPa | 7 |", "| ut2 | 9 | 0 |"})
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  EXPECT_NE(test::read_text(p / "report/report.html").find("data:image/png;base64,"),
            std::string::npos);
  // Everything is up to date now.
  EXPECT_EQ(std::system((make + "-q all").c_str()), 0);
  // The other targets: the beat at X0, the observations, a two-level sweep, whose figures the
  // report then shows.
  const int more = std::system((make +
                                "SWEEP_PARAMS=lv.R_p SWEEP_LEVELS=2 beat observations "
                                "sensitivity > " +
                                (p / "more.log").string() + " 2>&1 && " + make + "report >> " +
                                (p / "more.log").string() + " 2>&1")
                                   .c_str());
  ASSERT_EQ(more, 0) << test::read_text(p / "more.log");
  for (const char* f : {"sim/beat.csv", "volumes/observations.csv", "sensitivity/oat/analysis/done",
                        "sensitivity/oat/observations.csv"})
    EXPECT_TRUE(fs::exists(p / f)) << f;
  EXPECT_NE(test::read_text(p / "report/report.md").find("## Sensitivity"), std::string::npos);
  // The cohort of this one patient.
  const auto c =
      test::run_tool("heart-report", fmt::format("-q --cohort {0} -o {0}/cohort", p.string()));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const io::Table cohort = io::read_csv(p / "cohort/cohort.csv");
  EXPECT_EQ(cohort.rows(), 1u);
  EXPECT_TRUE(cohort.has("active.sigma0_MPa"));
  EXPECT_TRUE(cohort.has("LV_q_max_mL_s_error_pct"));
}

TEST(PatientPipeline, ASecondMakeOnTheSameFolderIsRefused) {
  // A stand-in heart-mesh that takes 5 s: the second make, started meanwhile, waits 2 s for
  // the lock, then stops with exit 2 and says why; once the first is done the folder is free
  // again.
  const fs::path d = test::temp_dir(), bin = d / "bin", p = d / "patient";
  fs::create_directories(bin);
  fs::create_directories(p);
  std::ofstream(bin / "heart-mesh") << "#!/bin/sh\nsleep 5\nexit 1\n";
  fs::permissions(bin / "heart-mesh", fs::perms::owner_all);
  std::ofstream(p / "labels.mha") << "";
  const std::string make = make_command(p, bin.string());
  ASSERT_EQ(std::system(("(" + make + "mesh > " + (d / "first.log").string() + " 2>&1 &)").c_str()),
            0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const int second =
      std::system((make + "mesh > " + (d / "second.log").string() + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(second), 2);
  EXPECT_NE(test::read_text(d / "second.log").find("is in use by another make"), std::string::npos)
      << test::read_text(d / "second.log");
  std::this_thread::sleep_for(std::chrono::seconds(4));
  const int third = std::system((make + "mesh > " + (d / "third.log").string() + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(third), 2);  // the stand-in fails: make's own exit status
  EXPECT_EQ(test::read_text(d / "third.log").find("in use"), std::string::npos)
      << test::read_text(d / "third.log");
}

TEST(PatientPipeline, AMissingInputNamesWhatIsExpected) {
  // No label map and no mesh: the first stage says what it needs, exit 2.
  const fs::path p = test::temp_dir() / "empty";
  fs::create_directories(p);
  const int rc = std::system((make_command(p) + "all > " + (p / "log").string() + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string log = test::read_text(p / "log");
  EXPECT_NE(log.find("labels.mha: missing: the patient's end-diastolic label map"),
            std::string::npos)
      << log;
}
