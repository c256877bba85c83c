#include "quadruped_mpo/core/mpo_learner.h"

#include "quadruped_common/seeds.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "quadruped_mpo/core/categorical_critic.h"
#include "quadruped_mpo/core/equivariant_networks.h"
#include "quadruped_mpo/core/mpo_losses.h"
#include "quadruped_mpo/core/network_reset.h"
#include "quadruped_mpo/core/random_normal.h"
#include "quadruped_mpo/core/shape_check.h"

namespace quadruped_mpo {

namespace {

// The phases' clock (UpdatePhaseTimes): seconds since start, and a lap that restarts it.
using PhaseClock = std::chrono::steady_clock;
double secondsSince(PhaseClock::time_point start) {
  return std::chrono::duration<double>(PhaseClock::now() - start).count();
}
double lap(PhaseClock::time_point* start) {
  const PhaseClock::time_point now = PhaseClock::now();
  const double seconds = std::chrono::duration<double>(now - *start).count();
  *start = now;
  return seconds;
}

// Sample columns per target-critic chunk: activations of a chunk stay in cache, and chunks
// spread over threads. 640 columns keep Eigen's products near their peak for critics up to 128
// wide (the default); wider ones take 160, where 320 and 640 run the E-step's products at half
// the speed (bench_mpo_step at 256-256: 6.7 ms a step against 14-18; benchmarks page).
constexpr int kTargetChunkColumns = 640;
constexpr int kWideTargetChunkColumns = 160;
constexpr int kNarrowCriticWidth = 128;
// Next states of a batch that the policy_mirror_error statistic is measured on.
constexpr Eigen::Index kMirrorErrorStates = 64;
// States per target-policy chunk.
constexpr int kPolicyChunkColumns = 64;

// Layout of the dual vector.
constexpr int kTemperature = 0;
constexpr int kPenaltyTemperature = 1;
constexpr int kAlphaMean = 2;  // then action_dim alpha_mean, then action_dim alpha_stddev

// Runs body(chunk, thread) for every chunk in [0, chunks) on a team of threads, one chunk at a
// time. Dynamic scheduling: on a busy machine a thread that is not running leaves its chunks to
// the others.
template <typename Body>
void forEachChunk(int chunks, int team, const Body& body) {
#pragma omp parallel for num_threads(team) schedule(dynamic, 1)
  for (int c = 0; c < chunks; ++c) {
    int thread = 0;
#ifdef _OPENMP
    thread = omp_get_thread_num();
#endif
    body(c, thread);
  }
}

// Names the first non-finite entry of m, or its wrong shape.
void requireFinite(const char* where, const char* what, const Eigen::Ref<const Eigen::MatrixXf>& m,
                   Eigen::Index rows, Eigen::Index cols) {
  requireShape(std::string(where) + ": " + what, m.rows(), m.cols(), rows, cols);
  if (m.allFinite()) return;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) {
        throw std::invalid_argument(std::string(where) + ": " + what + "(" + std::to_string(r) + ", " +
                                    std::to_string(c) + ") is " + std::to_string(m(r, c)) + ", not finite");
      }
    }
  }
}

Eigen::VectorXf dualValues(const Eigen::VectorXf& raw) {
  return raw.unaryExpr([](float x) { return dualValue<float>(x); });
}

}  // namespace

