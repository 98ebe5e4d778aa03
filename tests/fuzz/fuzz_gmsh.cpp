// Gmsh meshes (.msh 4.1 and 2.2, ASCII).
#include "fuzz_input.h"
#include "heart/io/gmsh_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only(
      [&] { heart::io::read_gmsh(heart::fuzz::input_file(data, size, "mesh.msh")); });
}
