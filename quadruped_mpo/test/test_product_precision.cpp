// The oneDNN and OpenBLAS matrix products (product_precision.h): the switch, its refusals, bfloat16
// products that agree with float32 to bfloat16's precision and float32_onednn and float32_mixed
// ones that agree with Eigen's to roundoff, for every transpose the linear layers use, with and
// without accumulation, on one thread and inside the learner's OpenMP chunks, float32_mixed's shape
// rule, and learners whose float32_onednn and float32_mixed updates are the same on one thread and
// two. The products need oneDNN (bfloat16 also a CPU with avx512_bf16, float32_mixed also
// OpenBLAS): elsewhere those tests are skipped, saying why, and the refusal is tested instead.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/mlp.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/openblas_sgemm.h"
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

// Sets precision P for one test (skipped, saying why, where it cannot run here) and puts float32
// back after it.
template <ProductPrecision P>
class WithPrecision : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!precisionUnavailable(P).empty()) GTEST_SKIP() << precisionUnavailable(P);
    setProductPrecision(P);
  }
  void TearDown() override { setProductPrecision(ProductPrecision::kFloat32); }
};
using Bf16Products = WithPrecision<ProductPrecision::kBfloat16>;
using OneDnnProducts = WithPrecision<ProductPrecision::kFloat32OneDnn>;
using MixedProducts = WithPrecision<ProductPrecision::kFloat32Mixed>;

