#include "quadruped_sim/move_env.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "quadruped_sim/divergence.h"
#include "quadruped_sim/move_reward.h"
#include "quadruped_sim/random_orientation.h"

namespace quadruped_sim {
namespace {

// Highest start the height search tries before giving up (a model whose legs touch each other at
// zero angles would never be free of contacts).
constexpr int kMaxLiftSteps = 1000;
constexpr double kLiftStep = 0.01;

// A half-size of the floor plane per m/s of desired speed (10 x 10 for walk, 100 x 100 for run).
constexpr double kFloorSizePerSpeed = 20.0;

void checkSize(const char* name, const std::vector<double>& values, int expected) {
  if (static_cast<int>(values.size()) != expected) {
    throw std::invalid_argument(std::string("PhysicsState.") + name + " has " + std::to_string(values.size()) +
                                " entries, expected " + std::to_string(expected));
  }
}

void checkFinite(const char* name, const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string("PhysicsState.") + name + "[" + std::to_string(i) +
                                  "] = " + std::to_string(values[i]) + " is not finite");
    }
  }
}

}  // namespace

MoveEnv::MoveEnv(const MoveEnvConfig& config) : config_(config) {
  config_.validate();
  if (config_.model_path.empty()) config_.model_path = defaultModelPath();
  const std::string& path = config_.model_path;
  if (!std::ifstream(path).good()) throw std::runtime_error("MuJoCo model file '" + path + "' not found");

  // Load and compile; MuJoCo's message says what is wrong with the file.
  char error[1000] = "";
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) throw std::runtime_error("cannot load MuJoCo model '" + path + "': " + error);

  try {
    // The tables that describe observation and action, read from the model.
    index_ = makeObservationIndex(model_, path);
    if (index_.size != kObservationSize || model_->nu != kActionSize) {
      throw std::runtime_error(path + ": observation size " + std::to_string(index_.size) + " and action size " +
                               std::to_string(model_->nu) + ", expected " + std::to_string(kObservationSize) +
                               " and " + std::to_string(kActionSize));
    }
    layout_ = makeObservationLayout(model_, index_);
    actuators_ = makeActuatorInfo(model_);
    forward_velocity_entry_ = 2 * static_cast<int>(index_.hinge_joints.size()) + model_->na;
    upright_entry_ = forward_velocity_entry_ + 3;

    // The torso's free joint places the robot at reset.
    const int root = model_->body_jntadr[index_.torso_body];
    if (root < 0 || model_->jnt_type[root] != mjJNT_FREE) {
      throw std::runtime_error(path + ": the torso's first joint must be a free joint");
    }
    root_qpos_ = model_->jnt_qposadr[root];

    // The floor grows with the task's speed (rendering only: a plane collides everywhere).
    desired_speed_ = desiredSpeed(config_.task);
    const int floor = mj_name2id(model_, mjOBJ_GEOM, "floor");
    if (floor >= 0) {
      model_->geom_size[3 * floor] = kFloorSizePerSpeed * desired_speed_;
      model_->geom_size[3 * floor + 1] = kFloorSizePerSpeed * desired_speed_;
    }

    data_ = mj_makeData(model_);
    rollback_ = mj_makeData(model_);
    if (data_ == nullptr || rollback_ == nullptr) throw std::runtime_error(path + ": mj_makeData failed");
  } catch (...) {
    if (data_ != nullptr) mj_deleteData(data_);
    if (rollback_ != nullptr) mj_deleteData(rollback_);
    mj_deleteModel(model_);
    throw;
  }
  mj_forward(model_, data_);
  last_observation_.assign(kObservationSize, 0.0);
  writeObservation(last_observation_.data(), model_, data_, index_);
}

