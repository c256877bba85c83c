#include "quadruped_mpo/agent.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadruped_mpo/random_normal.h"
#include "quadruped_common/seeds.h"

namespace quadruped_mpo {

namespace {

ReplayBufferConfig replayConfig(const MpoConfig& mpo) {
  ReplayBufferConfig config;
  config.capacity = mpo.replay_size;
  config.min_size = mpo.min_replay_size;
  // Small replays (tests, short runs) need no 16k-column chunks.
  config.chunk_size = std::min<int64_t>(config.chunk_size, mpo.replay_size);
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
      row_time_(std::chrono::steady_clock::now()),
      actor_policy_(learner_.policy()),
      actor_rng_(quadruped_common::seededEngine(config_.mpo.seed, 4)) {
  actorLocked(0);
}

Agent::ActorEpisode& Agent::actorLocked(int actor) {
  if (actor < 0 || actor >= kMaxActors) {
    throw std::invalid_argument("Agent: actor " + std::to_string(actor) + " is outside [0, " +
                                std::to_string(kMaxActors) + ")");
  }
  while (static_cast<int>(actors_.size()) <= actor) {
    actors_.push_back(std::make_unique<ActorEpisode>(&replay_, n_step_config_, config_.mpo.action_dim,
                                                     config_.exploration_correlation));
  }
  return *actors_[static_cast<std::size_t>(actor)];
}

void Agent::resetActorsLocked() {
  actors_.clear();
  actorLocked(0);
}

bool Agent::anyRunningLocked() const {
  for (const auto& episode : actors_) {
    if (episode->running) return true;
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

void Agent::validateStep(const ActorEpisode& episode, const float* observation, int size, const StepInfo& info) const {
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
  if (!episode.running) throw std::logic_error("Agent::observe: a non-first step arrived outside an episode");
  const std::string violation = stepRuleViolation(info.reward, info.discount, info.last, info.truncated);
  if (!violation.empty()) rejectStep(violation);
}

const Eigen::VectorXf& Agent::observeLocked(int actor, const float* observation, int size, const StepInfo& info) {
  ActorEpisode& episode = actorLocked(actor);
  validateStep(episode, observation, size, info);
  episode.observation = Eigen::Map<const Eigen::VectorXf>(observation, size);

  if (info.first) {
    beginEpisode(actor, episode);
  } else if (info.foreign_action) {
    // Another action than ours reached this step: no transition. The training chain ends at the
    // step before (bootstrapping from it) and starts afresh here; the episode goes on.
    ++episode.steps;
    episode.return_sum += info.reward;
    ++counters_.foreign_steps;
    if (!episode.evaluation) {
      episode.adder.truncateEpisode();
      if (!info.last) episode.adder.observeFirst(episode.observation);
    }
  } else {
    // The step completes a transition: into the replay (training) or only into the return (evaluation).
    ++episode.steps;
    episode.return_sum += info.reward;
    if (episode.evaluation) {
      ++counters_.evaluation_steps;
    } else {
      episode.adder.add(episode.action, info.reward, info.discount, episode.observation, info.last, info.truncated);
      ++counters_.environment_steps;
      if (replay_.ready()) ++counters_.ready_steps;
      if (config_.schedule == LearnerSchedule::kLockstep) runDueUpdates();
    }
  }

  // After a last step there is nothing to act on: zeros answer the lockstep handshake.
  if (info.last) {
    finishEpisode(episode);
    episode.action.setZero();
    return episode.action;
  }
  if (episode.evaluation) {
    episode.evaluation_states.insert(episode.evaluation_states.end(), observation, observation + size);
  }
  act(episode, /*sample=*/!episode.evaluation);
  return episode.action;
}

void Agent::interruptEpisode() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& episode : actors_) interruptLocked(*episode);
}

void Agent::interruptLocked(ActorEpisode& episode) {
  if (!episode.running) return;
  if (!episode.evaluation) episode.adder.truncateEpisode();
  ++counters_.interrupted_episodes;
  episode.running = false;
  episode.steps = 0;
  episode.return_sum = 0.0;
  episode.evaluation_states.clear();
  episode.action.setZero();
}

void Agent::setTakenAction(const float* action, int size) { setTakenAction(0, action, size); }

void Agent::setTakenAction(int actor, const float* action, int size) {
  std::lock_guard<std::mutex> lock(mutex_);
  ActorEpisode& episode = actorLocked(actor);
  if (!episode.running) {
    throw std::logic_error("Agent::setTakenAction: no episode is running (after a last step or before a first)");
  }
  const Eigen::Map<const Eigen::VectorXf> taken(action, size);
  requireFiniteVector(taken, config_.mpo.action_dim, "taken action");
  episode.action = taken;
}

void Agent::act(ActorEpisode& episode, bool sample) {
  if (config_.schedule == LearnerSchedule::kLockstep) {
    episode.action = sample ? learner_.act(episode.observation, &episode.noise) : learner_.act(episode.observation, false);
    return;
  }
  actor_policy_.forward(actor_ws_, episode.observation);
  episode.action = actor_ws_.mean.col(0);
  if (sample) episode.action += actor_ws_.stddev.col(0).cwiseProduct(episode.noise.next(actor_rng_));
}

void Agent::beginEpisode(int actor, ActorEpisode& episode) {
  // A first step inside an episode: the sim restarted; the episode is cut where it is.
  interruptLocked(episode);
  // (An interruption never changes the kind: only finished episodes move the schedule.) Only
  // actor 0 evaluates: one evaluation stream from the fixed start states, whatever else runs.
  episode.evaluation = actor == 0 && nextEpisodeEvaluates();
  if (!episode.evaluation) episode.adder.observeFirst(episode.observation);
  episode.running = true;
  episode.steps = 0;
  episode.return_sum = 0.0;
  episode.start_upright = uprightOf(episode.observation);
  episode.noise.restart();
  episode.evaluation_states.clear();
}

double Agent::uprightOf(const Eigen::VectorXf& observation) const {
  return config_.upright_index < 0 ? std::numeric_limits<double>::quiet_NaN()
                                   : static_cast<double>(observation(config_.upright_index));
}

void Agent::runDueUpdates() {
  // Integer count of updates due after ready_steps steps: no drift of a running fraction.
  const double ratio = config_.learnerStepsPerEnvironmentStep();
  const auto due = static_cast<std::int64_t>(std::floor(ratio * static_cast<double>(counters_.ready_steps) + 1e-9));
  while (counters_.scheduled_updates < due) {
    learnerStepLocked();
    ++counters_.scheduled_updates;
  }
}

bool Agent::learnerStep() {
  std::lock_guard<std::mutex> learner_lock(learner_mutex_);
  if (config_.schedule == LearnerSchedule::kLockstep) {
    std::lock_guard<std::mutex> lock(mutex_);
    return learnerStepLocked();
  }
  // Free-running: the batch under the state lock, the update outside it, its results under it again.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!replay_.ready()) return false;
    replay_.sample(&batch_, config_.mpo.batch_size, replay_rng_);
  }
  const MpoStatistics stats = learner_.update(batch_);
  std::lock_guard<std::mutex> lock(mutex_);
  publishUpdate(stats);
  return true;
}

bool Agent::learnerStepLocked() {
  if (!replay_.ready()) return false;
  replay_.sample(&batch_, config_.mpo.batch_size, replay_rng_);
  publishUpdate(learner_.update(batch_));
  return true;
}

void Agent::publishUpdate(const MpoStatistics& stats) {
  accumulator_.add(stats);
  learner_steps_ = learner_.steps();
  skipped_updates_ = learner_.skippedUpdates();
  if (config_.schedule == LearnerSchedule::kFreeRunning) {
    actor_policy_.network().parameters() = learner_.policyParameters();
  }
}

void Agent::finishEpisode(ActorEpisode& episode) {
  episode.running = false;
  ++counters_.episodes;
  StatisticsRow row = countersRow();
  row.start_upright = episode.start_upright;
  row.end_upright = uprightOf(episode.observation);
  if (episode.evaluation) {
    ++counters_.evaluation_episodes;
    evaluation_block_.add(episode.return_sum, row.start_upright, row.end_upright);
    // The block of evaluation episodes ends after evaluation_episodes of them; its last row says
    // how the block went.
    if (++counters_.evaluations_in_block >= config_.evaluation_episodes) {
      counters_.evaluations_in_block = 0;
      counters_.training_since_evaluation = 0;
      evaluation_block_.take(&row);
    }
  } else {
    ++counters_.training_episodes;
    ++counters_.training_since_evaluation;
  }
  row.episode = counters_.episodes;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  row.evaluation = episode.evaluation;
  row.episode_steps = episode.steps;
  row.episode_return = episode.evaluation ? nan : episode.return_sum;
  row.evaluation_return = episode.evaluation ? episode.return_sum : nan;
  accumulator_.take(&row);
  // An evaluation row measures the mirror error of the acting policy on the states its episode visited.
  if (episode.evaluation) {
    const int states = static_cast<int>(episode.evaluation_states.size()) / config_.mpo.observation_dim;
    const Eigen::Map<const Eigen::MatrixXf> visited(episode.evaluation_states.data(), config_.mpo.observation_dim,
                                                    states);
    if (!mirror_ || states == 0) {
      row.policy_mirror_error = nan;
    } else if (config_.schedule == LearnerSchedule::kLockstep) {
      row.policy_mirror_error = learner_.mirrorError(visited, *mirror_);
    } else {
      row.policy_mirror_error = policyMirrorError(actor_policy_, actor_ws_, *mirror_, visited);
    }
  }
  // Gradient steps per second of wall time since the previous row.
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - row_time_).count();
  const std::int64_t updates = row.gradient_step - row_gradient_step_;
  row.gradient_steps_per_second = (updates > 0 && seconds > 0) ? static_cast<double>(updates) / seconds : nan;
  row_time_ = now;
  row_gradient_step_ = row.gradient_step;
  rows_.push_back(row);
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
  if (rows_.empty()) return false;
  *row = rows_.front();
  rows_.pop_front();
  return true;
}

StatisticsRow Agent::currentStatistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  StatisticsRow row = countersRow();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ActorEpisode& first_actor = *actors_.front();
  row.evaluation = first_actor.running && first_actor.evaluation;
  row.episode_steps = first_actor.steps;
  row.episode_return = nan;
  row.evaluation_return = nan;
  StatisticsAccumulator copy = accumulator_;
  copy.take(&row);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - row_time_).count();
  const std::int64_t updates = row.gradient_step - row_gradient_step_;
  row.gradient_steps_per_second = (updates > 0 && seconds > 0) ? static_cast<double>(updates) / seconds : nan;
  return row;
}

bool Agent::betweenEpisodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !anyRunningLocked();
}

bool Agent::evaluating() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const ActorEpisode& first_actor = *actors_.front();
  return first_actor.running ? first_actor.evaluation : nextEpisodeEvaluates();
}

std::uint64_t Agent::nextEpisodeSeed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (nextEpisodeEvaluates()) return evaluationSeed(static_cast<int>(counters_.evaluations_in_block));
  return quadruped_common::episodeSeed(config_.mpo.seed, static_cast<std::uint64_t>(counters_.episodes));
}

std::uint64_t Agent::evaluationSeed(int j) {
  return quadruped_common::episodeSeed(kEvaluationSetSeed, kEvaluationSeedBase + static_cast<std::uint64_t>(j));
}

bool Agent::nextEpisodeEvaluates() const {
  return config_.evaluation_interval > 0 && counters_.training_since_evaluation >= config_.evaluation_interval;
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
