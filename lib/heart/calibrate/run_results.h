#pragma once
// What a run folder holds after its simulation: curves.csv when it succeeded; otherwise its
// status file (the exit code Make recorded) and its log, whose last error line says why.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "heart/io/csv.h"
#include "heart/io/parameters.h"

namespace heart::calibrate {

struct RunOutcome {
  std::filesystem::path folder;
  std::optional<io::Table> curves;  // set when the run succeeded
  std::string status;               // "ok", "failed (exit N): <last error line>", "missing"
};

RunOutcome run_outcome(const std::filesystem::path& run_folder);

// Runs `command` (a shell command line; --params FOLDER/params.yaml -o FOLDER/curves.csv
// appended, its output to FOLDER/log, its exit code to FOLDER/status) for the parameter set
// p, as the pipeline's run folders do. A folder that already holds the same params.yaml and
// its curves is reused (an interrupted search resumes). RuntimeError with the run's status
// when it fails.
io::Table run_in_folder(const std::filesystem::path& folder, const io::Parameters& p,
                        const std::string& command);

// InputError listing every run of `outcomes` that has no curves, with its status.
void require_all_succeeded(const std::vector<RunOutcome>& outcomes, const std::string& what);

}  // namespace heart::calibrate
