// Volume meshes (.vtu, VTK XML: ASCII, base64 or appended, raw or zlib).
#include "fuzz_input.h"
#include "heart/io/vtk_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only(
      [&] { heart::io::read_tet_mesh(heart::fuzz::input_file(data, size, "mesh.vtu")); });
}
