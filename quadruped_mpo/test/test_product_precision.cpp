// The bfloat16 matrix products (product_precision.h): the switch, its refusals, and products that
// agree with float32 to bfloat16's precision, for every transpose the linear layers use, with and
// without accumulation, on one thread and inside the learner's OpenMP chunks. The products
// themselves need oneDNN and a CPU with avx512_bf16: elsewhere those tests are skipped, saying
// why, and the refusal is tested instead.
#include <gtest/gtest.h>

#include <random>

#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo {
namespace {

using Mf = Eigen::MatrixXf;

Mf randomFloat(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  return Mf::NullaryExpr(rows, cols, [&]() { return normal(rng); });
}

// Sets the precision for one test and puts float32 back after it.
class Bf16Products : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!bf16Unavailable().empty()) GTEST_SKIP() << bf16Unavailable();
    setProductPrecision(ProductPrecision::kBfloat16);
  }
  void TearDown() override { setProductPrecision(ProductPrecision::kFloat32); }
};

// Relative Frobenius error of got against want.
double relativeError(const Mf& got, const Mf& want) { return (got - want).norm() / want.norm(); }

// bfloat16 keeps 8 significant bits: a sum of random products comes out within about 2^-8 of
// float32's, and never equal to it (which would mean the product stayed in float32).
void expectBf16Close(const Mf& got, const Mf& want, const char* what) {
  const double error = relativeError(got, want);
  EXPECT_LT(error, 1e-2) << what;
  EXPECT_GT(error, 1e-5) << what << ": no rounding to bfloat16 seen";
}

TEST(ProductPrecision, NamesParseAndABadOneIsRefusedByName) {
  EXPECT_EQ(parseProductPrecision("float32"), ProductPrecision::kFloat32);
  EXPECT_EQ(parseProductPrecision("bfloat16"), ProductPrecision::kBfloat16);
  EXPECT_STREQ(productPrecisionName(ProductPrecision::kBfloat16), "bfloat16");
  try {
    parseProductPrecision("bf16");
    FAIL() << "bf16 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'bf16'"), std::string::npos) << e.what();
  }
  const std::vector<std::string> base{"--output-dir", "/tmp/unused", "--env-steps", "10"};
  std::vector<std::string> arguments = base;
  arguments.insert(arguments.end(), {"--matmul-precision", "half"});
  try {
    parseExperimentArguments(arguments);
    FAIL() << "--matmul-precision half was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--matmul-precision"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'half'"), std::string::npos) << e.what();
  }
  arguments = base;
  arguments.insert(arguments.end(), {"--matmul-precision", "bfloat16"});
  EXPECT_EQ(parseExperimentArguments(arguments).matmul_precision, ProductPrecision::kBfloat16);
  EXPECT_EQ(parseExperimentArguments(base).matmul_precision, ProductPrecision::kFloat32);
}

