#pragma once
// The command-line conventions every heart-* tool shares: GNU long options, --help with an
// example, --version, --quiet/--verbose, logs on stderr, exit 0 / 1 (runtime) / 2 (bad input).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace heart::cli {

class Tool {
 public:
  // example: one or more command lines shown under --help.
  Tool(std::string name, std::string description, std::string example);

  CLI::App& app() { return app_; }

  // Parses argv, sets up logging, runs body, and maps errors to exit codes.
  int run(int argc, char** argv, const std::function<void()>& body);

 private:
  std::string name_;
  CLI::App app_;
  bool quiet_ = false;
  bool verbose_ = false;
};

// True unless --quiet was given: progress reporting follows it.
bool progress_enabled();

}  // namespace heart::cli
