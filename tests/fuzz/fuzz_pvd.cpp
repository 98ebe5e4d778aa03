// ParaView series (.pvd): the entries only, not the files they name.
#include "fuzz_input.h"
#include "heart/io/vtk_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only(
      [&] { heart::io::read_pvd(heart::fuzz::input_file(data, size, "series.pvd")); });
}
