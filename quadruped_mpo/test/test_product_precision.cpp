// The oneDNN matrix products (product_precision.h): the switch, its refusals, bfloat16 products
// that agree with float32 to bfloat16's precision and float32_onednn ones that agree with Eigen's to
// roundoff, for every transpose the linear layers use, with and without accumulation, on one
// thread and inside the learner's OpenMP chunks, and a learner whose float32_onednn updates are the
// same on one thread and two. The products need oneDNN (bfloat16 also a CPU with avx512_bf16):
// elsewhere those tests are skipped, saying why, and the refusal is tested instead.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/product_precision.h"
#include "toy_tasks.h"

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

// One forward and backward pass, with the given precision set, of the same seeded 40-128-128-64
// network on the same 300 inputs: its output and parameter gradient.
struct MlpPass {
  Mf output;
  Eigen::VectorXf grad;
};
MlpPass mlpPass(ProductPrecision precision) {
  Mlp<float> net(40, {128, 128}, 64);
  std::mt19937_64 rng(5);
  net.initialize(rng, 1.0f, 1.0f);
  const Mf input = randomFloat(40, 300, 6), grad_out = randomFloat(64, 300, 7);
  setProductPrecision(precision);
  Mlp<float>::Workspace ws;
  MlpPass pass;
  pass.output = net.forward(ws, input);
  pass.grad = Eigen::VectorXf::Zero(net.numParameters());
  net.backward(pass.grad, nullptr, ws, input, grad_out);
  return pass;
}

// start + op(a) op(b) by Eigen: the reference the oneDNN products are held to.
Mf eigenProduct(const ConstMatrixRef<float>& a, bool transpose_a, const ConstMatrixRef<float>& b, bool transpose_b,
                Mf start) {
  if (transpose_a && transpose_b) start.noalias() += a.transpose() * b.transpose();
  else if (transpose_a) start.noalias() += a.transpose() * b;
  else if (transpose_b) start.noalias() += a * b.transpose();
  else start.noalias() += a * b;
  return start;
}

std::string layoutName(bool transpose_a, bool transpose_b, bool accumulate) {
  return std::string("transpose_a ") + (transpose_a ? "1" : "0") + ", transpose_b " + (transpose_b ? "1" : "0") +
         ", accumulate " + (accumulate ? "1" : "0");
}

// Setting precision fails with exactly `why` and leaves float32 set.
void expectRefused(ProductPrecision precision, const std::string& why) {
  try {
    setProductPrecision(precision);
    ADD_FAILURE() << productPrecisionName(precision) << " was set although " << why;
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
  EXPECT_EQ(productPrecision(), ProductPrecision::kFloat32);
}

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
  EXPECT_EQ(parseProductPrecision("float32_onednn"), ProductPrecision::kFloat32OneDnn);
  EXPECT_STREQ(productPrecisionName(ProductPrecision::kFloat32OneDnn), "float32_onednn");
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
  expectRefused(ProductPrecision::kBfloat16, why);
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
        const Mf want = eigenProduct(a, transpose_a, b, transpose_b, accumulate ? start : Mf::Zero(m, n));
        Mf got = start;
        ASSERT_TRUE(bf16Product(got, a, transpose_a, b, transpose_b, accumulate));
        // The same shape again reuses its kernel and gives the same numbers.
        Mf again = start;
        ASSERT_TRUE(bf16Product(again, a, transpose_a, b, transpose_b, accumulate));
        const std::string what = layoutName(transpose_a, transpose_b, accumulate);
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
  const MlpPass f32 = mlpPass(ProductPrecision::kFloat32), bf16 = mlpPass(ProductPrecision::kBfloat16);
  const Mf &out32 = f32.output, &out16 = bf16.output;
  const Eigen::VectorXf &grad32 = f32.grad, &grad16 = bf16.grad;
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

// Sets float32_onednn for one test and puts float32 back after it.
class OneDnnProducts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!oneDnnUnavailable().empty()) GTEST_SKIP() << oneDnnUnavailable();
    setProductPrecision(ProductPrecision::kFloat32OneDnn);
  }
  void TearDown() override { setProductPrecision(ProductPrecision::kFloat32); }
};

// Where oneDNN is missing, asking for float32_onednn says why and leaves float32 set.
TEST(ProductPrecision, Float32OneDnnIsRefusedWithItsReasonWithoutOneDnn) {
  const std::string why = oneDnnUnavailable();
  if (why.empty()) GTEST_SKIP() << "this build has oneDNN";
  expectRefused(ProductPrecision::kFloat32OneDnn, why);
}

