#include "quadruped_mpo/agent/agent.h"

#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "quadruped_common/seeds.h"

namespace quadruped_mpo {

namespace {

ReplayBufferConfig replayConfig(const MpoConfig& mpo) {
  ReplayBufferConfig config;
  config.capacity = mpo.replay_size;
  config.min_size = mpo.min_replay_size;
  // Small replays (tests, short runs) need no 16k-column chunks.
  config.chunk_size = std::min<int64_t>(config.chunk_size, mpo.replay_size);
  // observation_normalization: the learner normalises by the moments of what the replay holds.
  config.track_observation_moments = mpo.observation_normalization;
  config.priority_exponent = mpo.priority_exponent;
  config.importance_exponent = mpo.importance_exponent;
  return config;
}

NStepConfig nStepConfig(const MpoConfig& mpo) {
  NStepConfig config;
  config.n_step = mpo.n_step;
  config.discount = mpo.discount;
  return config;
}

[[noreturn]] void rejectStep(const std::string& what) { throw std::invalid_argument("Agent::observe: " + what); }

}  // namespace

Agent::Agent(const AgentConfig& config, std::optional<MpoMirror> mirror)
    : config_((config.validate(), config)),
      mirror_(std::move(mirror)),
      learner_(config_.mpo, mirror_),
      replay_(config_.mpo.observation_dim, config_.mpo.action_dim, replayConfig(config_.mpo)),
      n_step_config_(nStepConfig(config_.mpo)),
      replay_rng_(quadruped_common::seededEngine(config_.mpo.seed, 3)),
      updates_(config_.learner_steps_per_env_step),
      evaluations_(config_.evaluation_interval, config_.evaluation_episodes),
      acting_policy_(&learner_, config_.schedule,
                     quadruped_common::seededEngine(config_.mpo.seed, 4)) {
  actorLocked(0);
  if (config_.schedule == LearnerSchedule::kPipelined) pipeline_ = std::make_unique<UpdatePipeline>();
}

Actor& Agent::actorLocked(int actor) {
  if (actor < 0 || actor >= kMaxActors) {
    throw std::invalid_argument("Agent: actor " + std::to_string(actor) + " is outside [0, " +
                                std::to_string(kMaxActors) + ")");
  }
  while (static_cast<int>(actors_.size()) <= actor) {
    actors_.push_back(std::make_unique<Actor>(&replay_, n_step_config_, config_.mpo.action_dim,
                                              config_.exploration_correlation, config_.action_repeat));
  }
  return *actors_[static_cast<std::size_t>(actor)];
}

void Agent::resetActorsLocked() {
  actors_.clear();
  actorLocked(0);
}

bool Agent::anyRunningLocked() const {
  for (const auto& actor : actors_) {
    if (actor->running()) return true;
  }
  return false;
}

const Eigen::VectorXf& Agent::observe(const float* observation, int size, const StepInfo& info) {
  return observe(0, observation, size, info);
}

const Eigen::VectorXf& Agent::observe(int actor, const float* observation, int size, const StepInfo& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  return observeLocked(actor, observation, size, info);
}

const Eigen::VectorXf& Agent::observe(const double* observation, int size, const StepInfo& info) {
  // float32 as the ROS EnvStep carries it, so both paths feed the learner the same numbers.
  std::vector<float> converted(observation, observation + std::max(size, 0));
  std::lock_guard<std::mutex> lock(mutex_);
  return observeLocked(0, converted.data(), size, info);
}

void Agent::validateStep(const Actor& actor, const float* observation, int size, const StepInfo& info) const {
  // Sizes and values first: a refused step must change nothing.
  if (size != config_.mpo.observation_dim) {
    rejectStep("observation has " + std::to_string(size) + " entries, expected " +
               std::to_string(config_.mpo.observation_dim));
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(observation[i])) {
      rejectStep("observation[" + std::to_string(i) + "] is " + std::to_string(observation[i]) + ", not finite");
    }
  }
  // The flags: a first step opens an episode; the others need one open and consistent flags.
  if (info.first) {
    if (info.last) rejectStep("a step cannot be both first and last");
    return;
  }
  if (!actor.running()) throw std::logic_error("Agent::observe: a non-first step arrived outside an episode");
  const std::string violation = stepRuleViolation(info.reward, info.discount, info.last, info.truncated);
  if (!violation.empty()) rejectStep(violation);
}