MpoLearner::MpoLearner(const MpoConfig& config, std::optional<MpoMirror> mirror)
    : config_((config.validate(), config)),
      augmentation_(config.condition == Condition::kAugmented, std::move(mirror), config.observation_dim, config.action_dim),
      mirror_loss_(config.condition == Condition::kMirrorLoss, config.mirror_loss_weight, augmentation_.mirror(), config.observation_dim,
                   config.action_dim) {
  const int obs = config_.observation_dim, act = config_.action_dim;
  State& s = state_;
  s.policy = GaussianPolicy<float>(obs, config_.policy_layers, act, config_.init_stddev, config_.min_stddev);
  s.critic = Critic<float>(obs, act, config_.critic_layers, config_.critic_layer_norm,
                           CategoricalSupport{config_.critic_atoms, config_.critic_value_min, config_.critic_value_max});
  s.learner_rng = quadruped_common::seededEngine(config_.seed, 1);
  s.actor_rng = quadruped_common::seededEngine(config_.seed, 2);
  s.policy.network().initialize(s.learner_rng, config_.init_scale, config_.output_init_scale);
  s.critic.network().initialize(s.learner_rng, config_.init_scale, config_.output_init_scale);
  // Before the copies: the targets are symmetrised alike (and so is every later copy of the policy).
  makeEquivariant(config_.condition == Condition::kEquivariant, augmentation_.mirror(), s.policy, s.critic);
  s.target_policy = s.policy;
  s.target_critic = s.critic;
  s.policy_adam = AdamState(s.policy.network().numParameters());
  s.critic_adam = AdamState(s.critic.network().numParameters());
  s.duals.resize(kAlphaMean + 2 * act);
  s.duals(kTemperature) = config_.init_log_temperature;
  s.duals(kPenaltyTemperature) = config_.init_log_temperature;
  s.duals.segment(kAlphaMean, act).setConstant(config_.init_log_alpha_mean);
  s.duals.segment(kAlphaMean + act, act).setConstant(config_.init_log_alpha_stddev);
  s.dual_adam = AdamState(s.duals.size());
}

void MpoLearner::setObservationMoments(const ObservationMoments& moments) {
  if (!config_.observation_normalization) {
    throw std::logic_error("MpoLearner::setObservationMoments: observation_normalization is off");
  }
  if (moments.size() != config_.observation_dim) {
    throw std::invalid_argument("MpoLearner::setObservationMoments: moments of size " + std::to_string(moments.size()) +
                                ", observation_dim " + std::to_string(config_.observation_dim));
  }
  const bool mirrored = config_.condition != Condition::kNormal && augmentation_.mirror();
  setObservationNormalizer(state_, ObservationNormalizer::fromMoments(
      mirrored ? moments.symmetrised(augmentation_.mirror()->observation) : moments));
}

void MpoLearner::setObservationNormalizer(State& s, const ObservationNormalizer& normalizer) {
  s.policy.setObservationNormalizer(normalizer);
  s.target_policy.setObservationNormalizer(normalizer);
  s.critic.setObservationNormalizer(normalizer);
  s.target_critic.setObservationNormalizer(normalizer);
}

Eigen::VectorXf MpoLearner::act(const Eigen::Ref<const Eigen::VectorXf>& observation, bool sample) {
  requireFinite("MpoLearner::act", "observation", observation, config_.observation_dim, 1);
  state_.policy.forward(ws_.act, observation);
  Eigen::VectorXf action = ws_.act.mean.col(0);
  if (sample) {
    Eigen::MatrixXf noise(config_.action_dim, 1);
    fillStandardNormal(noise, state_.actor_rng);
    action += ws_.act.stddev.col(0).cwiseProduct(noise.col(0));
  }
  return action;
}

Eigen::VectorXf MpoLearner::act(const Eigen::Ref<const Eigen::VectorXf>& observation, ExplorationNoise* noise) {
  requireFinite("MpoLearner::act", "observation", observation, config_.observation_dim, 1);
  state_.policy.forward(ws_.act, observation);
  return ws_.act.mean.col(0) + ws_.act.stddev.col(0).cwiseProduct(noise->next(state_.actor_rng));
}

void MpoLearner::validateBatch(const TransitionBatch& batch) const {
  const char* where = "MpoLearner::update";
  const Eigen::Index b = batch.observation.cols();
  if (b < 1) throw std::invalid_argument(std::string(where) + ": the batch is empty");
  requireFinite(where, "batch.observation", batch.observation, config_.observation_dim, b);
  requireFinite(where, "batch.action", batch.action, config_.action_dim, b);
  requireFinite(where, "batch.reward", batch.reward, b, 1);
  requireFinite(where, "batch.discount", batch.discount, b, 1);
  requireFinite(where, "batch.next_observation", batch.next_observation, config_.observation_dim, b);
  if (batch.weight.size() > 0) {
    requireFinite(where, "batch.weight", batch.weight, b, 1);
    for (Eigen::Index j = 0; j < b; ++j) {
      if (!(batch.weight(j) > 0.0f)) {
        throw std::invalid_argument(std::string(where) + ": batch.weight(" + std::to_string(j) + ") is " +
                                    std::to_string(batch.weight(j)) + ", not > 0");
      }
    }
  }
  for (Eigen::Index j = 0; j < b; ++j) {
    if (batch.discount(j) < 0.0f || batch.discount(j) > 1.0f) {
      throw std::invalid_argument(std::string(where) + ": batch.discount(" + std::to_string(j) + ") is " +
                                  std::to_string(batch.discount(j)) + ", outside [0, 1]");
    }
  }
}

