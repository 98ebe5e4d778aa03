// Legacy VTK surfaces (.vtk 4.2 and 5.1, ASCII or binary, polydata or unstructured grids).
#include "fuzz_input.h"
#include "heart/io/vtk_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only(
      [&] { heart::io::read_surface(heart::fuzz::input_file(data, size, "surface.vtk")); });
}
