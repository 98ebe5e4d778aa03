// NIfTI-1 and -2 (.nii, or .nii.gz when the bytes start with gzip's magic number).
#include "fuzz_input.h"
#include "heart/io/image_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  return heart::fuzz::expect_input_errors_only([&] {
    heart::io::read_image(heart::fuzz::input_file(data, size, gz ? "image.nii.gz" : "image.nii"));
  });
}
