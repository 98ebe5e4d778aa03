#pragma once
// What every fuzz harness shares: the input bytes become the file a reader opens (the readers
// take paths, as the tools do), and the rule they check is the one the tools promise: a
// reader answers bad input with InputError (exit 2). Anything else escaping the reader (a
// std::bad_alloc, a YAML or VTK exception, RuntimeError) reaches libFuzzer as a crash, and so
// does every fault ASan and UBSan see. HEART_FUZZ_VERBOSE=1 prints what each input got.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "heart/core/error.h"

namespace heart::fuzz {

// A folder of this process's own, removed at exit.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    spdlog::set_level(spdlog::level::off);
    auto d = std::filesystem::temp_directory_path() /
             ("heart-fuzz-" + std::to_string(static_cast<long>(getpid())));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch(), ec);
    });
    return d;
  }();
  return dir;
}

// The bytes as scratch()/name.
inline std::filesystem::path input_file(const uint8_t* data, std::size_t size,
                                        const std::string& name) {
  const auto path = scratch() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <class Read>
int expect_input_errors_only(Read&& read) {
  static const bool verbose = std::getenv("HEART_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "  read\n");
  } catch (const InputError& e) {
    if (verbose) std::fprintf(stderr, "  refused: %.300s\n", e.what());
  }
  return 0;
}

}  // namespace heart::fuzz
