#pragma once
// Progress on stderr for long work: a bar on a terminal, a line every few seconds otherwise
// (so that logs of batch jobs stay readable), nothing with --quiet.
#include <chrono>
#include <cstddef>
#include <string>

namespace heart::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t n = 1);

 private:
  void draw(bool final);

  std::string label_;
  std::size_t total_, done_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace heart::cli
