// Env steps per second of quadruped_move_env against a raw loop of 4 x mj_step on the same model,
// the same start states and the same controls; the goal is >= 90 % of raw MuJoCo's speed.
//   bench_move_env [--steps N] [--rounds R] [--task walk|run] [--seed S]
// Prints the figures with the command line and the load average (the machine may be shared).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_sim/move_env.h"

namespace {

using quadruped_sim::MoveEnv;
using quadruped_sim::MoveEnvConfig;
using quadruped_sim::PhysicsState;
using quadruped_sim::TimeStep;
using Clock = std::chrono::steady_clock;

struct Options {
  int steps = 10000;
  int rounds = 3;
  std::string task = "walk";
  uint64_t seed = 1;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--steps") o.steps = std::stoi(value);
    else if (arg == "--rounds") o.rounds = std::stoi(value);
    else if (arg == "--task") o.task = value;
    else if (arg == "--seed") o.seed = std::stoull(value);
    else throw std::invalid_argument("unknown option " + arg);
  }
  if (o.steps < 1 || o.rounds < 1) throw std::invalid_argument("--steps and --rounds must be >= 1");
  return o;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double seconds(Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); }

// The controls of the whole run, uniform in the control ranges (drawn before timing).
std::vector<double> drawActions(const MoveEnv& env, int steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> actions(static_cast<size_t>(steps) * MoveEnv::kActionSize);
  for (int s = 0; s < steps; ++s) {
    for (int i = 0; i < MoveEnv::kActionSize; ++i) {
      const auto& a = env.actuators()[i];
      actions[static_cast<size_t>(s) * MoveEnv::kActionSize + i] =
          std::uniform_real_distribution<double>(a.ctrl_min, a.ctrl_max)(rng);
    }
  }
  return actions;
}

// The library: step into a reused TimeStep, reset at each episode's end.
double runEnv(MoveEnv* env, const std::vector<double>& actions, int steps, uint64_t seed, double* reward_sum) {
  TimeStep t = env->reset(seed);
  double sum = 0.0;
  const Clock::time_point start = Clock::now();
  for (int s = 0; s < steps; ++s) {
    env->step(&t, actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize, MoveEnv::kActionSize);
    sum += t.reward;
    if (t.last) t = env->reset(++seed);
  }
  const double elapsed = seconds(start);
  *reward_sum = sum;
  return steps / elapsed;
}

// The same through the convenience API that returns a fresh TimeStep each step.
double runEnvByValue(MoveEnv* env, const std::vector<double>& actions, int steps, uint64_t seed) {
  env->reset(seed);
  std::vector<double> action(MoveEnv::kActionSize);
  const Clock::time_point start = Clock::now();
  for (int s = 0; s < steps; ++s) {
    std::copy_n(actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize, MoveEnv::kActionSize, action.begin());
    if (env->step(action).last) env->reset(++seed);
  }
  return steps / seconds(start);
}

// Raw MuJoCo: the env's start states (found untimed), then ctrl and 4 x mj_step per control step.
double runRaw(const mjModel* m, mjData* d, const std::vector<PhysicsState>& starts, const std::vector<double>& actions,
              int steps, int episode_steps, int substeps) {
  const auto start_episode = [&](size_t e) {
    mj_resetData(m, d);
    std::copy(starts[e].qpos.begin(), starts[e].qpos.end(), d->qpos);
  };
  size_t episode = 0;
  start_episode(episode);
  const Clock::time_point start = Clock::now();
  for (int s = 0; s < steps; ++s) {
    std::memcpy(d->ctrl, actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize,
                sizeof(double) * MoveEnv::kActionSize);
    for (int k = 0; k < substeps; ++k) mj_step(m, d);
    if ((s + 1) % episode_steps == 0) start_episode(++episode);
  }
  return steps / seconds(start);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    MoveEnvConfig config;
    config.task = quadruped_sim::parseTask(o.task);
    MoveEnv env(config);
    const std::vector<double> actions = drawActions(env, o.steps, o.seed + 1000);

    // Start states of the episodes the env will play, for the raw loop.
    std::vector<PhysicsState> starts;
    {
      MoveEnv probe(config);
      for (int e = 0; e <= o.steps / config.episode_steps; ++e) {
        probe.reset(o.seed + e);
        starts.push_back(probe.state());
      }
    }
    char error[1000] = "";
    mjModel* m = mj_loadXML(env.config().model_path.c_str(), nullptr, error, sizeof(error));
    if (m == nullptr) throw std::runtime_error(env.config().model_path + ": " + error);
    mjData* d = mj_makeData(m);

    std::string command;
    for (int i = 0; i < argc; ++i) command += std::string(i ? " " : "") + argv[i];
    std::printf("command: %s\nmodel: %s\ntask: %s, %d control steps x %d physics steps per round, %d rounds\n",
                command.c_str(), env.config().model_path.c_str(), o.task.c_str(), o.steps,
                config.physics_steps_per_control, o.rounds);
    std::printf("load average before: %s\n", loadAverage().c_str());

    // Alternate the loops so that a busy moment of the machine hits both; keep each one's best round.
    double best_env = 0.0, best_raw = 0.0, best_value = 0.0, reward_sum = 0.0;
    for (int r = 0; r < o.rounds; ++r) {
      const double raw = runRaw(m, d, starts, actions, o.steps, config.episode_steps, config.physics_steps_per_control);
      const double lib = runEnv(&env, actions, o.steps, o.seed, &reward_sum);
      const double by_value = runEnvByValue(&env, actions, o.steps, o.seed);
      std::printf("round %d: raw %.0f steps/s, env %.0f steps/s (ratio %.3f), env by value %.0f steps/s\n", r + 1, raw,
                  lib, lib / raw, by_value);
      best_raw = std::max(best_raw, raw);
      best_env = std::max(best_env, lib);
      best_value = std::max(best_value, by_value);
    }
    std::printf("load average after: %s\n", loadAverage().c_str());
    std::printf("best: raw 4 x mj_step %.0f steps/s (%.1f us/step), env.step(TimeStep*) %.0f steps/s (%.1f us/step), "
                "env.step(vector) %.0f steps/s\n",
                best_raw, 1e6 / best_raw, best_env, 1e6 / best_env, best_value);
    std::printf("ratio env/raw: %.3f (goal >= 0.90); mean reward per step %.3f\n", best_env / best_raw,
                reward_sum / o.steps);
    mj_deleteData(d);
    mj_deleteModel(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_move_env: %s\n", e.what());
    return 1;
  }
  return 0;
}