int MpoLearner::threads() const { return std::max(1, Eigen::nbThreads()); }

void MpoLearner::evaluateTargetPolicy() {
  const Eigen::Index cols = ws_.policy_states.cols();
  ws_.target_mean.resize(config_.action_dim, cols);
  ws_.target_stddev.resize(config_.action_dim, cols);
  const int chunks = static_cast<int>((cols + kPolicyChunkColumns - 1) / kPolicyChunkColumns);
  const int team = threads();
  if (static_cast<int>(ws_.target_policy.size()) < team) ws_.target_policy.resize(team);
  forEachChunk(chunks, team, [&](int c, int thread) {
    const Eigen::Index first = static_cast<Eigen::Index>(c) * kPolicyChunkColumns;
    const Eigen::Index count = std::min<Eigen::Index>(kPolicyChunkColumns, cols - first);
    GaussianPolicy<float>::Workspace& w = ws_.target_policy[thread];
    state_.target_policy.forward(w, ws_.policy_states.middleCols(first, count));
    ws_.target_mean.middleCols(first, count) = w.mean;
    ws_.target_stddev.middleCols(first, count) = w.stddev;
  });
}

void MpoLearner::evaluateTargetCritic(const Eigen::MatrixXf& next_observation) {
  const int batch = static_cast<int>(next_observation.cols()), n = config_.num_samples;
  ws_.q_samples.resize(n, batch);
  const CategoricalSupport& support = state_.target_critic.support();
  if (support.categorical()) ws_.next_distribution.resize(support.atoms, batch);
  const int widest = *std::max_element(config_.critic_layers.begin(), config_.critic_layers.end());
  const int chunk_columns = widest <= kNarrowCriticWidth ? kTargetChunkColumns : kWideTargetChunkColumns;
  const int chunk = std::max(1, chunk_columns / n);
  const int chunks = (batch + chunk - 1) / chunk;
  const int team = threads();
  if (static_cast<int>(ws_.target_critic.size()) < team) ws_.target_critic.resize(team);
  // Each chunk is one product per layer on one thread: the result is the same for any thread count.
  forEachChunk(chunks, team, [&](int c, int thread) {
    const int first = c * chunk, count = std::min(chunk, batch - first);
    const Eigen::MatrixXf& q = state_.target_critic.forwardSampled(
        ws_.target_critic[thread], next_observation.middleCols(first, count),
        ws_.sampled_actions.middleCols(static_cast<Eigen::Index>(first) * n, static_cast<Eigen::Index>(count) * n), n);
    if (!support.categorical()) {
      // q is 1 x count*N, state-major: exactly the N x count block of q_samples.
      std::copy(q.data(), q.data() + q.size(), ws_.q_samples.data() + static_cast<Eigen::Index>(first) * n);
      return;
    }
    // Categorical: q holds logits, atoms x count*N. The samples' expected values go to the E-step
    // and the mean of their distributions (the mixture over the sampled actions, as Acme's DMPO) to
    // the TD target.
    Critic<float>::Workspace& w = ws_.target_critic[thread];
    softmaxColumns<float>(w.probabilities, q);
    expectedValues<float>(w.values, w.probabilities, support);
    std::copy(w.values.data(), w.values.data() + w.values.size(),
              ws_.q_samples.data() + static_cast<Eigen::Index>(first) * n);
    for (int j = 0; j < count; ++j) {
      ws_.next_distribution.col(first + j) =
          w.probabilities.middleCols(static_cast<Eigen::Index>(j) * n, n).rowwise().mean();
    }
  });
}

