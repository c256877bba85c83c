#include "quadruped_mpo/experiment/policy_evaluation.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "quadruped_mpo/agent/checkpoint_config.h"
#include "quadruped_mpo/experiment/run_settings.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_symmetry/move_mirror.h"

namespace quadruped_mpo {

namespace {

struct HingePair {
  int dof_a, dof_b;  // qfrc indices of the joint and its counterpart
  int sign;
  std::string name;
};

// The mirrored hinge pairs of the model (self-mirrored joints left out: nothing to compare).
std::vector<HingePair> hingePairs(const mjModel* model, const quadruped_symmetry::SagittalMirror& mirror) {
  std::vector<HingePair> pairs;
  for (const auto& p : mirror.jointPairs()) {
    if (p.joint == p.counterpart) continue;
    const int a = mj_name2id(model, mjOBJ_JOINT, p.joint.c_str());
    const int b = mj_name2id(model, mjOBJ_JOINT, p.counterpart.c_str());
    if (a < 0 || b < 0) continue;  // a URDF joint the MJCF does not have
    pairs.push_back({model->jnt_dofadr[a], model->jnt_dofadr[b], p.sign, p.joint + "<->" + p.counterpart});
  }
  return pairs;
}

quadruped_sim::MoveEnvConfig envConfig(const ExperimentConfig& config) {
  quadruped_sim::MoveEnvConfig env;
  env.task = config.task;
  env.episode_steps = config.episode_steps;
  env.action_space = config.action_space;
  return env;
}

// One name per observation entry: block.source.kind.component.
std::vector<std::string> observationNames(const quadruped_sim::MoveEnv& env) {
  std::vector<std::string> names;
  for (const quadruped_sim::LayoutEntry& e : env.layout()) {
    names.push_back(e.block + "." + e.source + "." + quadruped_sim::toString(e.kind) + "." + std::to_string(e.component));
  }
  return names;
}

// The run of a policy file: its config from the file, checked against this model's layout, ranges
// and mirror.
LoadedRun loadPolicyFile(const std::string& path, std::optional<quadruped_sim::Task> task,
                         std::optional<int> episode_steps) {
  const PolicyFile file = readPolicyFile(path);
  auto fail = [&path](const std::string& what) {
    throw std::runtime_error("policy file '" + path + "' does not fit this model: " + what);
  };
  LoadedRun run;
  try {
    run.config.task = quadruped_sim::parseTask(file.task);
    run.config.agent.mpo.condition = parseCondition(file.condition);
    run.config.action_space = quadruped_sim::parseActionSpace(file.action_space.c_str());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (task) run.config.task = *task;
  if (episode_steps) run.config.episode_steps = *episode_steps;
  run.config.agent.mpo.observation_dim = file.observation_dim;
  run.config.agent.mpo.action_dim = file.action_dim;
  run.config.agent.mpo.policy_layers = file.policy_layers;
  run.config.agent.mpo.observation_normalization = !file.observation_shift.empty();
  run.config.agent.action_repeat = file.action_repeat;
  quadruped_sim::MoveEnv env(envConfig(run.config));
  run.mirror = quadruped_symmetry::deriveMoveMirror(env);
  if (file.observation_names != observationNames(env)) fail("its observation layout differs from the Move environment's");
  std::vector<std::string> actions;
  for (const quadruped_sim::ActuatorInfo& a : env.actuators()) actions.push_back(a.name);
  if (file.action_names != actions) fail("its actions differ from the Move environment's actuators");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    if (file.action_low[k] != env.actuators()[k].ctrl_min || file.action_high[k] != env.actuators()[k].ctrl_max) {
      fail("its control range of " + actions[k] + " differs from the model's");
    }
  }
  if (file.observation_mirror_permutation != run.mirror.observation.perm() ||
      file.observation_mirror_signs != run.mirror.observation.sign() ||
      file.action_mirror_permutation != run.mirror.action.perm() || file.action_mirror_signs != run.mirror.action.sign()) {
    fail("its mirror differs from the one the model's URDF gives");
  }
  if (file.symmetrised != (run.config.agent.mpo.condition == Condition::kEquivariant)) fail("symmetrised does not match its condition " + file.condition);
  run.policy = policyOf(file);
  run.environment_steps = file.environment_steps;
  run.gradient_steps = file.gradient_steps;
  return run;
}

}  // namespace

LoadedRun loadRun(const std::string& checkpoint_path, std::optional<quadruped_sim::Task> task,
                  std::optional<int> episode_steps) {
  if (!std::filesystem::exists(checkpoint_path)) {
    throw std::runtime_error("checkpoint '" + checkpoint_path + "' does not exist");
  }
  if (isPolicyFile(checkpoint_path)) return loadPolicyFile(checkpoint_path, task, episode_steps);
  // The config from the run's settings, then the checkpoint.
  std::string dir = std::filesystem::path(checkpoint_path).parent_path().string();
  if (dir.empty()) dir = ".";
  LoadedRun run;
  try {
    run.config = readRunSettings(dir);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (task) run.config.task = *task;
  if (episode_steps) run.config.episode_steps = *episode_steps;
  quadruped_sim::MoveEnv env(envConfig(run.config));
  run.mirror = quadruped_symmetry::deriveMoveMirror(env);
  // The settings the checkpoint was made with, whatever today's defaults are.
  run.config.agent = checkpointConfig(checkpoint_path, run.config.agent);
  run.agent = std::make_unique<Agent>(run.config.agent, MpoMirror{run.mirror.observation, run.mirror.action});
  run.agent->load(checkpoint_path);
  run.policy = run.agent->learner().policy();
  run.environment_steps = run.agent->environmentSteps();
  run.gradient_steps = run.agent->gradientSteps();
  return run;
}

PolicyFile policyFileOf(const LoadedRun& run) {
  quadruped_sim::MoveEnv env(envConfig(run.config));
  PolicyFile file;
  const MpoConfig& mpo = run.config.agent.mpo;
  file.observation_dim = mpo.observation_dim;
  file.action_dim = mpo.action_dim;
  file.policy_layers = mpo.policy_layers;
  file.init_stddev = mpo.init_stddev;
  file.min_stddev = mpo.min_stddev;
  file.symmetrised = mpo.condition == Condition::kEquivariant;
  file.parameters = run.policy.network().parameters();
  const ObservationNormalizer& normalizer = run.policy.observationNormalizer();
  if (!normalizer.isIdentity()) {
    file.observation_shift.assign(normalizer.shift().data(), normalizer.shift().data() + normalizer.shift().size());
    file.observation_scale.assign(normalizer.scale().data(), normalizer.scale().data() + normalizer.scale().size());
  }
  file.observation_names = observationNames(env);
  for (const quadruped_sim::ActuatorInfo& a : env.actuators()) {
    file.action_names.push_back(a.name);
    file.action_low.push_back(a.ctrl_min);
    file.action_high.push_back(a.ctrl_max);
  }
  file.action_space = quadruped_sim::toString(run.config.action_space);
  file.observation_mirror_permutation = run.mirror.observation.perm();
  file.observation_mirror_signs = run.mirror.observation.sign();
  file.action_mirror_permutation = run.mirror.action.perm();
  file.action_mirror_signs = run.mirror.action.sign();
  file.task = quadruped_sim::toString(run.config.task);
  file.condition = toString(mpo.condition);
  file.environment_steps = run.environment_steps;
  file.gradient_steps = run.gradient_steps;
  file.action_repeat = run.config.agent.action_repeat;
  return file;
}

PolicyEvaluation evaluatePolicy(const LoadedRun& run, const std::vector<std::uint64_t>& seeds) {
  quadruped_sim::MoveEnv env(envConfig(run.config));
  const MpoMirror mpo_mirror{run.mirror.observation, run.mirror.action};
  const GaussianPolicy<float>& policy = run.policy;
  const std::vector<HingePair> pairs = hingePairs(env.model(), run.mirror);
  const int upright = run.config.agent.upright_index;

  // Mean-policy episodes: returns and uprightness for the block, states for the mirror error,
  // torques for the indices.
  PolicyEvaluation result;
  EvaluationBlock block;
  std::vector<float> states;
  double instant_diff = 0, instant_norm = 0;
  std::vector<double> mean_abs_a(pairs.size(), 0.0), mean_abs_b(pairs.size(), 0.0);
  GaussianPolicy<float>::Workspace ws;
  std::vector<double> action(quadruped_sim::MoveEnv::kActionSize);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t seed : seeds) {
    quadruped_sim::TimeStep step = env.reset(seed);
    const double start_upright = upright >= 0 ? step.observation[upright] : nan;
    double episode_return = 0;
    for (int t = 0; !step.last; ++t) {
      const Eigen::VectorXf obs =
          Eigen::Map<const Eigen::VectorXd>(step.observation.data(), step.observation.size()).cast<float>();
      states.insert(states.end(), obs.data(), obs.data() + obs.size());
      // A new mean action every action_repeat steps, as the run trained and evaluated.
      if (t % run.config.agent.action_repeat == 0) {
        policy.forward(ws, obs);
        for (int k = 0; k < quadruped_sim::MoveEnv::kActionSize; ++k) action[k] = ws.mean(k, 0);
      }
      env.step(&step, action.data(), quadruped_sim::MoveEnv::kActionSize);
      episode_return += step.reward;
      // Torques of the step just taken, pair by pair.
      const mjtNum* tau = env.data()->qfrc_actuator;
      for (size_t p = 0; p < pairs.size(); ++p) {
        const double a = tau[pairs[p].dof_a], b = tau[pairs[p].dof_b];
        instant_diff += std::fabs(a - pairs[p].sign * b);
        instant_norm += 0.5 * (std::fabs(a) + std::fabs(b));
        mean_abs_a[p] += std::fabs(a);
        mean_abs_b[p] += std::fabs(b);
      }
      ++result.steps;
    }
    block.add(episode_return, start_upright, upright >= 0 ? step.observation[upright] : nan);
    result.returns.push_back(episode_return);
  }

  // The block's figures, the mirror error over the visited states, the two indices.
  StatisticsRow row;
  block.take(&row);
  result.mean_return = row.evaluation_mean_return;
  result.righting_rate = row.righting_rate;
  result.upright_return = row.upright_return;
  const int dim = run.config.agent.mpo.observation_dim;
  GaussianPolicy<float>::Workspace mirror_ws;
  const Eigen::Map<const Eigen::MatrixXf> visited(states.data(), dim, static_cast<Eigen::Index>(states.size() / dim));
  result.policy_mirror_error = policyMirrorError(policy, mirror_ws, mpo_mirror, visited);
  double robinson_diff = 0, robinson_norm = 0;
  for (size_t p = 0; p < pairs.size(); ++p) {
    robinson_diff += std::fabs(mean_abs_a[p] - mean_abs_b[p]) / static_cast<double>(result.steps);
    robinson_norm += 0.5 * (mean_abs_a[p] + mean_abs_b[p]) / static_cast<double>(result.steps);
    result.pairs.push_back(pairs[p].name);
  }
  result.torque_symmetry_instantaneous = instant_norm > 0 ? instant_diff / instant_norm : nan;
  result.torque_symmetry_robinson = robinson_norm > 0 ? robinson_diff / robinson_norm : nan;
  // The visited states' postures by torso_upright: 0 on the back, 1 on the side, 2 upright.
  result.stddev_back = result.stddev_side = result.stddev_upright = nan;
  result.beyond_clip_back = result.beyond_clip_side = result.beyond_clip_upright = nan;
  result.q_back = result.q_side = result.q_upright = nan;
  if (upright < 0 || states.empty()) return result;
  std::vector<int> postures(static_cast<size_t>(visited.cols()));
  std::int64_t counts[3] = {0, 0, 0};
  for (Eigen::Index c = 0; c < visited.cols(); ++c) {
    const float u = visited(upright, c);
    postures[c] = u < -0.5f ? 0 : u > 0.5f ? 2 : 1;
    ++counts[postures[c]];
  }
  result.states_back = counts[0];
  result.states_side = counts[1];
  result.states_upright = counts[2];
  auto perPosture = [&](const double* sums, double per_state, int k) {
    return counts[k] > 0 ? sums[k] / (per_state * static_cast<double>(counts[k])) : nan;
  };
  // The policy's mean stddev and its means beyond the clip, by posture (every run).
  GaussianPolicy<float>::Workspace mean_ws;
  policy.forward(mean_ws, visited);
  double stddev[3] = {0, 0, 0}, beyond[3] = {0, 0, 0};
  for (Eigen::Index c = 0; c < visited.cols(); ++c) {
    stddev[postures[c]] += mean_ws.stddev.col(c).cast<double>().sum();
    beyond[postures[c]] += static_cast<double>((mean_ws.mean.col(c).array().abs() > 1.0f).count());
  }
  const double action_dims = static_cast<double>(mean_ws.mean.rows());
  result.stddev_back = perPosture(stddev, action_dims, 0);
  result.stddev_side = perPosture(stddev, action_dims, 1);
  result.stddev_upright = perPosture(stddev, action_dims, 2);
  result.beyond_clip_back = perPosture(beyond, action_dims, 0);
  result.beyond_clip_side = perPosture(beyond, action_dims, 1);
  result.beyond_clip_upright = perPosture(beyond, action_dims, 2);
  // The critic's values Q(s, mu(s)) by posture (checkpoints only: a policy file has none).
  if (run.agent) {
    Critic<float>::Workspace critic_ws;
    // values(): a categorical critic's expected value, the scalar critic's own output.
    const Eigen::MatrixXf q = run.agent->learner().critic().values(critic_ws, visited, mean_ws.mean);
    double sums[3] = {0, 0, 0};
    for (Eigen::Index c = 0; c < visited.cols(); ++c) sums[postures[c]] += q(0, c);
    result.q_back = perPosture(sums, 1.0, 0);
    result.q_side = perPosture(sums, 1.0, 1);
    result.q_upright = perPosture(sums, 1.0, 2);
  }
  return result;
}

std::vector<std::uint64_t> evaluationSetSeeds(int episodes) {
  std::vector<std::uint64_t> seeds;
  for (int j = 0; j < episodes; ++j) seeds.push_back(Agent::evaluationSeed(j));
  return seeds;
}

}  // namespace quadruped_mpo
