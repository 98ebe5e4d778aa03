#include "heart/image/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "heart/core/parallel.h"

namespace heart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// d(p) = min_q (h (p - q))^2 + f(q) for one line of n samples (f may hold +inf).
void envelope(const double* f, double* d, int n, double h, std::vector<int>& v,
              std::vector<double>& z) {
  v.resize(n);
  z.resize(n + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = f[q] + (q * h) * (q * h);
    double s = -kInf;
    while (k >= 0) {
      const int r = v[k];
      s = (fq - (f[r] + (r * h) * (r * h))) / (2 * h * (q - r));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int p = 0; p < n; ++p) {
    while (z[j + 1] < p * h) ++j;
    const double t = h * (p - v[j]);
    d[p] = t * t + f[v[j]];
  }
}

}  // namespace

std::vector<float> squared_distance_to(const std::vector<unsigned char>& mask,
                                       const std::array<int, 3>& n,
                                       const Eigen::Vector3d& spacing) {
  const std::size_t nv = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<double> g(nv);
  for (std::size_t i = 0; i < nv; ++i) g[i] = mask[i] ? 0.0 : kInf;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(n[0]),
                                 static_cast<std::size_t>(n[0]) * n[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // the other two axes index the lines
    const std::size_t lines = static_cast<std::size_t>(n[a]) * n[b];
    const int len = n[axis];
    parallel_for(
        lines,
        [&](std::size_t begin, std::size_t end) {
          std::vector<double> f(len), d(len), z;
          std::vector<int> v;
          for (std::size_t line = begin; line < end; ++line) {
            const std::size_t ia = line % n[a], ib = line / n[a];
            const std::size_t base = ia * stride[a] + ib * stride[b];
            for (int p = 0; p < len; ++p) f[p] = g[base + p * stride[axis]];
            envelope(f.data(), d.data(), len, spacing[axis], v, z);
            for (int p = 0; p < len; ++p) g[base + p * stride[axis]] = d[p];
          }
        },
        64);
  }
  return std::vector<float>(g.begin(), g.end());
}

std::vector<float> signed_distance(const std::vector<unsigned char>& mask,
                                   const std::array<int, 3>& n, const Eigen::Vector3d& spacing,
                                   double limit) {
  std::vector<unsigned char> outside(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) outside[i] = !mask[i];
  std::vector<float> to_inside = squared_distance_to(mask, n, spacing);
  const std::vector<float> to_outside = squared_distance_to(outside, n, spacing);
  const float lim = static_cast<float>(limit);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const double phi = std::sqrt(double(to_outside[i])) - std::sqrt(double(to_inside[i]));
    to_inside[i] = static_cast<float>(std::clamp(phi, -limit, limit));
    if (std::isnan(to_inside[i])) to_inside[i] = mask[i] ? lim : -lim;
  }
  return to_inside;
}

}  // namespace heart

namespace heart {

std::vector<float> local_thickness(const std::vector<unsigned char>& mask,
                                   const std::vector<float>& distance, const std::array<int, 3>& n,
                                   const Eigen::Vector3d& h, double cap) {
  const std::size_t nv = mask.size();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> t(nv, 0.0f);
  const double h_min = h.minCoeff();
  auto offset = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i;
  };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const std::size_t v = offset(i, j, k);
        if (!mask[v]) continue;
        // A ball of radius (cap + h/2) / 2 already gives the value cap: larger ones need
        // not be painted, and the voxel at that depth in a thick wall still reaches its
        // boundary.
        const double r = std::min<double>(distance[v], std::max((cap + h_min / 2) / 2, h_min));
        const float value = static_cast<float>(std::max(2 * r - h_min / 2, h_min / 2));
        const int ri = static_cast<int>(r / h[0]), rj = static_cast<int>(r / h[1]),
                  rk = static_cast<int>(r / h[2]);
        for (int c = std::max(0, k - rk); c <= std::min(n[2] - 1, k + rk); ++c)
          for (int b = std::max(0, j - rj); b <= std::min(n[1] - 1, j + rj); ++b)
            for (int a = std::max(0, i - ri); a <= std::min(n[0] - 1, i + ri); ++a) {
              const double dx = (a - i) * h[0], dy = (b - j) * h[1], dz = (c - k) * h[2];
              if (dx * dx + dy * dy + dz * dz > r * r) continue;
              float& w = t[offset(a, b, c)];
              if (mask[offset(a, b, c)]) w = std::max(w, value);
            }
      }
  std::vector<float> out(nv, inf);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const std::size_t v = offset(i, j, k);
        if (mask[v]) {
          out[v] = t[v] > 0 ? t[v] : static_cast<float>(h_min / 2);
          continue;
        }
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& o : d) {
          const int a = i + o[0], b = j + o[1], c = k + o[2];
          if (a < 0 || b < 0 || c < 0 || a >= n[0] || b >= n[1] || c >= n[2]) continue;
          const std::size_t u = offset(a, b, c);
          if (mask[u] && t[u] > 0) out[v] = std::min(out[v], t[u]);
        }
      }
  return out;
}

}  // namespace heart
