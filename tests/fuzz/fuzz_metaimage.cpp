// MetaImage (.mha: text header, raw or zlib voxels).
#include "fuzz_input.h"
#include "heart/io/image_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return heart::fuzz::expect_input_errors_only(
      [&] { heart::io::read_image(heart::fuzz::input_file(data, size, "image.mha")); });
}
