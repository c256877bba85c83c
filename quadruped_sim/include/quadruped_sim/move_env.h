// The control-suite quadruped's Move task (walk 0.5 m/s, run 5 m/s) on MuJoCo 2.2: the one
// implementation of the environment, used in-process by the study runner and by the sim node.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "quadruped_sim/action_mapping.h"
#include "quadruped_sim/observation_index.h"
#include "quadruped_sim/observation_layout.h"

namespace quadruped_sim {

enum class Task { kWalk, kRun };

// Parses "walk" or "run"; throws std::invalid_argument naming the bad value.
Task parseTask(const std::string& name);
const char* toString(Task task);
// 0.5 m/s for walk, 5 m/s for run.
double desiredSpeed(Task task);

struct MoveEnvConfig {
  Task task = Task::kWalk;
  std::string model_path;  // empty: the installed (or source-tree) MJCF, see defaultModelPath();
                           // MoveEnv::config() reports the path it loaded
  int episode_steps = 1000;
  int physics_steps_per_control = 4;
  // How actions reach the actuators (action_mapping.h). Canonical: the learner's [-1, 1] spans
  // every actuator's range, as the critic input and the action penalty assume.
  ActionSpace action_space = ActionSpace::kCanonical;

  // Throws std::invalid_argument naming the field and its value when episode_steps or
  // physics_steps_per_control is below 1.
  void validate() const;
};

// The MJCF shipped with quadruped_sim: the first of $QUADRUPED_SIM_SHARE_DIR/models, the installed
// share directory and the source tree that holds the file (the source tree's path if none does).
std::string defaultModelPath();
// The URDF shipped with quadruped_sim, found the same way.
std::string defaultUrdfPath();

// Why an episode ended.
enum class EndReason { kNone, kTimeLimit, kDiverged };

struct TimeStep {
  std::vector<double> observation;  // 78 values, order of layout()
  double reward = 0.0;              // upright * move, in [0, 1]; 0 on the first step
  double discount = 1.0;            // 1 always: the task has no terminations
  bool first = false;               // the step returned by reset()
  bool last = false;                // the episode is over (time limit or divergence)
  bool truncated = false;           // last because of the time limit: bootstrap through it
  EndReason end_reason = EndReason::kNone;
  std::string message;              // why a diverged episode ended
  int step_index = 0;               // 0 for reset(), 1..episode_steps for step()
};

// The full physics state, enough to restore an episode exactly (and to mirror it).
struct PhysicsState {
  std::vector<double> qpos;  // nq = 23
  std::vector<double> qvel;  // nv = 22
  std::vector<double> act;   // na = 12
  double time = 0.0;
  // The constraint solver's warm start (nv); optional: empty starts the solver from this state's own
  // solution, which changes the continuation at solver-tolerance level. state() fills it, so that
  // setState(state()) continues bit-identically.
  std::vector<double> qacc_warmstart;
};

class MoveEnv {
 public:
  static constexpr int kObservationSize = 78;
  static constexpr int kActionSize = 12;

  // Loads the model; throws std::runtime_error naming the file when it is missing or invalid.
  explicit MoveEnv(const MoveEnvConfig& config);
  ~MoveEnv();
  MoveEnv(const MoveEnv&) = delete;
  MoveEnv& operator=(const MoveEnv&) = delete;

  // Starts an episode: uniformly random orientation from seed, lifted in 1 cm steps until free.
  TimeStep reset(uint64_t seed);

  // Maps action onto the control ranges (config().action_space) and advances 4 physics steps of 5 ms. Throws
  // std::invalid_argument naming the problem for a wrong size or a NaN/infinite entry; the
  // simulation is then unchanged. A diverging simulation ends the episode (end_reason kDiverged)
  // with the last finite observation; it never returns NaN.
  TimeStep step(const double* action, int size);
  TimeStep step(const std::vector<double>& action) { return step(action.data(), static_cast<int>(action.size())); }
  // The same, writing into *out and reusing its storage: no allocation per step in a loop.
  void step(TimeStep* out, const double* action, int size);

  // The observation and reward of the current state without stepping (after setState, say).
  TimeStep observe() const;
  // The same, into *out (reusing its storage).
  void observe(TimeStep* out) const;

  PhysicsState state() const;
  // Restores a state (sizes checked); the step counter is kept. Runs mj_forward so that observe() is
  // current. Throws std::invalid_argument for a wrong size or a non-finite entry (naming it), and when
  // MuJoCo rejects the state as unstable; the simulation is then unchanged.
  void setState(const PhysicsState& state);

  // True after reset() until the episode ends: step() is allowed.
  bool episodeRunning() const { return running_; }
  // The episode length from the next reset() on; the running episode keeps the length it started
  // with. Throws std::invalid_argument naming the value when it is below 1.
  void setEpisodeSteps(int steps);
  // The running (or last) episode's length.
  int episodeLimit() const { return episode_limit_; }

  const ObservationLayout& layout() const { return layout_; }
  const std::vector<ActuatorInfo>& actuators() const { return actuators_; }
  const MoveEnvConfig& config() const { return config_; }
  int stepIndex() const { return step_index_; }

  // Direct MuJoCo access for the sim node (joint states, sensors, tf) and for tests.
  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }

 private:
  MoveEnvConfig config_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  ObservationLayout layout_;
  std::vector<ActuatorInfo> actuators_;
  int step_index_ = 0;
  int episode_limit_ = 0;             // the running episode's length: config_.episode_steps at its reset

  ObservationIndex index_;
  double desired_speed_ = 0.5;
  int root_qpos_ = 0;                 // qpos address of the torso's free joint
  int forward_velocity_entry_ = 0;    // observation index of the velocimeter x
  int upright_entry_ = 0;             // observation index of torso_upright
  bool running_ = false;              // reset() called and the episode not over
  std::vector<double> last_observation_;  // the last finite observation, for a diverged step
  mjData* rollback_ = nullptr;        // setState's snapshot of the whole mjData, restored on refusal

  // Fills out with the observation and reward of the current mjData (first/last flags untouched).
  void writeTimeStep(TimeStep* out) const;
  // Ends the episode with a diverged step: last finite observation, reward 0.
  void endDiverged(TimeStep* out, const std::string& what);
};

}  // namespace quadruped_sim
