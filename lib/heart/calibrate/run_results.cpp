#include "heart/calibrate/run_results.h"

#include <fstream>

#include "heart/core/error.h"

namespace heart::calibrate {
namespace {

std::string last_error_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last, any;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    any = line;
    if (line.find("error") != std::string::npos) last = line;
  }
  return last.empty() ? any : last;
}

}  // namespace

RunOutcome run_outcome(const std::filesystem::path& run_folder) {
  RunOutcome r;
  r.folder = run_folder;
  const auto curves = run_folder / "curves.csv";
  const auto status = run_folder / "status";
  std::string code;
  if (std::ifstream s(status); s) std::getline(s, code);
  if (std::filesystem::exists(curves) && (code.empty() || code == "0")) {
    r.curves = io::read_csv(curves);
    r.status = "ok";
    return r;
  }
  if (code.empty()) {
    r.status = "missing (not run yet: no curves.csv, no status)";
    return r;
  }
  r.status = "failed (exit " + code + ")";
  const std::string why = last_error_line(run_folder / "log");
  if (!why.empty()) r.status += ": " + why;
  for (char& ch : r.status)  // one CSV cell
    if (ch == ',' || ch == '"' || ch == '\r') ch = ';';
  return r;
}

void require_all_succeeded(const std::vector<RunOutcome>& outcomes, const std::string& what) {
  std::string list;
  int bad = 0;
  for (const auto& o : outcomes)
    if (!o.curves) {
      ++bad;
      list += "\n  " + o.folder.string() + ": " + o.status;
    }
  if (bad) fail_input("{}: {} of {} runs have no curves:{}", what, bad, outcomes.size(), list);
}

}  // namespace heart::calibrate