MoveEnv::~MoveEnv() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (rollback_ != nullptr) mj_deleteData(rollback_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

TimeStep MoveEnv::reset(uint64_t seed) {
  mj_resetData(model_, data_);

  // Uniformly random orientation at x = y = 0; hinges, velocities and activations stay zero.
  std::mt19937_64 rng(seed);
  double* root = data_->qpos + root_qpos_;
  randomOrientation(root + 3, &rng);
  root[0] = 0.0;
  root[1] = 0.0;

  // Lowest height on the 1 cm grid, from 0 up, at which nothing touches. Contacts need only the
  // kinematics and collision detection, a fraction of a forward pass (which follows once).
  int lift = 0;
  for (; lift <= kMaxLiftSteps; ++lift) {
    root[2] = lift * kLiftStep;
    mj_kinematics(model_, data_);
    mj_collision(model_, data_);
    if (data_->ncon == 0) break;
  }
  if (lift > kMaxLiftSteps) {
    throw std::runtime_error(config_.model_path + ": still in contact at " + std::to_string(kMaxLiftSteps * kLiftStep) +
                             " m above the floor; the model collides with itself");
  }

  mj_forward(model_, data_);

  step_index_ = 0;
  episode_limit_ = config_.episode_steps;
  running_ = true;
  TimeStep out;
  writeTimeStep(&out);
  out.reward = 0.0;
  out.first = true;
  last_observation_ = out.observation;
  return out;
}

void MoveEnv::setEpisodeSteps(int steps) {
  if (steps < 1) throw std::invalid_argument("MoveEnv: episode_steps = " + std::to_string(steps) + " is below 1");
  config_.episode_steps = steps;
}

TimeStep MoveEnv::step(const double* action, int size) {
  TimeStep out;
  step(&out, action, size);
  return out;
}

void MoveEnv::step(TimeStep* out, const double* action, int size) {
  // Refuse before touching anything, so that a bad call loses nothing.
  if (!running_) {
    throw std::logic_error(step_index_ == 0 ? "MoveEnv::step: no episode started, call reset(seed) first"
                                            : "MoveEnv::step: the episode ended at step " + std::to_string(step_index_) +
                                                  ", call reset(seed) to start a new one");
  }
  if (size != kActionSize || action == nullptr) {
    throw std::invalid_argument("MoveEnv::step: action has " + std::to_string(action == nullptr ? 0 : size) +
                                " entries, expected " + std::to_string(kActionSize));
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument("MoveEnv::step: action[" + std::to_string(i) + "] = " + std::to_string(action[i]) +
                                  " is not finite");
    }
  }

  // Onto the control ranges: clipped (raw) or mapped from [-1, 1] (canonical).
  for (int i = 0; i < size; ++i) {
    const double lo = model_->actuator_ctrlrange[2 * i];
    const double hi = model_->actuator_ctrlrange[2 * i + 1];
    data_->ctrl[i] = model_->actuator_ctrllimited[i] ? actionToControl(config_.action_space, action[i], lo, hi) : action[i];
  }

  // Advance as the control suite does: the previous call (or mj_forward) already ran the position and
  // velocity stages, so step2 + (n-1) x step + step1 costs n steps and leaves the observed
  // positions, velocities and velocity sensors current.
  const double start_time = data_->time;
  clearInstabilityWarnings(data_);
  mj_step2(model_, data_);
  for (int k = 1; k < config_.physics_steps_per_control; ++k) mj_step(model_, data_);
  mj_step1(model_, data_);
  ++step_index_;

  // A diverged simulation ends the episode with the last finite observation.
  std::string diverged = checkDivergence(model_, data_);
  if (diverged.empty()) {
    writeTimeStep(out);
    if (!allFinite(out->observation.data(), kObservationSize)) diverged = "non-finite sensor reading";
  }
  if (!diverged.empty()) {
    endDiverged(out, "simulation diverged in step " + std::to_string(step_index_) + " (from t = " +
                         std::to_string(start_time) + " s): " + diverged);
    return;
  }
  last_observation_ = out->observation;

  // The only end of a healthy episode is the time limit, a truncation.
  out->last = step_index_ >= episode_limit_;
  out->truncated = out->last;
  out->end_reason = out->last ? EndReason::kTimeLimit : EndReason::kNone;
  if (out->last) running_ = false;
}

