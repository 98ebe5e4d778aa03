// Surfaces and valve rings (.vtp, VTK XML polydata): read as a surface and as polylines.
#include "fuzz_input.h"
#include "heart/io/vtk_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto path = heart::fuzz::input_file(data, size, "surface.vtp");
  heart::fuzz::expect_input_errors_only([&] { heart::io::read_surface(path); });
  return heart::fuzz::expect_input_errors_only([&] { heart::io::read_polylines(path); });
}
