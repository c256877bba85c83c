// The policy file (policy_file.h): a run's policy exported, read back and evaluated gives what its
// checkpoint gives; damaged, foreign and mismatched files are refused naming what is wrong; the
// numpy reader (scripts/read_policy.py) computes the same mean action as the C++ policy.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/experiment/policy_evaluation.h"
#include "quadruped_mpo/experiment/run_settings.h"
#include "quadruped_mpo/experiment/policy_file.h"

namespace quadruped_mpo {
namespace {

const std::string kReader = std::string(QUADRUPED_MPO_SCRIPTS) + "/read_policy.py";

std::string tempDir() {
  char pattern[] = "/tmp/quadruped_policy_file_XXXXXX";
  const char* dir = mkdtemp(pattern);
  if (dir == nullptr) throw std::runtime_error("mkdtemp failed");
  return dir;
}

// A short in-process run (tiny networks, 50-step episodes) whose checkpoint the tests export.
class PolicyFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(tempDir());
    const std::vector<std::string> arguments{
        "--task", "walk", "--seed", "4", "--env-steps", "600", "--episode-steps", "50", "--min-replay-size", "100",
        "--policy-layers", "16,16", "--critic-layers", "16", "--num-samples", "4", "--batch-size", "16", "--samples-per-insert", "4",
        "--evaluation-interval", "0", "--output-dir", *dir_ + "/run", "--quiet"};
    const ExperimentArguments parsed = parseExperimentArguments(arguments);
    std::ostringstream progress;
    runExperiment(parsed.config, progress);
  }
  static void TearDownTestSuite() {
    std::system(("rm -rf '" + *dir_ + "'").c_str());
    delete dir_;
  }

  static std::string checkpoint() { return *dir_ + "/run/checkpoint.bin"; }
  static std::string path(const std::string& name) { return *dir_ + "/" + name; }

