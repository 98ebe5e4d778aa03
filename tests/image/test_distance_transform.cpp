// Distance transforms against brute force, and the local thickness of slabs of known width.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "heart/image/distance_transform.h"

using namespace heart;

namespace {

std::vector<unsigned char> random_mask(const std::array<int, 3>& n, double fill, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution on(fill);
  std::vector<unsigned char> m(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (auto& v : m) v = on(rng);
  return m;
}

}  // namespace

TEST(DistanceTransform, MatchesBruteForceOnAnAnisotropicGrid) {
  const std::array<int, 3> n = {9, 7, 5};
  const Eigen::Vector3d h(1.0, 1.5, 8.0);
  const auto mask = random_mask(n, 0.05, 3);
  const auto d2 = squared_distance_to(mask, n, h);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        double best = INFINITY;
        for (int c = 0; c < n[2]; ++c)
          for (int b = 0; b < n[1]; ++b)
            for (int a = 0; a < n[0]; ++a)
              if (mask[(c * n[1] + b) * n[0] + a])
                best = std::min(best, std::pow((a - i) * h[0], 2) + std::pow((b - j) * h[1], 2) +
                                          std::pow((c - k) * h[2], 2));
        ASSERT_NEAR(d2[(k * n[1] + j) * n[0] + i], best, 1e-4 * (1 + best))
            << i << " " << j << " " << k;
      }
}

TEST(DistanceTransform, SignedDistanceIsZeroHalfWayAcrossTheBoundary) {
  const std::array<int, 3> n = {10, 3, 3};
  std::vector<unsigned char> mask(90, 0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 5; ++i) mask[(k * 3 + j) * 10 + i] = 1;
  const auto phi = signed_distance(mask, n, Eigen::Vector3d::Ones(), 100);
  EXPECT_FLOAT_EQ(phi[(1 * 3 + 1) * 10 + 4], 1.0f);   // last inside voxel
  EXPECT_FLOAT_EQ(phi[(1 * 3 + 1) * 10 + 5], -1.0f);  // first outside one
  EXPECT_FLOAT_EQ(phi[(1 * 3 + 1) * 10 + 0], 5.0f);
}

TEST(DistanceTransform, LocalThicknessOfSlabs) {
  // Slabs 1, 2, 4 and 8 voxels thick (1 mm voxels), far apart along x.
  const std::array<int, 3> n = {40, 12, 12};
  std::vector<unsigned char> mask(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  const int starts[4] = {2, 6, 11, 20}, widths[4] = {1, 2, 4, 8};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = starts[s]; i < starts[s] + widths[s]; ++i) mask[(k * n[1] + j) * n[0] + i] = 1;
  const Eigen::Vector3d h = Eigen::Vector3d::Ones();
  const auto phi = signed_distance(mask, n, h, 100);
  const auto t = local_thickness(mask, phi, n, h, 100);
  auto at = [&](int i) { return t[(6 * n[1] + 6) * n[0] + i]; };
  // 2 d - h/2 with d the distance to the nearest outside centre: within half a voxel.
  for (int s = 0; s < 4; ++s) EXPECT_NEAR(at(starts[s]), widths[s], 0.51 + 0.5) << widths[s];
  EXPECT_LT(at(starts[0]), at(starts[2]));
  EXPECT_LT(at(starts[2]), at(starts[3]));
  // Outside voxels next to a wall take its thickness; far ones none.
  EXPECT_EQ(at(starts[3] - 1), at(starts[3]));
  EXPECT_TRUE(std::isinf(at(35)));
}
