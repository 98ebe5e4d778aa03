#include "heart/linalg/half_precision.h"

#include <cpuid.h>
#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace heart::half {

#define HEART_HALF_TARGET __attribute__((target("avx2,fma,f16c")))

namespace {
// CPUID's feature bits, and the OS saving the AVX registers (XGETBV), as GCC and clang alike
// can ask (clang 14's __builtin_cpu_supports knows no "f16c").
bool cpu_has_kernels() {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const bool fma = c & (1u << 12), osxsave = c & (1u << 27), f16c = c & (1u << 29);
  if (!(fma && osxsave && f16c)) return false;
  unsigned lo, hi;
  __asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  if ((lo & 6u) != 6u) return false;  // XMM and YMM state
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  return b & (1u << 5);  // AVX2
}
}  // namespace

bool available() {
  static const bool ok = cpu_has_kernels();
  return ok;
}

namespace {

HEART_HALF_TARGET inline __m256 load8(const std::uint16_t* h) {
  return _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(h)));
}
HEART_HALF_TARGET inline float to_float(std::uint16_t h) {
  return _cvtsh_ss(h);
}
// L(i, j) of a scaled block of leading dimension ld.
HEART_HALF_TARGET inline float entry(const std::uint16_t* h, const float* scale, long ld, int i,
                                     int j) {
  return scale[j] * to_float(h[j * ld + i]);
}
HEART_HALF_TARGET inline float sum8(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// y[0..n) += a * h[0..n).
HEART_HALF_TARGET void axpy(int n, float a, const std::uint16_t* h, float* y) {
  const __m256 va = _mm256_set1_ps(a);
  int i = 0;
  for (; i + 8 <= n; i += 8)
    _mm256_storeu_ps(y + i, _mm256_fmadd_ps(va, load8(h + i), _mm256_loadu_ps(y + i)));
  for (; i < n; ++i) y[i] += a * to_float(h[i]);
}

// h[0..n) . x[0..n).
HEART_HALF_TARGET float dot(int n, const std::uint16_t* h, const float* x) {
  __m256 acc = _mm256_setzero_ps();
  int i = 0;
  for (; i + 8 <= n; i += 8) acc = _mm256_fmadd_ps(load8(h + i), _mm256_loadu_ps(x + i), acc);
  float s = sum8(acc);
  for (; i < n; ++i) s += to_float(h[i]) * x[i];
  return s;
}

}  // namespace

HEART_HALF_TARGET void compress(int rows, int cols, const float* L, std::uint16_t* out,
                                float* scale) {
  for (int j = 0; j < cols; ++j) {
    const float* c = L + static_cast<long>(j) * rows;
    std::uint16_t* o = out + static_cast<long>(j) * rows;
    float m = 0;
    for (int i = j; i < rows; ++i) m = std::max(m, std::abs(c[i]));
    const float s = m > 0 ? m : 1, inv = 1 / s;
    scale[j] = s;
    std::fill(o, o + j, std::uint16_t(0));
    int i = j;
    const __m256 vi = _mm256_set1_ps(inv);
    for (; i + 8 <= rows; i += 8)
      _mm_storeu_si128(
          reinterpret_cast<__m128i*>(o + i),
          _mm256_cvtps_ph(_mm256_mul_ps(_mm256_loadu_ps(c + i), vi), _MM_FROUND_TO_NEAREST_INT));
    for (; i < rows; ++i) o[i] = _cvtss_sh(c[i] * inv, _MM_FROUND_TO_NEAREST_INT);
  }
}

namespace {

// out[0..n) += sum_c a[c] * col_c[0..n), four columns of stride ld from h.
HEART_HALF_TARGET void update4(int n, const std::uint16_t* h, long ld, const float* a, float* out) {
  const std::uint16_t *c0 = h, *c1 = h + ld, *c2 = h + 2 * ld, *c3 = h + 3 * ld;
  const __m256 v0 = _mm256_set1_ps(a[0]), v1 = _mm256_set1_ps(a[1]), v2 = _mm256_set1_ps(a[2]),
               v3 = _mm256_set1_ps(a[3]);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    __m256 s = _mm256_loadu_ps(out + i);
    s = _mm256_fmadd_ps(v0, load8(c0 + i), s);
    s = _mm256_fmadd_ps(v1, load8(c1 + i), s);
    s = _mm256_fmadd_ps(v2, load8(c2 + i), s);
    s = _mm256_fmadd_ps(v3, load8(c3 + i), s);
    _mm256_storeu_ps(out + i, s);
  }
  for (; i < n; ++i)
    out[i] += a[0] * to_float(c0[i]) + a[1] * to_float(c1[i]) + a[2] * to_float(c2[i]) +
              a[3] * to_float(c3[i]);
}