  // Expects loading (as evaluate does) to throw std::runtime_error whose message holds `what`.
  static void expectRefused(const std::string& file, const std::string& what) {
    try {
      loadRun(file);
      ADD_FAILURE() << "loaded " << file << " (" << what << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }

  static std::string* dir_;
};

std::string* PolicyFileTest::dir_ = nullptr;

TEST_F(PolicyFileTest, AnExportedPolicyActsAndEvaluatesAsItsCheckpoint) {
  const LoadedRun from_checkpoint = loadRun(checkpoint());
  writePolicyFile(path("policy.qpol"), policyFileOf(from_checkpoint));
  EXPECT_TRUE(isPolicyFile(path("policy.qpol")));
  EXPECT_FALSE(isPolicyFile(checkpoint()));
  const LoadedRun from_file = loadRun(path("policy.qpol"));
  EXPECT_EQ(from_file.agent, nullptr);
  EXPECT_EQ(from_file.config.task, from_checkpoint.config.task);
  EXPECT_EQ(from_file.environment_steps, from_checkpoint.environment_steps);
  EXPECT_EQ(from_file.gradient_steps, from_checkpoint.gradient_steps);
  EXPECT_GT(from_file.gradient_steps, 0);
  EXPECT_TRUE(from_file.policy.network().parameters() == from_checkpoint.policy.network().parameters());
  // Small: the weights and the header, no replay (the checkpoint holds 600 transitions).
  EXPECT_LT(quadruped_common::readWholeFile(path("policy.qpol")).size(), 40000u);

  // The same mean actions, to the bit, and the same returns from the fixed evaluation set.
  std::mt19937_64 rng(3);
  std::normal_distribution<float> normal;
  const Eigen::MatrixXf observations = Eigen::MatrixXf::NullaryExpr(78, 5, [&]() { return normal(rng); });
  GaussianPolicy<float>::Workspace a, b;
  from_checkpoint.policy.forward(a, observations);
  from_file.policy.forward(b, observations);
  EXPECT_TRUE(a.mean == b.mean);
  EXPECT_TRUE(a.stddev == b.stddev);
  const std::vector<std::uint64_t> seeds = evaluationSetSeeds(3);
  LoadedRun short_checkpoint = loadRun(checkpoint(), std::nullopt, 60);
  LoadedRun short_file = loadRun(path("policy.qpol"), std::nullopt, 60);
  const PolicyEvaluation with_critic = evaluatePolicy(short_checkpoint, seeds);
  const PolicyEvaluation without = evaluatePolicy(short_file, seeds);
  EXPECT_EQ(with_critic.returns, without.returns);
  // The critic's values by posture come with a checkpoint (every visited state counted once), not
  // with a policy file, which holds no critic.
  EXPECT_EQ(with_critic.states_back + with_critic.states_side + with_critic.states_upright, with_critic.steps);
  for (const auto& [q, n] : {std::pair{with_critic.q_back, with_critic.states_back},
                            std::pair{with_critic.q_side, with_critic.states_side},
                            std::pair{with_critic.q_upright, with_critic.states_upright}}) {
    EXPECT_EQ(std::isfinite(q), n > 0) << q << " over " << n << " states";
  }
  EXPECT_TRUE(std::isnan(without.q_back) && std::isnan(without.q_side) && std::isnan(without.q_upright));
  // The policy's figures by posture come with both (the same policy), where a posture was visited.
  const std::int64_t counts[3] = {with_critic.states_back, with_critic.states_side, with_critic.states_upright};
  const double stddevs[3] = {without.stddev_back, without.stddev_side, without.stddev_upright};
  const double beyond[3] = {without.beyond_clip_back, without.beyond_clip_side, without.beyond_clip_upright};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(std::isfinite(stddevs[k]), counts[k] > 0) << k;
    if (counts[k] == 0) continue;
    EXPECT_GT(stddevs[k], 0.0) << k;
    EXPECT_GE(beyond[k], 0.0) << k;
    EXPECT_LE(beyond[k], 1.0) << k;
  }
  EXPECT_EQ(with_critic.stddev_back, without.stddev_back);
  EXPECT_EQ(with_critic.beyond_clip_side, without.beyond_clip_side);
}

// A run directory's settings: settings.yaml (the only settings file a run writes); a directory
// of the older runs, its arguments.txt; a malformed settings.yaml refused naming the file and key.
TEST_F(PolicyFileTest, ARunIsReadByItsSettingsFile) {
  const std::string run_dir = *dir_ + "/run";
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/" + RunFiles::kSettings));
  EXPECT_FALSE(std::filesystem::exists(run_dir + "/" + RunFiles::kArguments));
  EXPECT_FALSE(std::filesystem::exists(run_dir + "/config.txt"));
  const LoadedRun run = loadRun(checkpoint());
  EXPECT_EQ(run.config.episode_steps, 50);
  EXPECT_EQ(run.config.task, quadruped_sim::Task::kWalk);
  EXPECT_EQ(run.config.agent.mpo.policy_layers, (std::vector<int>{16, 16}));
  EXPECT_EQ(run.config.agent.mpo.seed, 4u);
  EXPECT_EQ(readRunSettings(run_dir).environment_step_budget, 600);
}

TEST_F(PolicyFileTest, AnOlderRunIsReadByItsArguments) {
  // The same run as the older runs kept it: its command line, no settings.yaml.
  const std::string old_dir = path("old");
  std::filesystem::create_directories(old_dir);
  std::filesystem::copy_file(checkpoint(), old_dir + "/checkpoint.bin", std::filesystem::copy_options::overwrite_existing);
  quadruped_common::writeFileAtomically(old_dir + "/" + RunFiles::kArguments,
                                        "--task\nwalk\n--seed\n4\n--env-steps\n600\n--episode-steps\n50\n"
                                        "--min-replay-size\n100\n--policy-layers\n16,16\n--critic-layers\n16\n--num-samples\n4\n"
                                        "--batch-size\n16\n--samples-per-insert\n4\n--evaluation-interval\n0\n"
                                        "--output-dir\n" + old_dir + "\n");
  const LoadedRun old_run = loadRun(old_dir + "/checkpoint.bin");
  EXPECT_EQ(old_run.config.episode_steps, 50);
  EXPECT_TRUE(old_run.policy.network().parameters() == loadRun(checkpoint()).policy.network().parameters());
  // A run directory committed with the documentation.
  const ExperimentConfig kept = readRunSettings(std::string(QUADRUPED_MPO_SCRIPTS) + "/../doc/symmetry_conditions/walk_normal_b256_s103");
  EXPECT_EQ(kept.agent.mpo.seed, 103u);
  EXPECT_EQ(kept.agent.mpo.batch_size, 256);
}