// One forward and backward pass, with the given precision set, of the same seeded 40-H-H-64
// network (H = hidden, 128 unless given) on the same 300 inputs: its output and parameter gradient.
struct MlpPass {
  Mf output;
  Eigen::VectorXf grad;
};
MlpPass mlpPass(ProductPrecision precision, int hidden = 128) {
  Mlp<float> net(40, {hidden, hidden}, 64);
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

// The sampled forward (20 action samples per state) of the same seeded critic of 30 observations
// and 12 actions, two hidden layers `hidden` wide, on `states` states, with the given precision set.
Mf sampledCriticQ(int hidden, Eigen::Index states, ProductPrecision precision) {
  std::mt19937_64 rng(5);
  Critic<float> critic(30, 12, {hidden, hidden}, false, CategoricalSupport{});
  critic.network().initialize(rng, 1.0f, 1.0f);
  const Mf observations = randomFloat(30, states, 8), actions = randomFloat(12, states * 20, 9);
  Critic<float>::Workspace ws;
  setProductPrecision(precision);
  return critic.forwardSampled(ws, observations, actions, 20);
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

// A small learner's policy and critic parameters after five seeded updates on a linear bandit
// (batch 128, the critic critic_layers wide) on the given thread count, which is put back to one.
struct LearnerParameters {
  Eigen::VectorXf policy, critic;
};
LearnerParameters learnerAfterFiveUpdates(std::vector<int> critic_layers, int threads) {
  const testing::Bandit task = testing::linearBandit();
  MpoConfig config = testing::smallConfig(task);
  config.critic_layers = std::move(critic_layers);
  config.batch_size = 128;
  Eigen::setNbThreads(threads);
  MpoLearner learner(config);
  std::mt19937_64 data(3);
  for (int i = 0; i < 5; ++i) learner.update(testing::banditBatch(task, config.batch_size, data));
  Eigen::setNbThreads(1);
  return {learner.policyParameters(), learner.critic().network().parameters()};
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
  EXPECT_EQ(parseProductPrecision("float32_mixed"), ProductPrecision::kFloat32Mixed);
  EXPECT_STREQ(productPrecisionName(ProductPrecision::kFloat32Mixed), "float32_mixed");
  EXPECT_EQ(productPrecisionChoices("|"), "float32|float32_onednn|float32_mixed|bfloat16");
  try {
    parseProductPrecision("bf16");
    FAIL() << "bf16 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'bf16'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("float32, float32_onednn, float32_mixed, bfloat16"), std::string::npos)
        << e.what();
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


// Where oneDNN is missing, asking for float32_onednn says why and leaves float32 set.
TEST(ProductPrecision, Float32OneDnnIsRefusedWithItsReasonWithoutOneDnn) {
  const std::string why = oneDnnUnavailable();
  if (why.empty()) GTEST_SKIP() << "this build has oneDNN";
  expectRefused(ProductPrecision::kFloat32OneDnn, why);
}

// out (+)= op(a) op(b) through `product` (oneDnnProduct or mixedProduct) for an m x k by k x n
// product in every layout the layers use, the operands views with gaps between columns:
// equal to Eigen's to roundoff (not to the bit: the summation order differs). `after` checks
// what else each product should have done, given the layout's name.
template <typename Product, typename After>
void expectEveryLayoutAgreesWithEigen(Product product, Eigen::Index m, Eigen::Index n, Eigen::Index k,
                                      const After& after) {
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
        ASSERT_TRUE(product(got, a, transpose_a, b, transpose_b, accumulate));
        const std::string what = layoutName(transpose_a, transpose_b, accumulate);
        EXPECT_LT(relativeError(got, want), 1e-6) << what;
        after(what);
      }
    }
  }
}

TEST_F(OneDnnProducts, EveryTransposeAndAccumulationAgreesWithEigenToRoundoff) {
  expectEveryLayoutAgreesWithEigen(oneDnnProduct, 96, 200, 80, [](const std::string&) {});
}

// Without accumulation the output's old contents are never read (a freshly resized gradient
// buffer may hold anything, NaN included): an m x k by k x n product through `product`
// (oneDnnProduct or mixedProduct) into an output of NaNs.
template <typename Product>
void expectOldNansUnread(Product product, Eigen::Index m, Eigen::Index k, Eigen::Index n) {
  const Mf a = randomFloat(m, k, 1), b = randomFloat(k, n, 2);
  Mf out = Mf::Constant(m, n, std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(product(out, a, false, b, false, false));
  EXPECT_TRUE(out.allFinite());
  EXPECT_LT(relativeError(out, a * b), 1e-6);
}

TEST_F(OneDnnProducts, AnOverwrittenOutputsOldNansDoNotReachTheProduct) { expectOldNansUnread(oneDnnProduct, 32, 24, 40); }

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

  const Mf eigen_q = sampledCriticQ(128, 32, ProductPrecision::kFloat32);
  const std::int64_t before = oneDnnProductCount();
  const Mf onednn_q = sampledCriticQ(128, 32, ProductPrecision::kFloat32OneDnn);
  // The first layer's state and action parts and the hidden layer; the one-row output stays with Eigen.
  EXPECT_EQ(oneDnnProductCount() - before, 3);
  EXPECT_LT(relativeError(onednn_q, eigen_q), 1e-5);
}

// The learner's results do not depend on its thread count under float32_onednn either: each
// oneDNN product runs on one thread, inside the chunks and outside.
TEST_F(OneDnnProducts, ALearnersUpdatesAreTheSameOnOneThreadAndTwo) {
  const LearnerParameters one = learnerAfterFiveUpdates({64, 64}, 1), two = learnerAfterFiveUpdates({64, 64}, 2);
  EXPECT_EQ(one.policy, two.policy);
  EXPECT_EQ(one.critic, two.critic);
}

// float32_mixed's rule on the shapes of both size sets (bench_gemm_ceiling's rows): the 512-wide
// critic's products and the 256-wide layers' square ones to OpenBLAS, the default sizes' and the
// narrow ones to oneDNN, one-row outputs to Eigen.
TEST(ProductPrecision, Float32MixedGivesEachShapeTheKernelItWasMeasuredFastestWith) {
  struct Case {
    Eigen::Index m, n, k;
    ProductKernel kernel;
  };
  const std::vector<Case> cases{
      {512, 160, 512, ProductKernel::kOpenBlas},  // reference target critic, hidden layer
      {512, 256, 90, ProductKernel::kOpenBlas},   // reference critic fit, first layer
      {512, 90, 256, ProductKernel::kOpenBlas},   // ... its weight gradient
      {256, 256, 256, ProductKernel::kOpenBlas},  // reference M-step policy, hidden layer
      {256, 64, 256, ProductKernel::kOneDnn},     // reference target policy (2^22: under the volume)
      {256, 256, 78, ProductKernel::kOneDnn},     // reference M-step policy, first layer (k 78 over 64, small volume)
      {512, 160, 12, ProductKernel::kOneDnn},     // the critic's action part (k 12)
      {24, 256, 256, ProductKernel::kOneDnn},     // the policy's output layer
      {128, 640, 128, ProductKernel::kOneDnn},    // default target critic (m 128)
      {128, 128, 256, ProductKernel::kOneDnn},    // default critic fit weight gradient
      {1, 640, 128, ProductKernel::kEigen},       // a critic's one output row
      {128, 256, 1, ProductKernel::kOneDnn},      // its input gradient: output 128 x 256
      {512, 7, 512, ProductKernel::kEigen},       // an output under 8 columns
  };
  for (const Case& c : cases) {
    EXPECT_EQ(mixedProductKernel(c.m, c.n, c.k), c.kernel)
        << c.m << " x " << c.n << " x " << c.k << ": " << productKernelName(mixedProductKernel(c.m, c.n, c.k));
  }
  // The volume bound is inclusive: 256 x 128 x 256 is exactly 2^23.
  EXPECT_EQ(mixedProductKernel(256, 128, 256), ProductKernel::kOpenBlas);
  EXPECT_EQ(mixedProductKernel(256, 127, 256), ProductKernel::kOneDnn);
}


// Where oneDNN or OpenBLAS is missing, asking for float32_mixed says which and leaves float32 set.
TEST(ProductPrecision, Float32MixedIsRefusedWithItsReasonWithoutOneDnnOrOpenBlas) {
  const std::string why = mixedUnavailable();
  if (why.empty()) GTEST_SKIP() << "this build has oneDNN and this machine OpenBLAS (" << openBlasDescription() << ")";
  EXPECT_NE(why.find(oneDnnUnavailable().empty() ? "libopenblas0-pthread" : "libdnnl-dev"), std::string::npos) << why;
  expectRefused(ProductPrecision::kFloat32Mixed, why);
}

// Both kernels of the rule, each in every layout the layers use: equal to Eigen's to roundoff, and
// each product counted against the kernel that ran it.
TEST_F(MixedProducts, EveryTransposeAndAccumulationAgreesWithEigenOnBothKernels) {
  // 256 x 130 x 300 goes to OpenBLAS, 96 x 200 x 80 to oneDNN.
  for (const auto& [m, n, k, kernel] : {std::make_tuple(Eigen::Index(256), Eigen::Index(130), Eigen::Index(300),
                                                        ProductKernel::kOpenBlas),
                                        std::make_tuple(Eigen::Index(96), Eigen::Index(200), Eigen::Index(80),
                                                        ProductKernel::kOneDnn)}) {
    ASSERT_EQ(mixedProductKernel(m, n, k), kernel);
    std::int64_t blas = openBlasProductCount(), dnnl = oneDnnProductCount();
    expectEveryLayoutAgreesWithEigen(mixedProduct, m, n, k, [&, kernel = kernel](const std::string& what) {
      EXPECT_EQ(openBlasProductCount() - blas, kernel == ProductKernel::kOpenBlas ? 1 : 0) << what;
      EXPECT_EQ(oneDnnProductCount() - dnnl, kernel == ProductKernel::kOneDnn ? 1 : 0) << what;
      blas = openBlasProductCount();
      dnnl = oneDnnProductCount();
    });
  }
}

// OpenBLAS with beta 0 writes its output rather than scaling it.
TEST_F(MixedProducts, AnOverwrittenOutputsOldNansDoNotReachAnOpenBlasProduct) {
  const std::int64_t before = openBlasProductCount();
  expectOldNansUnread(mixedProduct, 256, 128, 300);
  EXPECT_EQ(openBlasProductCount() - before, 1);
}

// One-row outputs stay with Eigen, and the other routes' entry points do nothing under
// float32_mixed, as mixedProduct does nothing under them.
TEST_F(MixedProducts, EigensShapesAndTheOtherPrecisionsEntryPointsAreLeftAlone) {
  Mf row = Mf::Zero(1, 640);
  EXPECT_FALSE(mixedProduct(row, randomFloat(1, 128, 1), false, randomFloat(128, 640, 2), false, true));
  EXPECT_TRUE(row.isZero());
  Mf square = Mf::Zero(256, 256);
  EXPECT_FALSE(oneDnnProduct(square, randomFloat(256, 256, 1), false, randomFloat(256, 256, 2), false, true));
  EXPECT_FALSE(bf16Product(square, randomFloat(256, 256, 1), false, randomFloat(256, 256, 2), false, true));
  setProductPrecision(ProductPrecision::kFloat32OneDnn);
  EXPECT_FALSE(mixedProduct(square, randomFloat(256, 256, 1), false, randomFloat(256, 256, 2), false, true));
  EXPECT_TRUE(square.isZero());
}

// The learner calls from its OpenMP chunks: OpenBLAS, held to one thread, runs each chunk's
// product on the chunk's own thread, and every one comes out as it does alone.
TEST_F(MixedProducts, ThreadsOfAParallelRegionEachGetTheSameProductAsAlone) {
  const int kChunks = 6;
  std::vector<Mf> a(kChunks), b(kChunks), alone(kChunks), together(kChunks);
  for (int t = 0; t < kChunks; ++t) {
    a[t] = randomFloat(512, 256, 10 + t);
    b[t] = randomFloat(256, 100 + 20 * t, 20 + t);
    alone[t] = Mf::Zero(512, b[t].cols());
    ASSERT_TRUE(mixedProduct(alone[t], a[t], false, b[t], false, false));
    together[t] = Mf::Zero(512, b[t].cols());
  }
  const std::int64_t before = openBlasProductCount();
  std::vector<int> used(kChunks, 0);
#pragma omp parallel for num_threads(2) schedule(dynamic, 1)
  for (int t = 0; t < kChunks; ++t) used[t] = mixedProduct(together[t], a[t], false, b[t], false, false);
  EXPECT_EQ(openBlasProductCount() - before, kChunks);
  for (int t = 0; t < kChunks; ++t) {
    ASSERT_TRUE(used[t]) << t;
    EXPECT_EQ(together[t], alone[t]) << "chunk " << t;
  }
}

// The layers and the critic's sampled forward route through the rule: a 256-wide network sends
// its square products to OpenBLAS and its narrow ones to oneDNN, and agrees with Eigen's pass to
// roundoff.
TEST_F(MixedProducts, AnMlpAndTheSampledCriticAgreeWithEigenToRoundoff) {
  const MlpPass eigen = mlpPass(ProductPrecision::kFloat32, 256);
  const std::int64_t blas_before = openBlasProductCount(), dnnl_before = oneDnnProductCount();
  const MlpPass mixed = mlpPass(ProductPrecision::kFloat32Mixed, 256);
  // The hidden layer's forward (256 x 300 x 256), weight gradient (256 x 256 x 300) and input
  // gradient (256 x 300 x 256) go to OpenBLAS; the input layer's forward (k 40) and weight
  // gradient (n 40), the output layer's forward and weight gradient (m 64) and its input gradient
  // (256 x 300 x 64, under the volume) to oneDNN.
  EXPECT_EQ(openBlasProductCount() - blas_before, 3);
  EXPECT_EQ(oneDnnProductCount() - dnnl_before, 5);
  EXPECT_LT(relativeError(mixed.output, eigen.output), 1e-5);
  EXPECT_LT((mixed.grad - eigen.grad).norm() / eigen.grad.norm(), 1e-5);

  const Mf eigen_q = sampledCriticQ(512, 8, ProductPrecision::kFloat32);
  const std::int64_t blas = openBlasProductCount(), dnnl = oneDnnProductCount();
  const Mf mixed_q = sampledCriticQ(512, 8, ProductPrecision::kFloat32Mixed);
  // The hidden 512 x 160 x 512 layer to OpenBLAS; the first layer's state part (512 x 8) and
  // action part (k 12) to oneDNN; the one-row output to Eigen.
  EXPECT_EQ(openBlasProductCount() - blas, 1);
  EXPECT_EQ(oneDnnProductCount() - dnnl, 2);
  EXPECT_LT(relativeError(mixed_q, eigen_q), 1e-5);
}

// The learner's results do not depend on its thread count under float32_mixed: both kernels run
// each product on one thread, inside the chunks and outside.
TEST_F(MixedProducts, ALearnersUpdatesAreTheSameOnOneThreadAndTwo) {
  // A critic wide enough that its fit (256 x 128 x 256) goes to OpenBLAS.
  const std::int64_t before = openBlasProductCount();
  const LearnerParameters one = learnerAfterFiveUpdates({256, 256}, 1), two = learnerAfterFiveUpdates({256, 256}, 2);
  EXPECT_GT(openBlasProductCount(), before);
  EXPECT_EQ(one.policy, two.policy);
  EXPECT_EQ(one.critic, two.critic);
}

}  // namespace
}  // namespace quadruped_mpo
