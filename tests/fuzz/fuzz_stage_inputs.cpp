// The stages' own readers on top of read_csv and the YAML loader: onsets (heart-activate),
// valve landmarks (heart-mesh), the observed volumes (heart-ut, heart-fit), the observations
// of a sweep's runs (heart-sweep), a parameter space (heart-sweep, heart-ut) and a mechanics
// problem (heart-simulate --static). The first byte picks the reader, the rest is the file.
#include "fuzz_input.h"
#include "heart/beat/beat_parameters.h"
#include "heart/calibrate/collect.h"
#include "heart/calibrate/observation_vector.h"
#include "heart/calibrate/parameter_space.h"
#include "heart/ep/activation.h"
#include "heart/mech/static_problem.h"
#include "heart/mesh/heart_surfaces.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace heart;
  if (size < 1) return 0;
  const uint8_t which = data[0] % 6;
  const auto file = [&](const char* name) { return fuzz::input_file(data + 1, size - 1, name); };
  return fuzz::expect_input_errors_only([&] {
    switch (which) {
      case 0:
        read_onsets(file("onsets.csv"));
        break;
      case 1:
        read_landmarks(file("landmarks.csv"));
        break;
      case 2:
        calibrate::read_observed(file("volumes.csv"), std::nullopt, std::nullopt);
        break;
      case 3:
        calibrate::read_collected(file("observations.csv"));
        break;
      case 4:
        calibrate::read_space(file("space.yaml"), beat::beat_schema(), false);
        break;
      default:
        mech::read_static_problem(file("problem.yaml"));
        break;
    }
  });
}
