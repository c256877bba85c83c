#include <gtest/gtest.h>

#include "quadruped_symmetry/signed_permutation.h"

using quadruped_symmetry::SignedPermutation;

TEST(SignedPermutation, AppliesPermutationAndSign) {
  const SignedPermutation m({1, 0, 2}, {1, 1, -1});
  const Eigen::VectorXf x = (Eigen::VectorXf(3) << 1.f, 2.f, 3.f).finished();
  const Eigen::VectorXf y = m.apply(x);
  EXPECT_FLOAT_EQ(y[0], 2.f);
  EXPECT_FLOAT_EQ(y[1], 1.f);
  EXPECT_FLOAT_EQ(y[2], -3.f);
  EXPECT_TRUE(m.isInvolution());
}

TEST(SignedPermutation, DetectsNonInvolutions) {
  EXPECT_FALSE(SignedPermutation({1, 2, 0}, {1, 1, 1}).isInvolution());
  // A swap whose two signs differ flips the sign after two applications.
  EXPECT_FALSE(SignedPermutation({1, 0}, {1, -1}).isInvolution());
  EXPECT_TRUE(SignedPermutation({1, 0}, {-1, -1}).isInvolution());
}

TEST(SignedPermutation, RefusesInvalidMaps) {
  EXPECT_THROW(SignedPermutation({0, 0}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(SignedPermutation({0, 2}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(SignedPermutation({0, 1}, {1, 0}), std::invalid_argument);
  EXPECT_THROW(SignedPermutation({0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(SignedPermutation::identity(3).apply(Eigen::VectorXf(4)), std::invalid_argument);
}

TEST(SignedPermutation, BatchEqualsPerColumnApplication) {
  const SignedPermutation m({2, 1, 0, 3}, {-1, 1, -1, -1});
  Eigen::MatrixXf batch = Eigen::MatrixXf::Random(4, 7);
  Eigen::MatrixXf mirrored;
  m.applyToColumns(mirrored, batch);
  for (int c = 0; c < batch.cols(); ++c) {
    const Eigen::VectorXf one = m.apply(Eigen::VectorXf(batch.col(c)));
    EXPECT_TRUE(mirrored.col(c).isApprox(one)) << "column " << c;
  }
  Eigen::MatrixXf twice;
  m.applyToColumns(twice, mirrored);
  EXPECT_TRUE(twice.isApprox(batch));
}