const Eigen::VectorXf& Agent::observeLocked(int index, const float* observation, int size, const StepInfo& info) {
  Actor& actor = actorLocked(index);
  validateStep(actor, observation, size, info);
  actor.observation() = Eigen::Map<const Eigen::VectorXf>(observation, size);

  if (info.first) {
    // A first step inside an episode: the sim restarted; the episode is cut where it is (an
    // interruption never changes the kind: only finished episodes move the schedule). Only actor 0
    // evaluates: one evaluation stream from the fixed start states, whatever else runs.
    interruptLocked(actor);
    actor.begin(index == 0 && evaluations_.nextEvaluates(), uprightOf(actor.observation()));
  } else if (info.foreign_action) {
    // Another action than ours reached this step: no transition; the episode goes on.
    actor.recordForeign(info.reward, info.last);
    ++counters_.foreign_steps;
  } else {
    // The step completes a transition: into the replay (training) or only into the return (evaluation).
    actor.record(info.reward, info.discount, info.last, info.truncated);
    if (actor.evaluation()) {
      ++counters_.evaluation_steps;
    } else {
      ++counters_.environment_steps;
      updates_.countStep(replay_.ready());
      // Lockstep: the gradient steps due after this training step. Pipelined: the same steps,
      // handed to the worker once the previous ones are published.
      if (config_.schedule == LearnerSchedule::kLockstep) {
        for (std::int64_t due = updates_.takeDue(); due > 0; --due) learnerStepLocked();
      } else if (config_.schedule == LearnerSchedule::kPipelined) {
        const std::int64_t due = updates_.takeDue();
        if (due > 0) {
          finishUpdatesLocked();
          launchUpdatesLocked(due);
        }
      }
    }
  }

  // After a last step there is nothing to act on: zeros answer the lockstep handshake.
  if (info.last) {
    finishEpisode(actor);
    actor.action().setZero();
    return actor.action();
  }
  actor.keepState();
  // action_repeat: a new action only where the held one has run its steps.
  if (actor.decisionDue()) actor.act(acting_policy_);
  return actor.action();
}

void Agent::interruptEpisode() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& actor : actors_) interruptLocked(*actor);
}

void Agent::interruptLocked(Actor& actor) {
  if (!actor.running()) return;
  finishUpdatesLocked();
  actor.cut();
  ++counters_.interrupted_episodes;
}

void Agent::setTakenAction(const float* action, int size) { setTakenAction(0, action, size); }

void Agent::setTakenAction(int index, const float* action, int size) {
  std::lock_guard<std::mutex> lock(mutex_);
  Actor& actor = actorLocked(index);
  if (!actor.running()) {
    throw std::logic_error("Agent::setTakenAction: no episode is running (after a last step or before a first)");
  }
  const Eigen::Map<const Eigen::VectorXf> taken(action, size);
  requireFiniteVector(taken, config_.mpo.action_dim, "taken action");
  actor.takeAction(taken);
}

double Agent::uprightOf(const Eigen::VectorXf& observation) const {
  return config_.upright_index < 0 ? std::numeric_limits<double>::quiet_NaN()
                                   : static_cast<double>(observation(config_.upright_index));
}

bool Agent::learnerStep() {
  std::lock_guard<std::mutex> learner_lock(learner_mutex_);
  if (config_.schedule != LearnerSchedule::kFreeRunning) {
    std::lock_guard<std::mutex> lock(mutex_);
    finishUpdatesLocked();
    return learnerStepLocked();
  }
  // Free-running: the batch under the state lock, the update outside it, its results under it again.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!replay_.ready()) return false;
    replay_.sample(&batch_, config_.mpo.batch_size, replay_rng_);
    setObservationMomentsLocked();
  }
  const MpoStatistics stats = learner_.update(batch_);
  std::lock_guard<std::mutex> lock(mutex_);
  updatePrioritiesLocked();
  publishUpdate(stats);
  return true;
}

bool Agent::learnerStepLocked() {
  if (!replay_.ready()) return false;
  replay_.sample(&batch_, config_.mpo.batch_size, replay_rng_);
  setObservationMomentsLocked();
  const MpoStatistics stats = learner_.update(batch_);
  updatePrioritiesLocked();
  publishUpdate(stats);
  return true;
}

void Agent::updatePrioritiesLocked() {
  // The batch's new priorities from the update's TD errors (ids evicted meanwhile are left out).
  if (replay_.prioritized()) replay_.updatePriorities(batch_.id, learner_.tdErrors());
}

void Agent::setObservationMomentsLocked() {
  if (config_.mpo.observation_normalization) learner_.setObservationMoments(replay_.observationMoments());
}

void Agent::drainUpdates() {
  std::lock_guard<std::mutex> lock(mutex_);
  finishUpdatesLocked();
}

void Agent::launchUpdatesLocked(std::int64_t due) {
  // Every batch now, from the replay as it is at this step and in lockstep's order of draws.
  if (static_cast<std::int64_t>(pipeline_batches_.size()) < due) pipeline_batches_.resize(static_cast<std::size_t>(due));
  for (std::int64_t i = 0; i < due; ++i) replay_.sample(&pipeline_batches_[static_cast<std::size_t>(i)], config_.mpo.batch_size, replay_rng_);
  setObservationMomentsLocked();
  // The worker touches only the learner and these batches; acting uses the acting copy meanwhile.
  // Each update's statistics are kept as it ends, so that those before a failing one are published.
  pipeline_->launch([this, due] {
    for (std::int64_t i = 0; i < due; ++i) {
      pipeline_stats_.push_back(learner_.update(pipeline_batches_[static_cast<std::size_t>(i)]));
    }
  });
}

