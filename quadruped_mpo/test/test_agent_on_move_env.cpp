// The agent on the real Move environment where the two meet: the observation index its righting
// statistics read, and what it receives from an episode whose simulation diverged.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/experiment/experiment.h"
#include "quadruped_sim/move_env.h"

namespace quadruped_mpo {
namespace {

AgentConfig smallConfig() {
  AgentConfig config;
  config.mpo.policy_layers = {16};
  config.mpo.critic_layers = {16};
  config.mpo.num_samples = 4;
  config.mpo.batch_size = 8;
  config.mpo.min_replay_size = 10;
  config.mpo.replay_size = 1000;
  config.evaluation_interval = 0;
  return config;
}

TEST(AgentOnMoveEnv, TheUprightIndexIsTheLayoutsTorsoUpright) {
  const quadruped_sim::MoveEnv env(quadruped_sim::MoveEnvConfig{});
  const int index = AgentConfig().upright_index;
  ASSERT_GE(index, 0);
  ASSERT_LT(index, static_cast<int>(env.layout().size()));
  EXPECT_EQ(env.layout()[index].block, "torso_upright");
  EXPECT_EQ(AgentConfig().mpo.observation_dim, quadruped_sim::MoveEnv::kObservationSize);
}

TEST(AgentOnMoveEnv, ADivergedEpisodeGivesFiniteTransitionsAndEndsOnARewardOfZero) {
  quadruped_sim::MoveEnv env(quadruped_sim::MoveEnvConfig{});
  Agent agent(smallConfig(), moveMirror(env));
  quadruped_sim::TimeStep step = env.reset(1);
  const Eigen::VectorXf* action = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()),
                                                 toStepInfo(step));
  // A few healthy steps, then the torso flung at 1e7 m/s: the solver blows up within steps.
  std::vector<double> a(quadruped_sim::MoveEnv::kActionSize);
  int steps = 0;
  std::vector<double> last_finite;
  while (!step.last && steps < 50) {
    if (steps == 3) {
      quadruped_sim::PhysicsState s = env.state();
      s.qvel[0] = 1e7;
      env.setState(s);
    }
    for (int i = 0; i < quadruped_sim::MoveEnv::kActionSize; ++i) a[i] = (*action)(i);
    last_finite = step.observation;
    env.step(&step, a.data(), quadruped_sim::MoveEnv::kActionSize);
    action = &agent.observe(step.observation.data(), static_cast<int>(step.observation.size()), toStepInfo(step));
    ++steps;
  }
  ASSERT_TRUE(step.last) << "did not diverge";
  ASSERT_EQ(step.end_reason, quadruped_sim::EndReason::kDiverged);
  // The agent took the episode as ended and stored every step, each transition finite with its
  // reward in [0, 1] (n-step sums of rewards in [0, 1]: at most n).
  EXPECT_TRUE(agent.betweenEpisodes());
  ASSERT_EQ(agent.replaySize(), steps);
  for (std::int64_t i = 0; i < agent.replaySize(); ++i) {
    const Transition t = agent.replay().at(i);
    EXPECT_TRUE(t.observation.allFinite() && t.next_observation.allFinite() && t.action.allFinite()) << i;
    EXPECT_TRUE(t.reward >= 0.0f && t.reward <= agent.config().mpo.n_step) << i << ": " << t.reward;
    EXPECT_TRUE(t.discount > 0.0f && t.discount <= 1.0f) << i;  // no termination: the task has none
  }
  // The diverged step itself earned 0 and stands on the last finite observation.
  const Transition last = agent.replay().at(agent.replaySize() - 1);
  EXPECT_EQ(last.reward, 0.0f);
  for (int k = 0; k < quadruped_sim::MoveEnv::kObservationSize; ++k) {
    EXPECT_EQ(last.next_observation(k), static_cast<float>(last_finite[k])) << k;
  }
  // The episode's row has a finite return.
  StatisticsRow row;
  ASSERT_TRUE(agent.popRow(&row));
  EXPECT_TRUE(std::isfinite(row.episode_return));
  EXPECT_EQ(row.episode_steps, steps);
}

}  // namespace
}  // namespace quadruped_mpo
