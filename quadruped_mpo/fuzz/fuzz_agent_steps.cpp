// libFuzzer target: what the learner takes from the sims, as arbitrary bytes: environment steps
// (raw doubles of any size, rewards, discounts and flags in any combination) into Agent::observe,
// and transitions (raw floats) straight into NStepAdder and ReplayBuffer::add. A refusal (an
// exception) is the right answer to a bad step, and must change nothing; a crash, a sanitizer
// report (float overflow in a double-to-float conversion included), a hang or a non-finite value
// in the replay is a bug. Built with -DQUADRUPED_FUZZ=ON (launch_scripts/scripts/fuzz.sh) and
// replayed over its corpus by test_fuzz_agent_steps_corpus in the normal suite.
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

#include "fuzz_setup.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/core/n_step_adder.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace fz = quadruped_mpo::fuzz;

namespace {

// An oracle failure: abort so that libFuzzer (and the corpus test) reports it with the input.
void require(bool ok, const char* what) { quadruped_fuzz::fuzzRequire(ok, "fuzz_agent_steps", what); }

using Bytes = quadruped_fuzz::FuzzInput;

// Mostly well-formed values (so that episodes run), sometimes raw bit patterns (NaN, inf, 1e308).
double value(Bytes& in) {
  const std::uint8_t kind = in.get<std::uint8_t>();
  if (kind < 192) return (static_cast<double>(kind) - 96.0) / 32.0;
  return in.get<double>();
}

// Every stored transition is finite with a discount in [0, 1].
void checkReplay(const quadruped_mpo::ReplayBuffer& replay) {
  for (std::int64_t i = 0; i < replay.size(); ++i) {
    const quadruped_mpo::Transition t = replay.at(i);
    require(t.observation.allFinite() && t.action.allFinite() && t.next_observation.allFinite() &&
                std::isfinite(t.reward) && t.discount >= 0.0f && t.discount <= 1.0f,
            "the replay holds only finite transitions");
  }
}

// Steps into an agent: a refused step must leave its counters as they were.
void fuzzAgent(Bytes& in) {
  quadruped_mpo::Agent agent(fz::fuzzAgentConfig());
  const int dim = fz::fuzzAgentConfig().mpo.observation_dim;
  for (int op = 0; op < 48 && !in.empty(); ++op) {
    const std::uint8_t flags = in.get<std::uint8_t>();
    const int size = (flags & 0x80) ? in.get<std::uint8_t>() % 9 : dim;
    std::vector<double> observation(static_cast<std::size_t>(size));
    for (double& x : observation) x = value(in);
    quadruped_mpo::StepInfo info;
    info.first = flags & 1;
    info.last = flags & 2;
    info.truncated = flags & 4;
    info.reward = value(in);
    info.discount = (flags & 8) ? value(in) : ((flags & 16) ? 0.0 : 1.0);
    const std::int64_t steps = agent.environmentSteps() + agent.evaluationSteps(), episodes = agent.episodes();
    try {
      const Eigen::VectorXf& action = agent.observe(observation.data(), size, info);
      require(action.size() == fz::fuzzAgentConfig().mpo.action_dim, "the action has action_dim entries");
    } catch (const std::invalid_argument&) {
      require(agent.environmentSteps() + agent.evaluationSteps() == steps && agent.episodes() == episodes,
              "a refused step changes no counter");
    } catch (const std::logic_error&) {
      // A non-first step outside an episode.
    }
  }
}

// Transitions straight into the adder and the replay, as the agent's own path would give them.
void fuzzReplay(Bytes& in) {
  const quadruped_mpo::AgentConfig config = fz::fuzzAgentConfig();
  const int obs = config.mpo.observation_dim, act = config.mpo.action_dim;
  quadruped_mpo::ReplayBuffer replay(obs, act, fz::fuzzReplayConfig());
  quadruped_mpo::NStepAdder adder(&replay, quadruped_mpo::NStepConfig{config.mpo.n_step, config.mpo.discount});
  auto vector = [&in](int n) {
    Eigen::VectorXf v(n);
    for (int i = 0; i < n; ++i) v[i] = static_cast<float>(in.get<std::int16_t>()) / 256.0f;
    return v;
  };
  for (int op = 0; op < 48 && !in.empty(); ++op) {
    const std::uint8_t kind = in.get<std::uint8_t>();
    try {
      if (kind % 4 == 0) {
        Eigen::VectorXf s = vector(obs);
        if (kind & 0x80) s[kind % obs] = in.get<float>();  // a raw float: NaN, inf, denormal
        adder.observeFirst(s);
      } else if (kind % 4 == 1) {
        Eigen::VectorXf s = vector(kind & 0x80 ? 1 + kind % 7 : obs);
        replay.add(s, vector(act), in.get<float>(), in.get<float>(), s);
      } else {
        const Eigen::VectorXf a = vector(act);
        const double reward = value(in), discount = (kind & 0x40) ? value(in) : 1.0;
        adder.add(a, reward, discount, vector(obs), kind & 0x10, kind & 0x20);
      }
    } catch (const std::invalid_argument&) {
    } catch (const std::logic_error&) {
    }
  }
  adder.truncateEpisode();
  checkReplay(replay);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  Bytes in(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    fuzzAgent(in);
  } else {
    fuzzReplay(in);
  }
  return 0;
}
