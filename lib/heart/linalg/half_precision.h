#pragma once
// A triangular factor's blocks in half precision (IEEE binary16) for the solves that only
// precondition CG. Those solves read every entry of the factor once and run at the memory's
// speed: with half the bytes a CG iteration of the 80k beat went from 15.3 to 11.0 ms. A scale
// per column (its largest magnitude) keeps binary16's narrow exponent range out of the way.
// The beat's CG needed 2-4% more iterations than with the single-precision factor
// (docs/beat_time.md).
//
// The kernels use AVX2, FMA and F16C, chosen at run time: available() says whether this CPU
// has them; without them the caller keeps its single-precision solves.
#include <cstdint>
#include <vector>

namespace heart::half {

bool available();

// Dense column-major blocks of a factor, each column scaled: L(i, j) = scale[j] * h(i, j).
struct Blocks {
  using value_type = float;  // the precision the solves run in
  std::vector<std::uint16_t> values;
  std::vector<float> scale;  // per column of the factor
  bool empty() const { return values.empty(); }
  void clear() {
    std::vector<std::uint16_t>().swap(values);
    std::vector<float>().swap(scale);
  }
};

// The lower trapezoid of a block of `rows` x `cols` (column-major, leading dimension `rows`:
// a supernode's diagonal block over the rows below it) into out and scale; entries above the
// diagonal become zero. available() must be true.
void compress(int rows, int cols, const float* L, std::uint16_t* out, float* scale);

// With such a block (rows = cols + below): y = L11^-1 y, then t = L21 y (t: below entries).
void forward(int cols, int below, const std::uint16_t* h, const float* scale, float* y, float* t);
// y = L11^-T (y - L21' t).
void backward(int cols, int below, const std::uint16_t* h, const float* scale, const float* t,
              float* y);

}  // namespace heart::half
