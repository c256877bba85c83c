// Plays a trained policy on the sim: the mean policy of any run's checkpoint (train_move, the
// learner node, train_from_bag; its config from settings.yaml beside it), episode after episode
// from the fixed evaluation set's start states, each episode's return on screen. Writes nothing:
// the run's files are only read, the agent neither stores nor learns.
//   roslaunch quadruped_launch play.launch checkpoint:=DIR/checkpoint.bin [rviz:=true episodes:=N]
// Parameters: PlayerConfig's table below; --help lists them with their defaults.
#include <quadruped_msgs/EnvStep.h>
#include <ros/ros.h>

#include <Eigen/Core>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadruped_common/node_main.h"
#include "quadruped_common/param_reader.h"
#include "quadruped_mpo/experiment/policy_evaluation.h"
#include "graph_waits.h"
#include "sim_channel.h"

namespace {

constexpr const char* kNode = "policy_player";

// Every private parameter of the player, with its default (forEachPlayerParam says what each means).
struct PlayerConfig {
  std::string checkpoint;
  std::string task;
  int episodes = 0;
  std::string sim_namespace;
};

// The table: each parameter's name, meaning and own check, in --help's order.
template <typename Config, typename Visitor>
void forEachPlayerParam(Config& c, Visitor&& visit) {
  using quadruped_common::ParamCheck;
  using quadruped_common::ParamInfo;
  visit(ParamInfo{"checkpoint",
                  "required: a run's checkpoint.bin (its settings.yaml beside it gives the config), or a policy\n"
                  "      file (export_policy)",
                  ParamCheck::kNotEmpty},
        c.checkpoint);
  visit(ParamInfo{"task", "walk | run; '' takes the run's (a learner node's run does not record its sim's)"}, c.task);
  visit(ParamInfo{"episodes", "episodes to play, then exit (0: until stopped)", ParamCheck::kNonNegative}, c.episodes);
  visit(ParamInfo{"sim_namespace", "the sim's namespace ('': this one)"}, c.sim_namespace);
}

// --help: what the player does, then the table with the defaults.
std::string playerHelp() {
  quadruped_common::NodeHelp help(
      "quadruped_mpo", kNode,
      "The mean policy of a run's checkpoint on the sim (sim_node), one episode after another from\n"
      "the fixed evaluation set; each episode's return is logged; nothing is written.");
  const PlayerConfig defaults;
  forEachPlayerParam(defaults, help);
  return help.text();
}

class PolicyPlayer {
 public:
  PolicyPlayer(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    // Parameters, each logged, a wrong type refused by name.
    quadruped_common::ParamReader reader(pnh, kNode);
    PlayerConfig config;
    forEachPlayerParam(config, reader);
    reader.warnUnknown();
    reader.logSummary();
    forEachPlayerParam(config, quadruped_common::ParamChecker());
    episodes_ = config.episodes;
    std::optional<quadruped_sim::Task> run_task;
    if (!config.task.empty()) run_task = quadruped_sim::parseTask(config.task);

    // The run's agent, read only.
    run_ = quadruped_mpo::loadRun(config.checkpoint, run_task);
    ROS_INFO("%s: %s (%s, %s, %lld env steps of training): the mean policy, from the evaluation set's starts", kNode,
             config.checkpoint.c_str(), quadruped_sim::toString(run_.config.task), quadruped_mpo::toString(run_.config.agent.mpo.condition),
             static_cast<long long>(run_.environment_steps));
    sims_.push_back(std::make_unique<quadruped_mpo_node::SimChannel>(
        nh, config.sim_namespace, [this](const quadruped_msgs::EnvStep& msg) { onStep(msg); }));
    // The sim's reset service, a step on its topic and its subscription to our actions (a lockstep
    // sim waits forever for a first answer lost before it connected), then a check of the
    // handshake twice a second (a lost answer is sent again, then the episode given up).
    quadruped_mpo_node::waitForSims(sims_, 1, stop_);
    check_timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
      if (!sim().active() || !sim().checkAnswer(2.0)) startEpisode();
    });
    startEpisode();
  }

 private:
  void startEpisode() {
    quadruped_msgs::EnvStep first;
    if (!sim().reset(true, quadruped_mpo::Agent::evaluationSeed(played_), &first)) {
      ros::shutdown();
      return;
    }
    onStep(first);
  }

  // A step of the running episode: its reward counted, the mean action sent, the end logged.
  void onStep(const quadruped_msgs::EnvStep& msg) {
    if (!sim().active()) return;
    const auto verdict = sim().stream().accept(msg.session, msg.episode_id, msg.step_index, msg.first, msg.last);
    if (verdict == quadruped_mpo_node::StepVerdict::kStale) return;
    sim().stepped();
    if (msg.first) episode_return_ = 0;
    else episode_return_ += msg.reward;
    if (!msg.last) {
      // A new mean action every action_repeat steps of the episode (the run's, as evaluate holds
      // it), the held one in between.
      // (A first step has step_index 0; an empty action_ is a player that joined mid-episode.)
      if (action_.size() == 0 || msg.step_index % run_.config.agent.action_repeat == 0) {
        const Eigen::VectorXf obs = Eigen::Map<const Eigen::VectorXf>(msg.observation.data(), msg.observation.size());
        run_.policy.forward(ws_, obs);
        action_ = ws_.mean.col(0);
      }
      sim().answer(msg, action_);
      return;
    }
    ++played_;
    return_sum_ += episode_return_;
    ROS_INFO("%s: episode %d: return %.1f (mean so far %.1f)", kNode, played_, episode_return_, return_sum_ / played_);
    if (episodes_ > 0 && played_ >= episodes_) {
      ROS_INFO("%s: %d episodes, mean return %.1f", kNode, played_, return_sum_ / played_);
      ros::shutdown();
      return;
    }
    startEpisode();
  }

  quadruped_mpo::LoadedRun run_;
  Eigen::VectorXf action_;  // the mean action sent, held for action_repeat steps
  // One sim (waitForSims takes a list); its channel exists before any of its steps can arrive.
  std::vector<std::unique_ptr<quadruped_mpo_node::SimChannel>> sims_;
  quadruped_mpo_node::SimChannel& sim() { return *sims_.front(); }
  std::atomic<bool> stop_{false};  // nothing stops the waits but ROS itself
  ros::WallTimer check_timer_;
  quadruped_mpo::GaussianPolicy<float>::Workspace ws_;
  int episodes_ = 0;
  int played_ = 0;
  double episode_return_ = 0;
  double return_sum_ = 0;
};

}  // namespace

int main(int argc, char** argv) { return quadruped_common::runNode<PolicyPlayer>(argc, argv, kNode, playerHelp); }