void MpoLearner::fitCritic(const TransitionBatch& batch, MpoStatistics& stats) {
  State& s = state_;
  Workspace& ws = ws_;
  // Policy evaluation (on the mirrored transitions too when augmented, same targets).
  augmentation_.criticBatch(ws.critic_observations, ws.critic_actions, ws.critic_targets, batch.observation,
                            batch.action, ws.targets);
  const Eigen::MatrixXf& q = s.critic.forward(ws.critic, ws.critic_observations, ws.critic_actions);
  const CategoricalSupport& support = s.critic.support();
  if (support.categorical()) {
    // q holds logits: the loss is the cross-entropy to the projected target distribution (the
    // mirrored copies share the original's), q_mean the mean expected value.
    const int copies = augmentation_.copies();
    ws.critic_target_distribution.resize(support.atoms, ws.target_distribution.cols() * copies);
    for (int c = 0; c < copies; ++c) {
      ws.critic_target_distribution.middleCols(c * ws.target_distribution.cols(), ws.target_distribution.cols()) =
          ws.target_distribution;
    }
    softmaxColumns<float>(ws.critic.probabilities, q);
    expectedValues<float>(ws.critic.values, ws.critic.probabilities, support);
    stats.q_mean = ws.critic.values.mean();
    stats.critic_loss = categoricalCrossEntropy<float>(ws.grad_q, q, ws.critic_target_distribution);
    // Against the target clipped to the support, as the projection the critic learns clips it.
    ws.td_errors = ws.targets.cwiseMax(static_cast<float>(support.value_min)).cwiseMin(static_cast<float>(support.value_max)) -
                   ws.critic.values.row(0).head(batch.size()).transpose();
  } else {
    stats.q_mean = q.mean();
    stats.critic_loss = criticLoss<float>(ws.grad_q, q, ws.critic_targets);
    ws.td_errors = ws.targets - q.row(0).head(batch.size()).transpose();
  }
  // Prioritised draws: each column's gradient times its importance weight (the mirrored copies
  // take their original's): the critic's correction for the skewed draws, full at
  // importance_exponent 1 up to the batch's scale; the policy and dual steps see the skewed states.
  if (batch.weight.size() > 0) {
    for (Eigen::Index k = 0; k < ws.grad_q.cols(); ++k) ws.grad_q.col(k) *= batch.weight(k % batch.size());
  }
  ws.critic_gradient.setZero(s.critic.network().numParameters());
  s.critic.backward(ws.critic_gradient, ws.critic, ws.grad_q);
  stats.critic_gradient_norm = clipByGlobalNorm(ws.critic_gradient, config_.max_gradient_norm);
}