TEST_F(PolicyFileTest, AMalformedSettingsFileIsRefusedNamingTheFileAndTheKey) {
  const std::string bad_dir = path("bad");
  std::filesystem::create_directories(bad_dir);
  std::filesystem::copy_file(checkpoint(), bad_dir + "/checkpoint.bin", std::filesystem::copy_options::overwrite_existing);
  const std::string settings = bad_dir + "/" + RunFiles::kSettings;
  for (const auto& [text, key] : {std::pair<std::string, std::string>{"batch_size: many\n", "batch_size"},
                                  {"batch_size: 16\nbach_size: 16\n", "bach_size"},
                                  {"run:\n  task: swim\n", "run.task"},
                                  {"run:\n  episode_steps: [1, 2]\n", "run.episode_steps"},
                                  {"batch_size: 0\n", "batch_size"}}) {
    quadruped_common::writeFileAtomically(settings, text);
    try {
      loadRun(bad_dir + "/checkpoint.bin");
      ADD_FAILURE() << "loaded a run whose settings are " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(settings), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST_F(PolicyFileTest, DamagedFilesAreRefusedNamingWhatIsWrong) {
  const PolicyFile good = policyFileOf(loadRun(checkpoint()));
  const std::string bytes = policyFileBytes(good);
  const std::string file = path("damaged.qpol");
  // Truncated.
  quadruped_common::writeFileAtomically(file, bytes.substr(0, bytes.size() / 2));
  expectRefused(file, "CRC-32");
  quadruped_common::writeFileAtomically(file, bytes.substr(0, 20));
  expectRefused(file, "truncated");
  // A flipped parameter byte.
  std::string corrupt = bytes;
  corrupt[corrupt.size() - 40] ^= 0x10;
  quadruped_common::writeFileAtomically(file, corrupt);
  expectRefused(file, "corrupt (CRC-32 mismatch)");
  // Another format version, its checksum made right.
  std::string other = bytes;
  other[8] = 7;
  const std::uint32_t crc = quadruped_common::crc32(other.data(), other.size() - 4);
  std::memcpy(&other[other.size() - 4], &crc, 4);
  quadruped_common::writeFileAtomically(file, other);
  expectRefused(file, "format version 7");
  // Layers that do not match the parameters.
  PolicyFile wrong = good;
  wrong.policy_layers = {16, 8};
  writePolicyFile(file, wrong);
  expectRefused(file, "parameters where policy_layers 16,8 need");
  // A list that is short for its dimension.
  wrong = good;
  wrong.action_names.pop_back();
  writePolicyFile(file, wrong);
  expectRefused(file, "11 action_names for 12 entries");
}

// action_repeat: written only when not 1, read back, taken by a loaded run, whose evaluation holds
// each mean action for that many steps; a bad one is refused by name.
TEST_F(PolicyFileTest, TheActionRepeatRoundTripsAndTheEvaluationHoldsIt) {
  PolicyFile file = policyFileOf(loadRun(checkpoint()));
  EXPECT_EQ(file.action_repeat, 1);
  EXPECT_EQ(policyFileBytes(file).find("action_repeat"), std::string::npos);
  const std::string plain_name = path("repeat1.qpol");
  writePolicyFile(plain_name, file);
  file.action_repeat = 3;
  const std::string name = path("repeat3.qpol");
  writePolicyFile(name, file);
  EXPECT_EQ(readPolicyFile(name).action_repeat, 3);
  const LoadedRun run = loadRun(name, std::nullopt, 60);
  EXPECT_EQ(run.config.agent.action_repeat, 3);
  // The same policy from the same start: holding its actions moves the robot elsewhere.
  const PolicyEvaluation held = evaluatePolicy(run, {Agent::evaluationSeed(0)});
  const PolicyEvaluation every = evaluatePolicy(loadRun(plain_name, std::nullopt, 60), {Agent::evaluationSeed(0)});
  ASSERT_EQ(held.steps, 60);
  ASSERT_EQ(every.steps, 60);
  EXPECT_NE(held.returns[0], every.returns[0]);
  // Out of range: refused with the key.
  file.action_repeat = 0;
  writePolicyFile(name, file);
  expectRefused(name, "has action_repeat 0");
}

// observation_normalization: the normaliser's shift and scale round-trip to the bit and the
// policy read back applies them; a file without them has no such keys; a bad one is refused.
TEST_F(PolicyFileTest, TheObservationNormalizerRoundTripsAndIsApplied) {
  PolicyFile file = policyFileOf(loadRun(checkpoint()));
  EXPECT_TRUE(file.observation_shift.empty());
  EXPECT_EQ(policyFileBytes(file).find("observation_shift"), std::string::npos);
  std::mt19937_64 rng(12);
  std::normal_distribution<float> normal;
  for (int i = 0; i < file.observation_dim; ++i) {
    file.observation_shift.push_back(normal(rng) / 3.0f);
    file.observation_scale.push_back(0.25f + std::abs(normal(rng)) / 7.0f);
  }
  const std::string name = path("normalised.qpol");
  writePolicyFile(name, file);
  const PolicyFile read = readPolicyFile(name);
  EXPECT_EQ(read.observation_shift, file.observation_shift);
  EXPECT_EQ(read.observation_scale, file.observation_scale);
  // The policy of the file is the plain network at clip((s - shift) * scale, -10, 10).
  const GaussianPolicy<float> policy = policyOf(read);
  PolicyFile plain_file = read;
  plain_file.observation_shift.clear();
  plain_file.observation_scale.clear();
  const GaussianPolicy<float> plain = policyOf(plain_file);
  Eigen::VectorXf s(file.observation_dim), normalised(file.observation_dim);
  for (int i = 0; i < file.observation_dim; ++i) {
    s(i) = 3.0f * normal(rng);
    normalised(i) = std::min(10.0f, std::max(-10.0f, (s(i) - file.observation_shift[i]) * file.observation_scale[i]));
  }
  GaussianPolicy<float>::Workspace ws, plain_ws;
  policy.forward(ws, s);
  plain.forward(plain_ws, normalised);
  EXPECT_TRUE(ws.mean == plain_ws.mean);
  // A loaded run of the file acts with it (loadRun, as evaluate and policy_player load it).
  const LoadedRun run = loadRun(name);
  EXPECT_TRUE(run.policy.observationNormalizer().shift() == policy.observationNormalizer().shift());
  // Bad normalisers are refused by name.
  PolicyFile wrong = file;
  wrong.observation_scale.pop_back();
  writePolicyFile(name, wrong);
  expectRefused(name, "observation_scale for");
  wrong = file;
  wrong.observation_scale[3] = 0.0f;
  writePolicyFile(name, wrong);
  expectRefused(name, "observation normaliser that is not finite with scale > 0 at entry 3");
}

TEST_F(PolicyFileTest, AFileOfAnotherModelIsRefused) {
  const PolicyFile good = policyFileOf(loadRun(checkpoint()));
  const std::string file = path("other.qpol");
  PolicyFile other = good;
  std::swap(other.observation_names[0], other.observation_names[1]);
  writePolicyFile(file, other);
  expectRefused(file, "observation layout differs");
  other = good;
  other.action_high[2] += 0.5;
  writePolicyFile(file, other);
  expectRefused(file, "control range of " + good.action_names[2]);
  other = good;
  other.action_mirror_signs[0] = -other.action_mirror_signs[0];
  writePolicyFile(file, other);
  expectRefused(file, "mirror differs");
  other = good;
  other.condition = "equivariant";
  writePolicyFile(file, other);
  expectRefused(file, "symmetrised does not match");
}

// The numpy reader's mean action equals the C++ policy's (to float32 rounding), plain and symmetrised.
TEST_F(PolicyFileTest, ThePythonReaderComputesTheSameMeanAction) {
  PolicyFile file = policyFileOf(loadRun(checkpoint()));
  std::mt19937_64 rng(11);
  std::normal_distribution<float> normal;
  // Parameters of a visible size, so that the comparison is not of near-zero outputs.
  for (Eigen::Index i = 0; i < file.parameters.size(); ++i) file.parameters(i) = 0.3f * normal(rng);
  std::vector<float> shift(78), scale(78);
  for (int i = 0; i < 78; ++i) {
    shift[i] = 0.5f * normal(rng);
    scale[i] = 0.5f + std::abs(normal(rng));
  }
  for (int variant = 0; variant < 4; ++variant) {
    const bool symmetrised = variant % 2 == 1;
    file.symmetrised = symmetrised;
    // Variants 2 and 3 with an observation normaliser (observation_normalization).
    file.observation_shift = variant >= 2 ? shift : std::vector<float>();
    file.observation_scale = variant >= 2 ? scale : std::vector<float>();
    writePolicyFile(path("reader.qpol"), file);
    Eigen::VectorXf observation(78);
    for (int i = 0; i < 78; ++i) observation(i) = normal(rng);
    std::string list;
    for (int i = 0; i < 78; ++i) list += (i ? "," : "") + std::to_string(observation(i));
    // std::to_string keeps 6 decimals: the C++ side reads the same text.
    for (int i = 0; i < 78; ++i) observation(i) = std::stof(std::to_string(observation(i)));
    const std::string out = path("reader.out");
    const std::string command = std::string(QUADRUPED_MPO_PYTHON) + " '" + kReader + "' '" + path("reader.qpol") +
                                "' --observation=" + list + " > '" + out + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << quadruped_common::readWholeFile(out);
    const std::string text = quadruped_common::readWholeFile(out);
    const std::size_t at = text.find("mean_action: ");
    ASSERT_NE(at, std::string::npos) << text;
    std::stringstream values(text.substr(at + 13, text.find('\n', at) - at - 13));
    GaussianPolicy<float> policy = policyOf(file);
    GaussianPolicy<float>::Workspace ws;
    policy.forward(ws, observation);
    int k = 0;
    for (std::string item; std::getline(values, item, ',');) {
      ASSERT_LT(k, 12);
      EXPECT_NEAR(std::stod(item), ws.mean(k, 0), 1e-5 + 1e-5 * std::abs(ws.mean(k, 0))) << "action " << k
                                                                                           << " variant " << variant;
      ++k;
    }
    EXPECT_EQ(k, 12);
  }
  // A damaged file is refused by the reader too.
  std::string bytes = quadruped_common::readWholeFile(path("reader.qpol"));
  bytes[bytes.size() - 10] ^= 1;
  quadruped_common::writeFileAtomically(path("reader_bad.qpol"), bytes);
  const std::string command = std::string(QUADRUPED_MPO_PYTHON) + " '" + kReader + "' '" + path("reader_bad.qpol") +
                              "' > '" + path("reader_bad.out") + "' 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_NE(quadruped_common::readWholeFile(path("reader_bad.out")).find("CRC-32"), std::string::npos);
}

}  // namespace
}  // namespace quadruped_mpo
