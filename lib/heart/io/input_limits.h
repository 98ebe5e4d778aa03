#pragma once
// What a reader accepts before it allocates: the counts a file's header claims (points, cells,
// voxels, columns, array components) are checked against these limits and against what the
// file's size can hold, so a hostile or broken header is an InputError, not an out-of-memory
// crash. HEART_INPUT_LIMITS raises them for genuinely huge inputs, as a comma-separated list:
//   HEART_INPUT_LIMITS="points=2e8,cells=1e9,voxels=8e9"
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace heart::io {

struct InputLimits {
  double points = 5e7;       // mesh, surface and polyline points
  double cells = 3e8;        // tetrahedra, triangles, polygons, lines
  double voxels = 2e9;       // image voxels times components
  double components = 1000;  // components of one data array or image voxel
  double columns = 1e4;      // CSV columns
  double text_bytes = 1e9;   // size of a text file (CSV, YAML, .pvd)
  double depth = 64;         // nesting of a YAML file
};

// The limits in force: the defaults above, with HEART_INPUT_LIMITS applied (read once; an
// unknown key or a value that is not a positive number is an InputError naming the variable).
const InputLimits& input_limits();
// Parses a HEART_INPUT_LIMITS value over the defaults (exposed for tests).
InputLimits parse_input_limits(const std::string& spec);

// InputError unless 0 <= claimed <= limit and claimed is a whole number: "FILE: WHAT claims N,
// above the limit of L (HEART_INPUT_LIMITS=KEY=... raises it)".
void check_count(const std::filesystem::path& file, std::string_view what, double claimed,
                 double limit, std::string_view key);

// The largest ratio zlib's deflate reaches (1032:1): data that claims to inflate beyond it
// from the bytes stored is corrupt or hostile.
constexpr double kMaxDeflateRatio = 1032;
// InputError when `decoded_bytes` cannot come from `stored_bytes` of zlib data.
void check_inflation(const std::filesystem::path& file, std::string_view what, double decoded_bytes,
                     double stored_bytes);

// The file's size in bytes (InputError if it cannot be read).
std::uintmax_t file_bytes(const std::filesystem::path& file);
// InputError when a text file is larger than input_limits().text_bytes.
void check_text_size(const std::filesystem::path& file);

}  // namespace heart::io