bool MpoLearner::improvePolicy(const TransitionBatch& batch, MpoStatistics& stats) {
  State& s = state_;
  Workspace& ws = ws_;
  const int n = config_.num_samples, act = config_.action_dim;
  // E-step, plus the action penalisation's own weights added to the weights.
  const Eigen::VectorXf duals = dualValues(s.duals);
  const EStepResult<float> e = eStep<float>(ws.weights, ws.q_samples, duals(kTemperature), config_.epsilon);
  EStepResult<float> penalty;
  if (config_.action_penalization) {
    actionPenaltyCosts<float>(ws.penalty_costs, ws.sampled_actions, n);
    penalty = eStep<float>(ws.penalty_weights, ws.penalty_costs, duals(kPenaltyTemperature), config_.epsilon_penalty);
    ws.weights += ws.penalty_weights;
  }

  // M-step on (mirrored) states with their samples and the shared weights.
  augmentation_.policySamples(ws.policy_actions, ws.policy_weights, ws.sampled_actions, ws.weights);
  s.policy.forward(ws.policy, ws.policy_states);
  const Eigen::VectorXf alpha_mean = duals.segment(kAlphaMean, act), alpha_stddev = duals.segment(kAlphaMean + act, act);
  const MStepResult<float> m =
      mStep<float>(ws.grad_mean, ws.grad_stddev, ws.policy.mean, ws.policy.stddev, ws.target_mean,
                   ws.target_stddev, ws.policy_actions, ws.policy_weights, alpha_mean, alpha_stddev,
                   config_.epsilonMeanPerDimension(), config_.epsilon_stddev);
  ws.policy_gradient.setZero(s.policy.network().numParameters());
  stats.mirror_loss = mirror_loss_.accumulate<float>(ws.policy_gradient, ws.grad_mean, ws.mirror_loss, s.policy,
                                                     ws.policy_states, ws.policy.mean);
  s.policy.backward(ws.policy_gradient, ws.policy, ws.policy_states, ws.grad_mean, ws.grad_stddev);
  stats.policy_gradient_norm = clipByGlobalNorm(ws.policy_gradient, config_.max_gradient_norm);

  // Dual gradients through softplus; the temperature duals' own losses have d/d eta = eps - KL.
  ws.dual_gradient.setZero(s.duals.size());
  ws.dual_gradient(kTemperature) = e.temperature_gradient * dualDerivative<float>(s.duals(kTemperature));
  if (config_.action_penalization) {
    ws.dual_gradient(kPenaltyTemperature) =
        penalty.temperature_gradient * dualDerivative<float>(s.duals(kPenaltyTemperature));
  }
  for (int d = 0; d < act; ++d) {
    ws.dual_gradient(kAlphaMean + d) = m.alpha_mean_gradient(d) * dualDerivative<float>(s.duals(kAlphaMean + d));
    ws.dual_gradient(kAlphaMean + act + d) =
        m.alpha_stddev_gradient(d) * dualDerivative<float>(s.duals(kAlphaMean + act + d));
  }

  stats.policy_loss = m.policy_loss;
  stats.kl_loss = m.kl_loss;
  stats.kl_mean = m.kl_mean.mean();
  stats.kl_stddev = m.kl_stddev.mean();
  stats.kl_e_step = e.kl;
  stats.penalty_kl = penalty.kl;
  stats.temperature = duals(kTemperature);
  stats.penalty_temperature = duals(kPenaltyTemperature);
  stats.alpha_mean = alpha_mean.mean();
  stats.alpha_stddev = alpha_stddev.mean();
  stats.mean_policy_stddev = ws.policy.stddev.mean();
  // The statistic on the batch's first kMirrorErrorStates next states (a uniform sample already):
  // the whole batch would cost ~6% of a default-size step for a number only averaged into the curve.
  const auto mirror_start = PhaseClock::now();
  const Eigen::Index mirror_states = std::min<Eigen::Index>(kMirrorErrorStates, batch.next_observation.cols());
  stats.policy_mirror_error =
      augmentation_.mirror()
          ? policyMirrorError(s.policy, ws.mirror, *augmentation_.mirror(), batch.next_observation.leftCols(mirror_states))
          : std::numeric_limits<float>::quiet_NaN();
  phase_times_.mirror_error += secondsSince(mirror_start);
  return std::isfinite(e.temperature_loss) && std::isfinite(penalty.temperature_loss);
}

