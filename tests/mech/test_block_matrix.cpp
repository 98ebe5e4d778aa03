// The block matrix's patch terms: kept apart from the assembled blocks, used as they are in
// products and added on demand to the whole matrix, on free dofs only.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "heart/mech/block_matrix.h"

using namespace heart::mech;

TEST(BlockMatrix, PatchTermsEnterProductsAndTheWholeMatrixAlike) {
  // A chain of 5 nodes: elements couple neighbours, one patch term couples nodes 0, 2 and 4
  // (pairs no element couples); node 1's y is fixed.
  BlockPattern pattern(5);
  for (int a = 0; a < 4; ++a) {
    const int e[2] = {a, a + 1};
    pattern.couple_all(e, 2);
  }
  const int patch[3] = {0, 2, 4};
  pattern.couple_patch(patch, 3);
  std::vector<char> fixed(15, 0);
  fixed[3 * 1 + 1] = 1;
  BlockMatrix K(pattern, fixed);
  ASSERT_EQ(K.free_dofs(), 14);
  EXPECT_GE(K.block(0, 4), 0);
  // Assembled: an SPD block per element.
  for (int a = 0; a < 4; ++a) {
    K.add(a, a, 2 * Eigen::Matrix3d::Identity());
    K.add(a + 1, a + 1, 2 * Eigen::Matrix3d::Identity());
    K.add(a, a + 1, -Eigen::Matrix3d::Identity());
    K.add(a + 1, a, -Eigen::Matrix3d::Identity());
  }
  const std::vector<int> ptr = {0, 3}, blocks = [&] {
    std::vector<int> b;
    for (int i : patch)
      for (int j : patch) b.push_back(K.block(i, j));
    return b;
  }();
  PatchTerms& t = K.new_patch_terms();
  t.count = 1;
  t.ptr = ptr.data();
  t.node = patch;
  t.blocks = blocks.data();
  t.g = {{1, 2, 3}, {-1, 0.5, 0}, {0, 0, 2}};
  t.s = {3.0};
  // The dense reference: assembled blocks plus 3 g g' on the free dofs.
  Eigen::VectorXd g = Eigen::VectorXd::Zero(15);
  for (int e = 0; e < 3; ++e) g.segment<3>(3 * patch[e]) = t.g[e];
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(15, 15);
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) {
      full(3 * a + i, 3 * a + i) += 2;
      full(3 * (a + 1) + i, 3 * (a + 1) + i) += 2;
      full(3 * a + i, 3 * (a + 1) + i) -= 1;
      full(3 * (a + 1) + i, 3 * a + i) -= 1;
    }
  full += 3 * g * g.transpose();
  Eigen::MatrixXd reference(14, 14);
  for (int r = 0; r < 15; ++r)
    for (int c = 0; c < 15; ++c)
      if (K.free_index(r) >= 0 && K.free_index(c) >= 0)
        reference(K.free_index(r), K.free_index(c)) = full(r, c);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(14, -1, 2);
  EXPECT_LT((K.multiply(x) - reference * x).norm(), 1e-12 * (reference * x).norm());
  const Eigen::MatrixXd whole = Eigen::MatrixXd(K.matrix());
  EXPECT_LT((whole - reference).norm(), 1e-12 * reference.norm());
  // Adding after the whole matrix was formed forms it again; set_zero drops the terms.
  K.add(3, 3, Eigen::Matrix3d::Identity());
  reference.block<3, 3>(K.free_index(9), K.free_index(9)) += Eigen::Matrix3d::Identity();
  EXPECT_LT((Eigen::MatrixXd(K.matrix()) - reference).norm(), 1e-12 * reference.norm());
  K.set_zero();
  EXPECT_EQ(Eigen::MatrixXd(K.matrix()).norm(), 0.0);
  EXPECT_EQ(K.multiply(x).norm(), 0.0);
}