void Agent::finishUpdatesLocked() {
  // pipeline_stats_ is empty whenever no work is out: the launch after this wait fills it afresh.
  if (!pipeline_ || !pipeline_->busy()) return;
  // The updates that ended are published even when a later one threw, as lockstep publishes each
  // before the next; then the failure goes on to the caller.
  std::exception_ptr failure;
  try {
    pipeline_->wait();
  } catch (...) {
    failure = std::current_exception();
  }
  for (const MpoStatistics& stats : pipeline_stats_) publishUpdate(stats);
  pipeline_stats_.clear();
  if (failure) std::rethrow_exception(failure);
}

void Agent::publishUpdate(const MpoStatistics& stats) {
  statistics_.addUpdate(stats);
  learner_steps_ = learner_.steps();
  skipped_updates_ = learner_.skippedUpdates();
  acting_policy_.refresh();
}

void Agent::finishEpisode(Actor& actor) {
  // The episode's row sees every update due during it.
  finishUpdatesLocked();
  actor.finish();
  ++counters_.episodes;
  StatisticsRow row = countersRow();
  row.start_upright = actor.startUpright();
  row.end_upright = uprightOf(actor.observation());
  if (actor.evaluation()) {
    ++counters_.evaluation_episodes;
    statistics_.addEvaluation(actor.returnSum(), row.start_upright, row.end_upright);
    // The block's last row says how the block went.
    if (evaluations_.evaluationFinished()) statistics_.closeBlock(&row);
  } else {
    ++counters_.training_episodes;
    evaluations_.trainingFinished();
  }
  row.episode = counters_.episodes;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  row.evaluation = actor.evaluation();
  row.episode_steps = actor.steps();
  row.episode_return = actor.evaluation() ? nan : actor.returnSum();
  row.evaluation_return = actor.evaluation() ? actor.returnSum() : nan;
  statistics_.takeMeans(&row);
  // An evaluation row measures the mirror error of the acting policy on the states its episode visited.
  if (actor.evaluation()) {
    const int states = static_cast<int>(actor.visited().size()) / config_.mpo.observation_dim;
    if (!mirror_ || states == 0) {
      row.policy_mirror_error = nan;
    } else {
      const Eigen::Map<const Eigen::MatrixXf> visited(actor.visited().data(), config_.mpo.observation_dim, states);
      row.policy_mirror_error = acting_policy_.mirrorError(visited, *mirror_);
    }
  }
  statistics_.push(row);
}

StatisticsRow Agent::countersRow() const {
  StatisticsRow row;
  row.gradient_step = learner_steps_;
  row.environment_steps = counters_.environment_steps;
  row.episode = counters_.episodes;
  row.replay_size = replay_.size();
  row.skipped_updates = skipped_updates_;
  row.foreign_steps = counters_.foreign_steps;
  return row;
}

bool Agent::popRow(StatisticsRow* row) {
  std::lock_guard<std::mutex> lock(mutex_);
  return statistics_.pop(row);
}

StatisticsRow Agent::currentStatistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  StatisticsRow row = countersRow();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Actor& first_actor = *actors_.front();
  row.evaluation = first_actor.running() && first_actor.evaluation();
  row.episode_steps = first_actor.steps();
  row.episode_return = nan;
  row.evaluation_return = nan;
  statistics_.peek(&row);
  return row;
}

bool Agent::betweenEpisodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !anyRunningLocked();
}

bool Agent::evaluating() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Actor& first_actor = *actors_.front();
  return first_actor.running() ? first_actor.evaluation() : evaluations_.nextEvaluates();
}

std::uint64_t Agent::nextEpisodeSeed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evaluations_.nextSeed(config_.mpo.seed, counters_.episodes);
}

std::int64_t Agent::gradientSteps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return learner_steps_;
}
std::int64_t Agent::environmentSteps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.environment_steps;
}
std::int64_t Agent::evaluationSteps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.evaluation_steps;
}
std::int64_t Agent::episodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.episodes;
}
std::int64_t Agent::trainingEpisodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.training_episodes;
}
std::int64_t Agent::evaluationEpisodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.evaluation_episodes;
}
std::int64_t Agent::interruptedEpisodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.interrupted_episodes;
}
std::int64_t Agent::foreignSteps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.foreign_steps;
}
std::int64_t Agent::replaySize() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return replay_.size();
}

}  // namespace quadruped_mpo