void MoveEnv::endDiverged(TimeStep* out, const std::string& what) {
  out->observation = last_observation_;
  out->reward = 0.0;
  out->discount = 1.0;
  out->first = false;
  out->last = true;
  out->truncated = false;
  out->end_reason = EndReason::kDiverged;
  out->message = what;
  out->step_index = step_index_;
  running_ = false;
}

void MoveEnv::writeTimeStep(TimeStep* out) const {
  out->observation.resize(kObservationSize);
  writeObservation(out->observation.data(), model_, data_, index_);
  out->reward = moveReward(out->observation[upright_entry_], out->observation[forward_velocity_entry_], desired_speed_);
  out->discount = 1.0;
  out->first = false;
  out->last = false;
  out->truncated = false;
  out->end_reason = EndReason::kNone;
  out->message.clear();
  out->step_index = step_index_;
}

TimeStep MoveEnv::observe() const {
  TimeStep out;
  observe(&out);
  return out;
}

void MoveEnv::observe(TimeStep* out) const { writeTimeStep(out); }

PhysicsState MoveEnv::state() const {
  PhysicsState s;
  s.qpos.assign(data_->qpos, data_->qpos + model_->nq);
  s.qvel.assign(data_->qvel, data_->qvel + model_->nv);
  s.act.assign(data_->act, data_->act + model_->na);
  s.time = data_->time;
  s.qacc_warmstart.assign(data_->qacc_warmstart, data_->qacc_warmstart + model_->nv);
  return s;
}

void MoveEnv::setState(const PhysicsState& state) {
  // Check everything before writing anything.
  checkSize("qpos", state.qpos, model_->nq);
  checkSize("qvel", state.qvel, model_->nv);
  checkSize("act", state.act, model_->na);
  if (!state.qacc_warmstart.empty()) checkSize("qacc_warmstart", state.qacc_warmstart, model_->nv);
  checkFinite("qpos", state.qpos);
  checkFinite("qvel", state.qvel);
  checkFinite("act", state.act);
  checkFinite("qacc_warmstart", state.qacc_warmstart);
  if (!std::isfinite(state.time)) throw std::invalid_argument("PhysicsState.time = " + std::to_string(state.time) + " is not finite");

  // Keep the whole current mjData to roll back to if MuJoCo rejects the new one: restoring only
  // qpos/qvel/act and forwarding again would renormalise the torso quaternion (an ulp off).
  mj_copyData(rollback_, model_, data_);

  // Write and forward; without a warm start the solver starts from zero (then from this state's solution).
  std::copy(state.qpos.begin(), state.qpos.end(), data_->qpos);
  std::copy(state.qvel.begin(), state.qvel.end(), data_->qvel);
  std::copy(state.act.begin(), state.act.end(), data_->act);
  if (state.qacc_warmstart.empty()) {
    std::fill(data_->qacc_warmstart, data_->qacc_warmstart + model_->nv, 0.0);
  } else {
    std::copy(state.qacc_warmstart.begin(), state.qacc_warmstart.end(), data_->qacc_warmstart);
  }
  data_->time = state.time;
  clearInstabilityWarnings(data_);
  mj_checkPos(model_, data_);
  mj_checkVel(model_, data_);
  mj_forward(model_, data_);
  mj_checkAcc(model_, data_);

  // MuJoCo's checks (those mj_step runs) reset a state they find unstable: undo and refuse.
  const std::string rejected = checkDivergence(model_, data_);
  if (!rejected.empty()) {
    mj_copyData(data_, model_, rollback_);
    throw std::invalid_argument("MoveEnv::setState: MuJoCo rejected the state (" + rejected + "); state unchanged");
  }
  // mj_forward's constraint solve overwrote the warm start; the next step must start from the given one.
  if (!state.qacc_warmstart.empty()) {
    std::copy(state.qacc_warmstart.begin(), state.qacc_warmstart.end(), data_->qacc_warmstart);
  }
}

}  // namespace quadruped_sim