// d[c] += col_c[0..n) . x[0..n), the same four columns.
HEART_HALF_TARGET void dot4(int n, const std::uint16_t* h, long ld, const float* x, float* d) {
  const std::uint16_t *c0 = h, *c1 = h + ld, *c2 = h + 2 * ld, *c3 = h + 3 * ld;
  __m256 s0 = _mm256_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 v = _mm256_loadu_ps(x + i);
    s0 = _mm256_fmadd_ps(load8(c0 + i), v, s0);
    s1 = _mm256_fmadd_ps(load8(c1 + i), v, s1);
    s2 = _mm256_fmadd_ps(load8(c2 + i), v, s2);
    s3 = _mm256_fmadd_ps(load8(c3 + i), v, s3);
  }
  float e0 = sum8(s0), e1 = sum8(s1), e2 = sum8(s2), e3 = sum8(s3);
  for (; i < n; ++i) {
    e0 += to_float(c0[i]) * x[i];
    e1 += to_float(c1[i]) * x[i];
    e2 += to_float(c2[i]) * x[i];
    e3 += to_float(c3[i]) * x[i];
  }
  d[0] += e0, d[1] += e1, d[2] += e2, d[3] += e3;
}

}  // namespace

// Both solves go by panels of four columns: the small triangle of the panel, then the rest of
// its columns (the diagonal block's rows below it, and the rows below the block) in one pass
// that reads each column once. Columns left over (cols % 4) go one at a time, at the end of
// the forward solve and so first in the backward one.
HEART_HALF_TARGET void forward(int cols, int below, const std::uint16_t* h, const float* scale,
                               float* y, float* t) {
  const long ld = cols + below;
  std::fill(t, t + below, 0.0f);
  int j = 0;
  for (; j + 4 <= cols; j += 4) {
    float a[4];
    for (int c = 0; c < 4; ++c) {
      y[j + c] /= entry(h, scale, ld, j + c, j + c);
      for (int r = c + 1; r < 4; ++r) y[j + r] -= entry(h, scale, ld, j + r, j + c) * y[j + c];
      a[c] = -scale[j + c] * y[j + c];
    }
    update4(cols - j - 4, h + j * ld + j + 4, ld, a, y + j + 4);
    for (float& v : a) v = -v;
    update4(below, h + j * ld + cols, ld, a, t);
  }
  for (; j < cols; ++j) {
    const std::uint16_t* c = h + j * ld;
    y[j] /= entry(h, scale, ld, j, j);
    axpy(cols - j - 1, -scale[j] * y[j], c + j + 1, y + j + 1);
    axpy(below, scale[j] * y[j], c + cols, t);
  }
}

HEART_HALF_TARGET void backward(int cols, int below, const std::uint16_t* h, const float* scale,
                                const float* t, float* y) {
  const long ld = cols + below;
  const int panels = cols / 4 * 4;
  for (int j = cols - 1; j >= panels; --j) {
    const std::uint16_t* c = h + j * ld;
    const float d = dot(cols - j - 1, c + j + 1, y + j + 1) + dot(below, c + cols, t);
    y[j] = (y[j] - scale[j] * d) / entry(h, scale, ld, j, j);
  }
  for (int j = panels - 4; j >= 0; j -= 4) {
    float d[4] = {0, 0, 0, 0};
    dot4(cols - j - 4, h + j * ld + j + 4, ld, y + j + 4, d);
    dot4(below, h + j * ld + cols, ld, t, d);
    for (int c = 3; c >= 0; --c) {
      float v = y[j + c] - scale[j + c] * d[c];
      for (int r = c + 1; r < 4; ++r) v -= entry(h, scale, ld, j + r, j + c) * y[j + r];
      y[j + c] = v / entry(h, scale, ld, j + c, j + c);
    }
  }
}

}  // namespace heart::half