// Where bfloat16 cannot run, asking for it says why and leaves float32 set; where it can, the
// reason is empty and the setting takes.
TEST(ProductPrecision, Bf16IsRefusedWithItsReasonWhereItCannotRun) {
  const std::string why = bf16Unavailable();
  if (why.empty()) {
    setProductPrecision(ProductPrecision::kBfloat16);
    EXPECT_EQ(productPrecision(), ProductPrecision::kBfloat16);
    setProductPrecision(ProductPrecision::kFloat32);
    return;
  }
  try {
    setProductPrecision(ProductPrecision::kBfloat16);
    FAIL() << "bfloat16 was set although " << why;
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
  EXPECT_EQ(productPrecision(), ProductPrecision::kFloat32);
}

TEST(ProductPrecision, Float32LeavesEveryProductToEigen) {
  setProductPrecision(ProductPrecision::kFloat32);
  Mf out = Mf::Zero(64, 64);
  EXPECT_FALSE(bf16Product(out, randomFloat(64, 64, 1), false, randomFloat(64, 64, 2), false, true));
  EXPECT_TRUE(out.isZero());
}

TEST_F(Bf16Products, EveryTransposeAndAccumulationAgreesWithFloat32) {
  const Eigen::Index m = 96, k = 80, n = 200;
  for (bool transpose_a : {false, true}) {
    for (bool transpose_b : {false, true}) {
      for (bool accumulate : {false, true}) {
        const Mf a = transpose_a ? randomFloat(k, m, 1) : randomFloat(m, k, 1);
        const Mf b = transpose_b ? randomFloat(n, k, 2) : randomFloat(k, n, 2);
        const Mf start = randomFloat(m, n, 3);
        Mf want = accumulate ? start : Mf::Zero(m, n);
        if (transpose_a && transpose_b) want.noalias() += a.transpose() * b.transpose();
        else if (transpose_a) want.noalias() += a.transpose() * b;
        else if (transpose_b) want.noalias() += a * b.transpose();
        else want.noalias() += a * b;
        Mf got = start;
        ASSERT_TRUE(bf16Product(got, a, transpose_a, b, transpose_b, accumulate));
        // The same shape again reuses its kernel and gives the same numbers.
        Mf again = start;
        ASSERT_TRUE(bf16Product(again, a, transpose_a, b, transpose_b, accumulate));
        const std::string what = std::string("transpose_a ") + (transpose_a ? "1" : "0") + ", transpose_b " +
                                 (transpose_b ? "1" : "0") + ", accumulate " + (accumulate ? "1" : "0");
        expectBf16Close(got, want, what.c_str());
        EXPECT_EQ(got, again) << what;
      }
    }
  }
}

TEST_F(Bf16Products, SmallProductsAndStridedOutputsStayFloat32) {
  Mf out = Mf::Zero(16, 64);
  EXPECT_FALSE(bf16Product(out, randomFloat(16, 64, 1), false, randomFloat(64, 64, 2), false, true));
  EXPECT_TRUE(out.isZero());
  Mf wide = Mf::Zero(128, 64);
  EXPECT_FALSE(bf16Product(wide.topRows(64), randomFloat(64, 64, 1), false, randomFloat(64, 64, 2), false, true));
  EXPECT_TRUE(wide.isZero());
}

// The layers route their products through the switch: a forward and backward pass of a whole
// network agree with float32's to bfloat16's precision.
TEST_F(Bf16Products, AnMlpForwardAndBackwardAgreeWithFloat32) {
  Mlp<float> net(40, {128, 128}, 64);
  std::mt19937_64 rng(5);
  net.initialize(rng, 1.0f, 1.0f);
  const Mf input = randomFloat(40, 300, 6), grad_out = randomFloat(64, 300, 7);
  auto pass = [&](ProductPrecision precision, Mf* output, Eigen::VectorXf* grad) {
    setProductPrecision(precision);
    Mlp<float>::Workspace ws;
    *output = net.forward(ws, input);
    *grad = Eigen::VectorXf::Zero(net.numParameters());
    net.backward(*grad, nullptr, ws, input, grad_out);
  };
  Mf out32, out16;
  Eigen::VectorXf grad32, grad16;
  pass(ProductPrecision::kFloat32, &out32, &grad32);
  pass(ProductPrecision::kBfloat16, &out16, &grad16);
  expectBf16Close(out16, out32, "forward");
  EXPECT_LT((grad16 - grad32).norm() / grad32.norm(), 2e-2);
  EXPECT_GT((grad16 - grad32).norm() / grad32.norm(), 1e-5);
}

// The learner calls from its OpenMP chunks: each thread builds and runs its own kernels.
TEST_F(Bf16Products, ThreadsOfAParallelRegionEachGetTheRightProduct) {
  const int kThreads = 4;
  std::vector<Mf> a(kThreads), b(kThreads), got(kThreads), want(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    a[t] = randomFloat(64, 96, 10 + t);
    b[t] = randomFloat(96, 128 + 32 * t, 20 + t);
    want[t] = a[t] * b[t];
    got[t] = Mf::Zero(64, b[t].cols());
  }
  std::vector<int> used(kThreads, 0);
#pragma omp parallel for num_threads(2) schedule(dynamic, 1)
  for (int t = 0; t < kThreads; ++t) used[t] = bf16Product(got[t], a[t], false, b[t], false, false);
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_TRUE(used[t]) << t;
    expectBf16Close(got[t], want[t], ("chunk " + std::to_string(t)).c_str());
  }
}

}  // namespace
}  // namespace quadruped_mpo
