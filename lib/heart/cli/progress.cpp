#include "heart/cli/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "heart/cli/tool.h"

namespace heart::cli {

using Clock = std::chrono::steady_clock;

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(std::max<std::size_t>(total, 1)),
      enabled_(progress_enabled()),
      tty_(isatty(fileno(stderr)) != 0),
      start_(Clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (enabled_ && tty_ && done_ > 0) draw(true);
}

void Progress::advance(std::size_t n) {
  done_ = std::min(done_ + n, total_);
  if (!enabled_) return;
  const auto now = Clock::now();
  const auto since_last = std::chrono::duration<double>(now - last_).count();
  // Terminal: redraw at most 10 times a second. Log: one line every 5 s.
  if ((tty_ && since_last > 0.1) || (!tty_ && since_last > 5.0) || done_ == total_) {
    last_ = now;
    draw(done_ == total_);
  }
}

void Progress::draw(bool final) {
  const double frac = static_cast<double>(done_) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (tty_) {
    constexpr int width = 30;
    const int filled = static_cast<int>(frac * width);
    fmt::print(stderr, "\r{} [{}{}] {}/{} {:.1f} s{}", label_, std::string(filled, '#'),
               std::string(width - filled, ' '), done_, total_, elapsed, final ? "\n" : "");
  } else if (!final || elapsed > 5.0) {
    fmt::print(stderr, "{}: {}/{} ({:.0f}%) after {:.1f} s\n", label_, done_, total_, 100 * frac,
               elapsed);
  }
  std::fflush(stderr);
  if (final) enabled_ = false;
}

}  // namespace heart::cli
