#include "heart/calibrate/run_results.h"

#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cstdlib>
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

io::Table run_in_folder(const std::filesystem::path& folder, const io::Parameters& p,
                        const std::string& command) {
  std::filesystem::create_directories(folder);
  const auto params = folder / "params.yaml", wanted = folder / "params.yaml.new";
  io::write_parameters(wanted, p);
  auto text = [](const std::filesystem::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  if (std::filesystem::exists(params) && text(params) == text(wanted)) {
    RunOutcome done = run_outcome(folder);
    if (done.curves) {
      std::filesystem::remove(wanted);
      spdlog::info("{}: reused", folder.string());
      return std::move(*done.curves);
    }
  }
  std::filesystem::rename(wanted, params);
  std::filesystem::remove(folder / "curves.csv");
  std::filesystem::remove(folder / "status");
  const std::string cmd = command + " --params '" + params.string() + "' -o '" +
                          (folder / "curves.csv").string() + "' > '" + (folder / "log").string() +
                          "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ofstream(folder / "status") << (WIFEXITED(status) ? WEXITSTATUS(status) : 128) << "\n";
  RunOutcome outcome = run_outcome(folder);
  if (!outcome.curves) fail_runtime("{}: {}", folder.string(), outcome.status);
  return std::move(*outcome.curves);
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
