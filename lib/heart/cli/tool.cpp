#include "heart/cli/tool.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "heart/core/error.h"
#include "heart/linalg/blas.h"
#include "heart/version.h"

namespace heart::cli {
namespace {
bool g_progress = true;
}

bool progress_enabled() {
  return g_progress;
}

Tool::Tool(std::string name, std::string description, std::string example)
    : name_(std::move(name)), app_(std::move(description), name_) {
  app_.set_version_flag("--version", fmt::format("{} (heartcal) {}", name_, kVersion));
  app_.add_flag("-q,--quiet", quiet_, "Only warnings and errors on stderr; no progress");
  app_.add_flag("-v,--verbose", verbose_, "Debug messages on stderr");
  app_.footer("Example:\n" + example +
              "\nExit status: 0 success, 1 runtime failure, 2 bad usage or input.");
  app_.get_formatter()->column_width(34);
}

int Tool::run(int argc, char** argv, const std::function<void()>& body) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app_.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app_.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app_.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "{}: {}\nRun '{} --help' for usage.\n", name_, e.what(), name_);
    return 2;
  }

  auto logger = spdlog::stderr_logger_st(name_);
  logger->set_pattern("%n: %^%l%$: %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(quiet_ ? spdlog::level::warn
                           : (verbose_ ? spdlog::level::debug : spdlog::level::info));
  g_progress = !quiet_;
  if (spdlog::should_log(spdlog::level::debug))
    spdlog::debug("BLAS: {} ({} kernels)", blas_library(), blas_kernels());

  try {
    body();
    return 0;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const RuntimeError& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("unexpected failure: {}", e.what());
    return 1;
  }
}

}  // namespace heart::cli
