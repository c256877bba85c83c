// Env steps per second of quadruped_move_env against a raw loop of 4 x mj_step on the same model,
// the same start states and the same controls; the goal is >= 90 % of raw MuJoCo's speed.
//   bench_move_env [--steps N] [--rounds R] [--task walk|run] [--seed S]
// Prints the figures with the command line and the load average (the machine may be shared), as
// rates over wall time and over this thread's CPU time (steadier when other processes compete), and
// the median over rounds of the per-round ratio (both loops of a round see similar conditions).
#include <mujoco/mujoco.h>
#include <time.h>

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
  int steps = 3000;
  int rounds = 15;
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

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double threadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Steps per second of a timed loop, over wall and over CPU time.
struct Rate {
  double wall = 0.0;
  double cpu = 0.0;
};

class Stopwatch {
 public:
  Stopwatch() : wall_(Clock::now()), cpu_(threadCpuSeconds()) {}
  Rate rate(int steps) const {
    return Rate{steps / std::chrono::duration<double>(Clock::now() - wall_).count(), steps / (threadCpuSeconds() - cpu_)};
  }

 private:
  Clock::time_point wall_;
  double cpu_;
};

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
Rate runEnv(MoveEnv* env, const std::vector<double>& actions, int steps, uint64_t seed, double* reward_sum) {
  TimeStep t = env->reset(seed);
  double sum = 0.0;
  const Stopwatch watch;
  for (int s = 0; s < steps; ++s) {
    env->step(&t, actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize, MoveEnv::kActionSize);
    sum += t.reward;
    if (t.last) t = env->reset(++seed);
  }
  const Rate rate = watch.rate(steps);
  *reward_sum = sum;
  return rate;
}

// The same through the convenience API that returns a fresh TimeStep each step.
Rate runEnvByValue(MoveEnv* env, const std::vector<double>& actions, int steps, uint64_t seed) {
  env->reset(seed);
  std::vector<double> action(MoveEnv::kActionSize);
  const Stopwatch watch;
  for (int s = 0; s < steps; ++s) {
    std::copy_n(actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize, MoveEnv::kActionSize, action.begin());
    if (env->step(action).last) env->reset(++seed);
  }
  return watch.rate(steps);
}

// Raw MuJoCo: the env's start states (found untimed), then ctrl and 4 x mj_step per control step.
Rate runRaw(const mjModel* m, mjData* d, const std::vector<PhysicsState>& starts, const std::vector<double>& actions,
              int steps, int episode_steps, int substeps) {
  const auto start_episode = [&](size_t e) {
    mj_resetData(m, d);
    std::copy(starts[e].qpos.begin(), starts[e].qpos.end(), d->qpos);
  };
  size_t episode = 0;
  start_episode(episode);
  const Stopwatch watch;
  for (int s = 0; s < steps; ++s) {
    std::memcpy(d->ctrl, actions.data() + static_cast<size_t>(s) * MoveEnv::kActionSize,
                sizeof(double) * MoveEnv::kActionSize);
    for (int k = 0; k < substeps; ++k) mj_step(m, d);
    if ((s + 1) % episode_steps == 0) start_episode(++episode);
  }
  return watch.rate(steps);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      const Options d;
      std::printf("usage: bench_move_env [options]   (physics steps per second: MoveEnv against raw mj_step)\n"
                  "  --steps N    environment steps per round (%d)\n"
                  "  --rounds N   rounds, min/median/max over them (%d)\n"
                  "  --task T     walk|run (%s)\n"
                  "  --seed S     seed of the actions and start states (%llu)\n"
                  "  --help       this text\n",
                  d.steps, d.rounds, d.task.c_str(), static_cast<unsigned long long>(d.seed));
      return 0;
    }
  }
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
    Rate best_env, best_raw, best_value;
    double reward_sum = 0.0;
    std::vector<double> wall_ratios, cpu_ratios;
    const auto keepBest = [](Rate* best, const Rate& r) {
      best->wall = std::max(best->wall, r.wall);
      best->cpu = std::max(best->cpu, r.cpu);
    };
    for (int r = 0; r < o.rounds; ++r) {
      const Rate raw = runRaw(m, d, starts, actions, o.steps, config.episode_steps, config.physics_steps_per_control);
      const Rate lib = runEnv(&env, actions, o.steps, o.seed, &reward_sum);
      const Rate by_value = runEnvByValue(&env, actions, o.steps, o.seed);
      std::printf("round %d (wall | cpu steps/s): raw %.0f | %.0f, env %.0f | %.0f (ratio %.3f | %.3f), "
                  "env by value %.0f | %.0f\n",
                  r + 1, raw.wall, raw.cpu, lib.wall, lib.cpu, lib.wall / raw.wall, lib.cpu / raw.cpu, by_value.wall,
                  by_value.cpu);
      wall_ratios.push_back(lib.wall / raw.wall);
      cpu_ratios.push_back(lib.cpu / raw.cpu);
      keepBest(&best_raw, raw);
      keepBest(&best_env, lib);
      keepBest(&best_value, by_value);
    }
    std::printf("load average after: %s\n", loadAverage().c_str());
    std::printf("best over wall time: raw 4 x mj_step %.0f steps/s, env.step(TimeStep*) %.0f steps/s, "
                "env.step(vector) %.0f steps/s; ratio env/raw %.3f\n",
                best_raw.wall, best_env.wall, best_value.wall, best_env.wall / best_raw.wall);
    std::printf("best over CPU time:  raw 4 x mj_step %.0f steps/s (%.1f us/step), env.step(TimeStep*) %.0f steps/s "
                "(%.1f us/step), env.step(vector) %.0f steps/s; ratio env/raw %.3f (goal >= 0.90)\n",
                best_raw.cpu, 1e6 / best_raw.cpu, best_env.cpu, 1e6 / best_env.cpu, best_value.cpu,
                best_env.cpu / best_raw.cpu);
    std::printf("median over %d rounds of the ratio env/raw: %.3f over wall time, %.3f over CPU time\n", o.rounds,
                median(wall_ratios), median(cpu_ratios));
    std::printf("mean reward per step (random actions): %.3f\n", reward_sum / o.steps);
    mj_deleteData(d);
    mj_deleteModel(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_move_env: %s\n", e.what());
    return 1;
  }
  return 0;
}
