#pragma once
// The two ways a heartcal computation stops: bad input (exit 2) or a runtime failure (exit 1).
// Messages name the file, key or line, and what was expected.
#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace heart {

// Bad usage or input: a missing or malformed file, a missing key or column, a value out of range.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A computation that could not finish (a solver that failed, an I/O failure on output).
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class... Args>
[[noreturn]] void fail_input(fmt::format_string<Args...> f, Args&&... args) {
  throw InputError(fmt::format(f, std::forward<Args>(args)...));
}

template <class... Args>
[[noreturn]] void fail_runtime(fmt::format_string<Args...> f, Args&&... args) {
  throw RuntimeError(fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace heart
