// Parameter files (YAML with units), against a schema of the shapes the beat's has: nested
// keys, units, bounds.
#include "fuzz_input.h"
#include "heart/io/parameters.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const heart::io::ParameterSchema schema({
      {"active.sigma0", "MPa", 8.5, 0, 100, "peak active stress", 4, 12},
      {"active.mu", "1", 0.38, 0, 1, "strain rate fraction"},
      {"passive.K", "MPa", 10, 0.01, 1e3, "bulk modulus"},
      {"lv.R_p", "MPa.m^-3.s", 70, 1, 1e4, "peripheral resistance"},
      {"beat.period", "s", 0.8, 0.2, 3, "period"},
      {"lv.P_ve", "kPa", 6.5, 0, 20, "venous pressure"},
  });
  return heart::fuzz::expect_input_errors_only([&] {
    heart::io::read_parameters(heart::fuzz::input_file(data, size, "params.yaml"), schema);
  });
}