MpoStatistics MpoLearner::update(const TransitionBatch& batch) {
  validateBatch(batch);
  State& s = state_;
  Workspace& ws = ws_;
  const int b = batch.size(), n = config_.num_samples, act = config_.action_dim;

  // Hard target copies every target_update_period applied steps, before the step (as Acme).
  if (s.steps % config_.target_update_period == 0) {
    s.target_policy.network().parameters() = s.policy.network().parameters();
    s.target_critic.network().parameters() = s.critic.network().parameters();
  }

  // The target policy at the M-step's states (s', and M_s s' when augmented).
  auto phase = PhaseClock::now();
  augmentation_.policyStates(ws.policy_states, batch.next_observation);
  evaluateTargetPolicy();
  phase_times_.target_policy += lap(&phase);

  // N actions per state from the target policy at s', state-major (column j * N + i).
  ws.noise.resize(act, static_cast<Eigen::Index>(n) * b);
  fillStandardNormal(ws.noise, s.learner_rng);
  ws.sampled_actions.resize(act, ws.noise.cols());
  for (int j = 0; j < b; ++j) {
    ws.sampled_actions.middleCols(static_cast<Eigen::Index>(j) * n, n) =
        (ws.noise.middleCols(static_cast<Eigen::Index>(j) * n, n).array().colwise() *
         ws.target_stddev.col(j).array())
            .colwise() +
        ws.target_mean.col(j).array();
  }

  phase_times_.sample_actions += lap(&phase);

  // One batch of target-critic values serves the TD targets and the E-step.
  evaluateTargetCritic(batch.next_observation);
  expectedSarsaTargets<float>(ws.targets, batch.reward, batch.discount, ws.q_samples);
  if (s.target_critic.support().categorical()) {
    categoricalProjection<float>(ws.target_distribution, ws.next_distribution, batch.reward, batch.discount,
                                 s.target_critic.support());
  }
  phase_times_.target_critic += lap(&phase);

  MpoStatistics stats;
  stats.mean_target = ws.targets.mean();
  // Policy evaluation and improvement share only the values above: with two threads they run side
  // by side, each product on one thread (no waiting inside Eigen's parallel products).
  bool temperatures_finite = true;
  std::exception_ptr failures[2];
#pragma omp parallel sections num_threads(threads())
  {
#pragma omp section
    {
      try {
        const auto start = PhaseClock::now();
        fitCritic(batch, stats);
        phase_times_.critic_fit += secondsSince(start);
      } catch (...) {
        failures[0] = std::current_exception();
      }
    }
#pragma omp section
    {
      try {
        const auto start = PhaseClock::now();
        temperatures_finite = improvePolicy(batch, stats);
        phase_times_.policy_improvement += secondsSince(start);
      } catch (...) {
        failures[1] = std::current_exception();
      }
    }
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  phase = PhaseClock::now();

  // A non-finite loss or gradient: refuse the step, keep every parameter and optimiser state.
  const bool finite = std::isfinite(stats.critic_loss) && std::isfinite(stats.policy_loss) &&
                      std::isfinite(stats.kl_loss) && temperatures_finite &&
                      std::isfinite(stats.critic_gradient_norm) && std::isfinite(stats.policy_gradient_norm) &&
                      ws.dual_gradient.allFinite();
  if (!finite) {
    ++s.skipped_updates;
    stats.skipped = true;
  } else {
    const AdamSettings policy_adam{config_.policy_learning_rate, config_.adam_beta1, config_.adam_beta2,
                                   config_.adam_epsilon};
    const AdamSettings critic_adam{config_.critic_learning_rate, config_.adam_beta1, config_.adam_beta2,
                                   config_.adam_epsilon};
    const AdamSettings dual_adam{config_.dual_learning_rate, config_.adam_beta1, config_.adam_beta2,
                                 config_.adam_epsilon};
    adamStep(s.policy.network().parameters(), s.policy_adam, ws.policy_gradient, policy_adam);
    adamStep(s.critic.network().parameters(), s.critic_adam, ws.critic_gradient, critic_adam);
    adamStep(s.duals, s.dual_adam, ws.dual_gradient, dual_adam);
    s.duals = s.duals.cwiseMax(config_.dual_floor);
    ++s.steps;
    // Periodic resets after the step taken from a multiple of reset_period, so once per multiple
    // (a refused step retries) and after that step's target copy. The targets are not reset: they
    // keep the old function until the next copy (up to target_update_period steps), so that the TD
    // targets and the E-step's values do not jump to a fresh network's ~0. The policy's output
    // layer afresh puts its mean near 0 and its stddev back at init_stddev, as the resets of SAC's
    // actor do: exploration starts again.
    if (resetFollowsStep(s.steps - 1, config_.reset_period)) {
      resetLastLayers(s.policy.network(), s.policy_adam, s.learner_rng, config_.reset_layers, config_.init_scale,
                      config_.output_init_scale);
      resetLastLayers(s.critic.network(), s.critic_adam, s.learner_rng, config_.reset_layers, config_.init_scale,
                      config_.output_init_scale);
      stats.reset = true;
    }
  }
  phase_times_.adam += lap(&phase);
  ++phase_times_.updates;
  stats.steps = s.steps;
  stats.skipped_updates = s.skipped_updates;
  return stats;
}

float MpoLearner::mirrorError(const Eigen::MatrixXf& observations, const MpoMirror& mirror) const {
  requireFinite("MpoLearner::mirrorError", "observations", observations, config_.observation_dim,
                observations.cols());
  return policyMirrorError(state_.policy, ws_.mirror, mirror, observations);
}

}  // namespace quadruped_mpo