// float32 through another kernel: equal to Eigen's to roundoff (not to the bit: the summation
// order differs), in every layout the layers use, over views with gaps between columns too.
TEST_F(OneDnnProducts, EveryTransposeAndAccumulationAgreesWithEigenToRoundoff) {
  const Eigen::Index m = 96, k = 80, n = 200;
  for (bool transpose_a : {false, true}) {
    for (bool transpose_b : {false, true}) {
      for (bool accumulate : {false, true}) {
        // Operands as blocks of larger matrices: leading dimensions other than their rows.
        const Mf a_store = randomFloat(transpose_a ? k + 5 : m + 5, transpose_a ? m : k, 1);
        const Mf b_store = randomFloat(transpose_b ? n + 3 : k + 3, transpose_b ? k : n, 2);
        const auto a = a_store.topRows(transpose_a ? k : m);
        const auto b = b_store.topRows(transpose_b ? n : k);
        const Mf start = randomFloat(m, n, 3);
        const Mf want = eigenProduct(a, transpose_a, b, transpose_b, accumulate ? start : Mf::Zero(m, n));
        Mf got = start;
        ASSERT_TRUE(oneDnnProduct(got, a, transpose_a, b, transpose_b, accumulate));
        const std::string what = layoutName(transpose_a, transpose_b, accumulate);
        EXPECT_LT(relativeError(got, want), 1e-6) << what;
      }
    }
  }
}

// Without accumulation the output's old contents are never read (a freshly resized gradient
// buffer may hold anything, NaN included).
TEST_F(OneDnnProducts, AnOverwrittenOutputsOldNansDoNotReachTheProduct) {
  const Mf a = randomFloat(32, 24, 1), b = randomFloat(24, 40, 2);
  Mf out = Mf::Constant(32, 40, std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(oneDnnProduct(out, a, false, b, false, false));
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT(relativeError(out, a * b), 1e-6);
}

TEST_F(OneDnnProducts, OutputsWithASideUnderEightStayWithEigen) {
  Mf out = Mf::Zero(1, 256);
  EXPECT_FALSE(oneDnnProduct(out, randomFloat(1, 128, 1), false, randomFloat(128, 256, 2), false, true));
  EXPECT_TRUE(out.isZero());
  // bfloat16's entry point does nothing under float32_onednn, and the other way round.
  Mf square = Mf::Zero(64, 64);
  EXPECT_FALSE(bf16Product(square, randomFloat(64, 64, 1), false, randomFloat(64, 64, 2), false, true));
  setProductPrecision(ProductPrecision::kFloat32);
  EXPECT_FALSE(oneDnnProduct(square, randomFloat(64, 64, 1), false, randomFloat(64, 64, 2), false, true));
  EXPECT_TRUE(square.isZero());
}

// The layers and the critic's sampled forward route through the switch (the count of oneDNN
// products grows by each pass's products) and agree with Eigen's passes to roundoff.
TEST_F(OneDnnProducts, AnMlpAndTheSampledCriticAgreeWithEigenToRoundoff) {
  const std::int64_t before_eigen = oneDnnProductCount();
  const MlpPass eigen = mlpPass(ProductPrecision::kFloat32);
  EXPECT_EQ(oneDnnProductCount(), before_eigen);
  const MlpPass onednn = mlpPass(ProductPrecision::kFloat32OneDnn);
  // Three forward products, three weight gradients, two input gradients (none for the input layer).
  EXPECT_EQ(oneDnnProductCount() - before_eigen, 8);
  EXPECT_LT(relativeError(onednn.output, eigen.output), 1e-5);
  EXPECT_LT((onednn.grad - eigen.grad).norm() / eigen.grad.norm(), 1e-5);

  std::mt19937_64 rng(5);

  Critic<float> critic(30, 12, {128, 128}, false, CategoricalSupport{});
  critic.network().initialize(rng, 1.0f, 1.0f);
  const Mf states = randomFloat(30, 32, 8), actions = randomFloat(12, 32 * 20, 9);
  Critic<float>::Workspace ws;
  setProductPrecision(ProductPrecision::kFloat32);
  const Mf eigen_q = critic.forwardSampled(ws, states, actions, 20);
  setProductPrecision(ProductPrecision::kFloat32OneDnn);
  const std::int64_t before = oneDnnProductCount();
  const Mf onednn_q = critic.forwardSampled(ws, states, actions, 20);
  // The first layer's state and action parts and the hidden layer; the one-row output stays with Eigen.
  EXPECT_EQ(oneDnnProductCount() - before, 3);
  EXPECT_LT(relativeError(onednn_q, eigen_q), 1e-5);
}

// The learner's results do not depend on its thread count under float32_onednn either: each
// oneDNN product runs on one thread, inside the chunks and outside.
TEST_F(OneDnnProducts, ALearnersUpdatesAreTheSameOnOneThreadAndTwo) {
  const testing::Bandit task = testing::linearBandit();
  MpoConfig config = testing::smallConfig(task);
  config.critic_layers = {64, 64};
  config.batch_size = 128;
  auto run = [&](int threads) {
    Eigen::setNbThreads(threads);
    MpoLearner learner(config);
    std::mt19937_64 data(3);
    for (int i = 0; i < 5; ++i) learner.update(testing::banditBatch(task, config.batch_size, data));
    return std::make_pair(learner.policyParameters(), Eigen::VectorXf(learner.critic().network().parameters()));
  };
  const auto one = run(1), two = run(2);
  Eigen::setNbThreads(1);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

}  // namespace
}  // namespace quadruped_mpo
