// Speed of the in-process training loop, the figures a study's budget is sized from:
//   bench_agent_loop [--policy-layers 64,64] [--critic-layers 128,128] [--updates N] [--env-steps N]
//                    [--threads 1]
// For batch 256 and 512, normal and augmented: gradient steps per second of Agent::learnerStep()
// alone (a filled replay), and environment steps per second of the lockstep loop with learning
// (MoveEnv walk + Agent::observe at the default ratio, learner_steps_per_env_step). Rates over
// wall time and over this thread's CPU time (steadier when other processes share the cores), with
// the load average before and after (the machine may be shared). One learner thread by default (as
// run_study runs); --threads 2 is the main job's question (is train.launch threads:=2 faster?).
#include <Eigen/Core>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_mpo/experiment/experiment.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_sim/seed_sequence.h"

namespace {

using quadruped_mpo::Agent;
using quadruped_mpo::AgentConfig;
using quadruped_sim::MoveEnv;

double cpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// Runs `steps` environment steps through the agent (resetting as episodes end).
void drive(Agent& agent, MoveEnv& env, std::int64_t steps, quadruped_sim::TimeStep& step, std::uint64_t& episode) {
  std::vector<double> action(MoveEnv::kActionSize);
  const Eigen::VectorXf* next = nullptr;
  auto first = [&]() {
    step = env.reset(quadruped_sim::episodeSeed(1, episode++));
    next = &agent.observe(step.observation.data(), MoveEnv::kObservationSize, quadruped_mpo::toStepInfo(step));
  };
  if (!env.episodeRunning()) first();
  for (std::int64_t i = 0; i < steps; ++i) {
    if (step.last) first();
    for (int k = 0; k < MoveEnv::kActionSize; ++k) action[k] = (*next)(k);
    env.step(&step, action.data(), MoveEnv::kActionSize);
    next = &agent.observe(step.observation.data(), MoveEnv::kObservationSize, quadruped_mpo::toStepInfo(step));
  }
}

}  // namespace

int main(int argc, char** argv) {
  // The default preset's sizes unless asked for others.
  std::vector<int> policy_layers = quadruped_mpo::MpoConfig().policy_layers;
  std::vector<int> critic_layers = quadruped_mpo::MpoConfig().critic_layers;
  int updates = 100;
  std::uint64_t env_steps = 4000;
  int threads = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf("usage: bench_agent_loop [options]   (the learner alone, and the lockstep loop with learning)\n"
                  "  --policy-layers A,B,...   policy hidden sizes (%s)\n"
                  "  --critic-layers A,B,...   critic hidden sizes (%s)\n"
                  "  --updates N               timed learner updates per row (%d)\n"
                  "  --env-steps N             timed environment steps of the loop per row (%llu)\n"
                  "  --threads T               learner threads (%d)\n"
                  "  --help                    this text\n",
                  quadruped_mpo::fieldText(policy_layers).c_str(), quadruped_mpo::fieldText(critic_layers).c_str(),
                  updates, static_cast<unsigned long long>(env_steps), threads);
      return 0;
    }
  }
  // Each value parsed whole (parseField: "12x" or "1.5" for a count is refused by its flag), and
  // every count at least 1, before anything is measured.
  try {
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string arg = argv[i], value = argv[i + 1];
      if (arg == "--policy-layers") quadruped_mpo::parseField(arg, value, &policy_layers);
      else if (arg == "--critic-layers") quadruped_mpo::parseField(arg, value, &critic_layers);
      else if (arg == "--updates") quadruped_mpo::parseField(arg, value, &updates);
      else if (arg == "--env-steps") quadruped_mpo::parseField(arg, value, &env_steps);
      else if (arg == "--threads") quadruped_mpo::parseField(arg, value, &threads);
      else throw std::invalid_argument("unknown argument " + arg);
    }
    if (argc % 2 == 0) throw std::invalid_argument(std::string(argv[argc - 1]) + " has no value");
    if (updates < 1) throw std::invalid_argument("--updates must be >= 1, got " + std::to_string(updates));
    if (env_steps < 1) throw std::invalid_argument("--env-steps must be >= 1, got 0");
    if (threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(threads));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_agent_loop: %s\n", e.what());
    return 2;
  }
  Eigen::setNbThreads(threads);
  std::printf("command:");
  for (int i = 0; i < argc; ++i) std::printf(" %s", argv[i]);
  std::printf("\nload average before: %s\n", loadAverage().c_str());
  std::printf("%-6s %-10s | %-28s | %-28s\n", "batch", "condition", "learner alone: grad steps/s", "loop with learning: env steps/s");
  std::printf("%-6s %-10s | %13s %14s | %13s %14s\n", "", "", "wall", "cpu", "wall", "cpu");

  quadruped_sim::MoveEnvConfig env_config;
  for (int batch : {256, 512}) {
    for (bool augmented : {false, true}) {
      MoveEnv env(env_config);
      AgentConfig config;
      config.mpo.policy_layers = policy_layers;
      config.mpo.critic_layers = critic_layers;
      config.mpo.batch_size = batch;
      config.mpo.condition = augmented ? quadruped_mpo::Condition::kAugmented : quadruped_mpo::Condition::kNormal;
      config.mpo.seed = 1;
      config.evaluation_interval = 0;
      config.schedule = quadruped_mpo::LearnerSchedule::kFreeRunning;
      Agent filler(config, quadruped_mpo::moveMirror(env));
      // Fill the replay past min_replay_size without learning (free-running: observe only inserts).
      quadruped_sim::TimeStep step;
      std::uint64_t episode = 0;
      drive(filler, env, 2000, step, episode);

      // The learner alone.
      double wall = wallSeconds(), cpu = cpuSeconds();
      for (int u = 0; u < updates; ++u) filler.learnerStep();
      const double learner_wall = updates / (wallSeconds() - wall), learner_cpu = updates / (cpuSeconds() - cpu);

      // The lockstep loop with learning, from a ready replay: a fresh agent in lockstep, filled first.
      config.schedule = quadruped_mpo::LearnerSchedule::kLockstep;
      MoveEnv env2(env_config);
      Agent agent(config, quadruped_mpo::moveMirror(env2));
      episode = 0;
      drive(agent, env2, config.mpo.min_replay_size, step, episode);
      wall = wallSeconds();
      cpu = cpuSeconds();
      const std::int64_t before = agent.gradientSteps();
      drive(agent, env2, static_cast<std::int64_t>(env_steps), step, episode);
      const double loop_wall = env_steps / (wallSeconds() - wall), loop_cpu = env_steps / (cpuSeconds() - cpu);
      std::printf("%-6d %-10s | %13.1f %14.1f | %13.1f %14.1f   (%lld updates in the loop)\n", batch,
                  augmented ? "augmented" : "normal", learner_wall, learner_cpu, loop_wall, loop_cpu,
                  static_cast<long long>(agent.gradientSteps() - before));
      std::fflush(stdout);
    }
  }
  std::printf("load average after: %s\n", loadAverage().c_str());
  return 0;
}
