// CSV tables (volumes, onsets, landmarks, observations, designs all come through read_csv):
// the table, then every column as numbers, as a stage reading it would.
#include "fuzz_input.h"
#include "heart/io/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only([&] {
    const auto t = heart::io::read_csv(heart::fuzz::input_file(data, size, "input.csv"));
    for (const auto& c : t.columns()) {
      try {
        t.numbers(c);
      } catch (const heart::InputError&) {
      }
    }
  });
}
