// libFuzzer target: what reaches the sim from outside, as arbitrary bytes. Byte 0 picks the part
// (even: the sim node's ActionGate, odd: MoveEnv::step and setState); the rest is a sequence of
// operations with raw doubles (NaN, infinities, 1e308 and denormals included) and arbitrary sizes.
// A refusal (an exception or a gate verdict) is the right answer; a crash, a sanitizer report, a
// hang, an accepted bad action, a changed state after a refusal or a non-finite observation is a
// bug. Built as a fuzzer with -DQUADRUPED_FUZZ=ON (launch_scripts/scripts/fuzz.sh) and replayed
// over its corpus by test_fuzz_sim_inputs_corpus in the normal suite.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <vector>

#include "quadruped_fuzz/fuzz_input.h"

#include "quadruped_sim/action_gate.h"
#include "quadruped_sim/move_env.h"

namespace {

// An oracle failure: abort so that libFuzzer (and the corpus test) reports it with the input.
void require(bool ok, const char* what) { quadruped_fuzz::fuzzRequire(ok, "fuzz_sim_inputs", what); }

using Bytes = quadruped_fuzz::FuzzInput;

bool allFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// Publishes steps and checks actions in any order; the verdicts must follow the gate's rules.
void fuzzGate(Bytes& in) {
  const auto mode = (in.get<std::uint8_t>() & 1) ? quadruped_sim::SimMode::kPaced : quadruped_sim::SimMode::kLockstep;
  const int action_size = 1 + in.get<std::uint8_t>() % 16;
  quadruped_sim::ActionGate gate(mode, action_size);
  for (int op = 0; op < 64 && !in.empty(); ++op) {
    const std::uint8_t kind = in.get<std::uint8_t>() % 3;
    if (kind == 0) {
      const auto episode = in.get<std::uint64_t>();
      gate.published(episode, in.get<std::uint32_t>());
      continue;
    }
    // Mostly the right size, sometimes any size up to 40 (or a null pointer with a size).
    const std::uint8_t size_byte = in.get<std::uint8_t>();
    const int size = size_byte < 200 ? action_size : size_byte % 41;
    std::vector<double> action = in.doubles(size);
    const double* pointer = (size_byte == 255) ? nullptr : action.data();
    const auto episode = in.get<std::uint64_t>();
    const auto step = in.get<std::uint32_t>();
    const quadruped_sim::GateVerdict verdict =
        kind == 1 ? gate.check(episode, step, pointer, size) : gate.checkValues(pointer, size);
    if (verdict.accepted()) {
      require(size == action_size && pointer != nullptr && allFinite(action), "accepted actions are whole and finite");
      require(verdict.reason.empty(), "an accepted action has no reason");
      if (kind == 1 && mode == quadruped_sim::SimMode::kLockstep) {
        require(!gate.check(episode, step, pointer, size).accepted(), "lockstep refuses a second answer to a step");
      }
    } else {
      require(!verdict.reason.empty(), "a refusal says why");
    }
    const quadruped_sim::RefusalCounts& c = gate.counts();
    require(c.total == c.wrong_size + c.not_finite + c.stale + c.not_published, "refusal counts add up");
  }
}

// The environment is loaded once; each input starts its own episode.
quadruped_sim::MoveEnv& environment() {
  static quadruped_sim::MoveEnv env{quadruped_sim::MoveEnvConfig{}};
  return env;
}

// Whether two states are bit-identical; names the first difference on stderr when not.
bool sameState(const quadruped_sim::PhysicsState& a, const quadruped_sim::PhysicsState& b) {
  const std::vector<double>* fields[3][2] = {{&a.qpos, &b.qpos}, {&a.qvel, &b.qvel}, {&a.act, &b.act}};
  const char* names[3] = {"qpos", "qvel", "act"};
  for (int f = 0; f < 3; ++f) {
    const std::vector<double>& x = *fields[f][0];
    const std::vector<double>& y = *fields[f][1];
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
      const bool same = std::memcmp(&x[i], &y[i], sizeof(double)) == 0;
      if (!same) {
        std::fprintf(stderr, "fuzz_sim_inputs: %s[%zu] %.17g, was %.17g\n", names[f], i, x[i], y[i]);
        return false;
      }
    }
    if (x.size() != y.size()) return false;
  }
  if (a.time != b.time) std::fprintf(stderr, "fuzz_sim_inputs: time %.17g, was %.17g\n", a.time, b.time);
  return a.time == b.time;
}

// Checks what a step returned: finite observation, reward in [0, 1], consistent flags.
void checkTimeStep(const quadruped_sim::TimeStep& ts, const quadruped_sim::MoveEnv& env) {
  require(static_cast<int>(ts.observation.size()) == quadruped_sim::MoveEnv::kObservationSize, "observation size");
  require(allFinite(ts.observation), "observations are finite, even after a divergence");
  require(ts.reward >= 0.0 && ts.reward <= 1.0, "reward in [0, 1]");
  require(ts.last == !env.episodeRunning(), "last ends the episode");
  require(!ts.truncated || ts.last, "truncated only on a last step");
}

// Steps with raw actions (any size), and sometimes restores a state with fuzzed entries.
void fuzzEnv(Bytes& in) {
  quadruped_sim::MoveEnv& env = environment();
  checkTimeStep(env.reset(in.get<std::uint64_t>()), env);
  for (int op = 0; op < 24 && !in.empty() && env.episodeRunning(); ++op) {
    const std::uint8_t kind = in.get<std::uint8_t>();
    const quadruped_sim::PhysicsState before = env.state();
    if (kind % 4 == 3) {
      // setState: the current state with a few entries replaced by raw doubles.
      quadruped_sim::PhysicsState state = before;
      for (int k = in.get<std::uint8_t>() % 4; k > 0; --k) {
        const std::uint8_t field = in.get<std::uint8_t>();
        std::vector<double>& v = field % 3 == 0 ? state.qpos : field % 3 == 1 ? state.qvel : state.act;
        const double value = in.get<double>();
        if (!v.empty()) v[(field / 3) % v.size()] = value;
      }
      try {
        env.setState(state);
        checkTimeStep(env.observe(), env);
      } catch (const std::invalid_argument& e) {
        if (!sameState(env.state(), before)) std::fprintf(stderr, "fuzz_sim_inputs: refused: %s\n", e.what());
        require(sameState(env.state(), before), "a refused state changes nothing");
      }
      continue;
    }
    const int size = kind < 240 ? quadruped_sim::MoveEnv::kActionSize : kind % 16;
    const std::vector<double> action = in.doubles(size);
    try {
      checkTimeStep(env.step(action.data(), size), env);
    } catch (const std::invalid_argument&) {
      require(size != quadruped_sim::MoveEnv::kActionSize || !allFinite(action), "a refused action was bad");
      require(sameState(env.state(), before), "a refused action changes nothing");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  Bytes in(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    fuzzGate(in);
  } else {
    fuzzEnv(in);
  }
  return 0;
}
