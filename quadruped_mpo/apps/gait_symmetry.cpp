// How symmetric the gait of a trained policy is: loads a run's checkpoint (with the config of its
// saved command line), runs evaluation episodes with the mean policy and prints
//   - the policy mirror error E_t ||mu(M_s s_t) - M_a mu(s_t)|| over the visited states;
//   - two left/right symmetry indices of the joint torques (qfrc_actuator at the 16 hinges), over
//     the mirrored joint pairs (j, j') with mirror sign sigma (FL<->FR, BL<->BR, 4 joints each):
//       instantaneous  SI_t = sum_t sum_pairs |tau_j(t) - sigma tau_j'(t)|
//                             / sum_t sum_pairs (|tau_j(t)| + |tau_j'(t)|) / 2
//         0 when the legs mirror each other at every instant (pronk/bound-like), larger for a
//         gait whose sides alternate, even a perfectly symmetric walk half a cycle apart;
//       Robinson      SI_R = sum_pairs |A_j - A_j'| / sum_pairs (A_j + A_j') / 2,  A_j = mean_t |tau_j(t)|
//         phase-free: 0 when each joint works as hard as its mirror counterpart.
//     Both are in [0, 2]; 0 is perfectly symmetric.
//   rosrun quadruped_mpo gait_symmetry --run-dir DIR [--episodes N] [--seed S]
// Episode seeds are quadruped_sim::episodeSeed(S, i), S = 1000003 by default (not a training seed).
#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/experiment_arguments.h"
#include "quadruped_sim/seed_sequence.h"
#include "quadruped_symmetry/move_mirror.h"

namespace {

struct Pair {
  int dof_a, dof_b;  // qfrc indices of the joint and its counterpart
  int sign;
  std::string name;
};

// The mirrored hinge pairs of the model (self-mirrored joints left out: nothing to compare).
std::vector<Pair> hingePairs(const mjModel* model, const quadruped_symmetry::SagittalMirror& mirror) {
  std::vector<Pair> pairs;
  for (const auto& p : mirror.jointPairs()) {
    if (p.joint == p.counterpart) continue;
    const int a = mj_name2id(model, mjOBJ_JOINT, p.joint.c_str());
    const int b = mj_name2id(model, mjOBJ_JOINT, p.counterpart.c_str());
    if (a < 0 || b < 0) continue;  // a URDF joint the MJCF does not have
    pairs.push_back({model->jnt_dofadr[a], model->jnt_dofadr[b], p.sign, p.joint + "<->" + p.counterpart});
  }
  return pairs;
}

}  // namespace

int main(int argc, char** argv) {
  std::string run_dir;
  int episodes = 3;
  std::uint64_t seed = 1000003;
  // Arguments: --run-dir DIR, --episodes N, --seed S.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: gait_symmetry --run-dir DIR [--episodes N (3)] [--seed S (1000003)]\n";
      return 0;
    }
    if (i + 1 >= argc) {
      std::cerr << "gait_symmetry: '" << arg << "' needs a value or is unknown\n";
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--run-dir") run_dir = value;
    else if (arg == "--episodes") episodes = std::atoi(value.c_str());
    else if (arg == "--seed") seed = std::strtoull(value.c_str(), nullptr, 10);
    else {
      std::cerr << "gait_symmetry: unknown argument '" << arg << "'\n";
      return 2;
    }
  }
  if (run_dir.empty() || episodes < 1) {
    std::cerr << "gait_symmetry: needs --run-dir DIR and --episodes >= 1\n";
    return 2;
  }

  try {
    // The run's config from its saved command line, then its checkpoint.
    const quadruped_mpo::ExperimentArguments parsed =
        quadruped_mpo::parseExperimentArguments(quadruped_mpo::readRunArguments(run_dir));
    const quadruped_mpo::ExperimentConfig& config = parsed.config;
    Eigen::setNbThreads(1);
    quadruped_sim::MoveEnvConfig env_config;
    env_config.task = config.task;
    env_config.episode_steps = config.episode_steps;
    quadruped_sim::MoveEnv env(env_config);
    const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror(env);
    const quadruped_mpo::MpoMirror mpo_mirror{mirror.observation, mirror.action};
    quadruped_mpo::Agent agent(config.agent, mpo_mirror);
    agent.load(run_dir + "/" + quadruped_mpo::RunFiles::kCheckpoint);
    const quadruped_mpo::GaussianPolicy<float>& policy = agent.learner().policy();
    const std::vector<Pair> pairs = hingePairs(env.model(), mirror);

    // Mean-policy episodes: states for the mirror error, torques for the indices.
    std::vector<float> states;
    double instant_diff = 0, instant_norm = 0;
    std::vector<double> mean_abs_a(pairs.size(), 0.0), mean_abs_b(pairs.size(), 0.0);
    long long steps = 0;
    std::vector<double> returns;
    quadruped_mpo::GaussianPolicy<float>::Workspace ws;
    std::vector<double> action(quadruped_sim::MoveEnv::kActionSize);
    for (int e = 0; e < episodes; ++e) {
      quadruped_sim::TimeStep step = env.reset(quadruped_sim::episodeSeed(seed, static_cast<std::uint64_t>(e)));
      double episode_return = 0;
      while (!step.last) {
        const Eigen::VectorXf obs = Eigen::Map<const Eigen::VectorXd>(step.observation.data(), step.observation.size()).cast<float>();
        states.insert(states.end(), obs.data(), obs.data() + obs.size());
        policy.forward(ws, obs);
        for (int k = 0; k < quadruped_sim::MoveEnv::kActionSize; ++k) action[k] = ws.mean(k, 0);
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
        ++steps;
      }
      returns.push_back(episode_return);
    }
    double robinson_diff = 0, robinson_norm = 0;
    for (size_t p = 0; p < pairs.size(); ++p) {
      robinson_diff += std::fabs(mean_abs_a[p] - mean_abs_b[p]) / static_cast<double>(steps);
      robinson_norm += 0.5 * (mean_abs_a[p] + mean_abs_b[p]) / static_cast<double>(steps);
    }
    const int dim = config.agent.mpo.observation_dim;
    const float mirror_error = agent.learner().mirrorError(
        Eigen::Map<const Eigen::MatrixXf>(states.data(), dim, static_cast<Eigen::Index>(states.size() / dim)), mpo_mirror);

    std::printf("run: %s (%s, %s, batch %d, seed %llu), %lld gradient steps\n", run_dir.c_str(),
                quadruped_sim::toString(config.task), quadruped_mpo::toString(config.condition),
                config.agent.mpo.batch_size, static_cast<unsigned long long>(config.agent.mpo.seed),
                static_cast<long long>(agent.gradientSteps()));
    std::printf("episodes: %d x %d steps, returns:", episodes, config.episode_steps);
    for (double r : returns) std::printf(" %.1f", r);
    std::printf("\npolicy_mirror_error: %.6f\n", mirror_error);
    std::printf("torque_symmetry_index_instantaneous: %.4f\n", instant_norm > 0 ? instant_diff / instant_norm : NAN);
    std::printf("torque_symmetry_index_robinson: %.4f\n", robinson_norm > 0 ? robinson_diff / robinson_norm : NAN);
    std::printf("pairs: %zu (", pairs.size());
    for (size_t p = 0; p < pairs.size(); ++p) std::printf("%s%s", p ? ", " : "", pairs[p].name.c_str());
    std::printf(")\n");
  } catch (const std::exception& e) {
    std::cerr << "gait_symmetry: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
