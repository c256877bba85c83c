// Every hyper-parameter of the MPO learner with the project's default: DeepMind Acme's MPO for the
// control suite (shared/reference/mpo.md) except where the ablation on walk picked otherwise
// (quadruped_mpo/doc/learning.md): networks, learning rate, mean KL bound, target period.
// The paper's own settings are the preset "paper" (presets.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_mpo {

// The ways of teaching the learner its symmetry: plain MPO; the paper's mirrored data
// (augmented: mirror_augmentation.h); a penalty mirror_loss_weight * E||mu(M_s s) - M_a mu(s)||^2
// on the M-step (mirror_loss: mirror_loss.h); policy and critic symmetric by construction
// (equivariant: equivariant_networks.h). One at a time: the combinations are not conditions of
// the study, and some are redundant (mirrored data changes nothing for an invariant critic).
enum class Condition { kNormal, kAugmented, kMirrorLoss, kEquivariant };

// Parses "normal", "augmented", "mirror_loss" or "equivariant"; throws std::invalid_argument
// naming the bad value.
Condition parseCondition(const std::string& name);
const char* toString(Condition condition);

struct MpoConfig {
  // Problem sizes: the quadruped's observation (observation_layout.h) and its 12 joints.
  int observation_dim = 78;
  int action_dim = 12;

  // Networks: first layer Linear -> LayerNorm -> tanh, the others Linear -> ELU.
  // 64-64 / 128-128: a step ~15x cheaper than the reference 256-256-256 / 512-512-256.
  std::vector<int> policy_layers{64, 64};
  std::vector<int> critic_layers{128, 128};
  // A LayerNorm in every hidden layer of the critic, as SimBa's and BRO's critics (not only the
  // first, as Acme's LayerNormMLP): what lets high update ratios work in the literature.
  bool critic_layer_norm = false;
  // A categorical critic (Acme's DMPO; categorical_critic.h) with critic_atoms >= 2 atoms (Acme:
  // 51) evenly spaced on [critic_value_min, critic_value_max]; 0 or 1: the scalar critic. Rewards
  // per step are in [0, 1] and the discount 0.99, so every Q is in [0, 100]: the default support is
  // that range exactly, no atom wasted on values no return has (mass beyond the ends is clipped to them).
  int critic_atoms = 0;
  float critic_value_min = 0.0f;
  float critic_value_max = 100.0f;
  // Every network input observation s becomes clip((s - mean) / sqrt(var + 1e-4), -10, 10) with
  // the mean and variance of the observations in the replay (SimBa's RSNorm, symmetrised in the
  // mirrored conditions): observation_normalizer.h. The normaliser travels with checkpoints and
  // exported policies.
  bool observation_normalization = false;
  // Hidden weights: uniform variance scaling, variance init_scale / fan_out (Acme's LayerNormMLP).
  float init_scale = 0.333f;
  // Output weights: uniform variance scaling, variance output_init_scale / fan_in (Acme's heads).
  float output_init_scale = 1e-4f;
  // Gaussian head: stddev = softplus(x) * init_stddev / softplus(0) + min_stddev.
  float init_stddev = 0.7f;
  float min_stddev = 1e-6f;

  // E-step and M-step.
  int num_samples = 20;            // N actions per state from the target policy
  float epsilon = 0.1f;            // E-step KL bound
  // M-step mean KL bound of each action dimension (Acme's control-suite JAX baseline's 1e-2; its
  // agent default is 2.5e-3, the preset "paper").
  float epsilon_mean = 1e-2f;
  // Per-dimension constraints compare each dimension's KL with epsilon_mean / action_dim when
  // true, with epsilon_mean itself otherwise (as Acme's code does).
  bool divide_epsilon_mean_by_action_dim = false;
  float epsilon_stddev = 1e-6f;    // M-step stddev KL bound (per dimension)
  bool action_penalization = true;
  float epsilon_penalty = 1e-3f;   // bound of the action-penalisation E-step
  // Initial raw duals, mapped through softplus(x) + 1e-8: eta, alpha_mean, alpha_stddev.
  float init_log_temperature = 10.0f;
  float init_log_alpha_mean = 10.0f;
  float init_log_alpha_stddev = 1000.0f;
  float dual_floor = -18.0f;       // raw duals are clamped from below after each step

  // Optimisation.
  float policy_learning_rate = 3e-4f;  // Acme: 1e-4
  float critic_learning_rate = 3e-4f;
  float dual_learning_rate = 1e-2f;
  float adam_beta1 = 0.9f;
  float adam_beta2 = 0.999f;
  float adam_epsilon = 1e-8f;
  float max_gradient_norm = 40.0f;   // global norm, policy and critic separately
  int target_update_period = 100;    // learner steps between hard target copies (Acme; the paper 250)
  // Periodic resets (network_reset.h; Nikishin et al. 2022): every reset_period gradient steps the
  // last reset_layers linear layers of the online policy and critic are drawn afresh. 0: never.
  int reset_period = 0;
  int reset_layers = 1;  // 1: the output layer; 2: and the last hidden layer; at most the layers
  int batch_size = 256;

  // Data: what the replay and the actor loop use (the learner reads the discount from the batch).
  float discount = 0.99f;
  int n_step = 5;
  int replay_size = 1000000;
  int min_replay_size = 1000;
  // Prioritised replay (replay_buffer.h; Schaul et al. 2016): draws in proportion to
  // (|TD error| + 1e-3)^priority_exponent, the critic's gradient weighted by
  // (N P(i))^-importance_exponent over the batch's largest. 0: uniform replay.
  float priority_exponent = 0.0f;
  float importance_exponent = 0.4f;
  // Not a setting, and not read by the learner: the fingerprint of every checkpoint lists it
  // (describe()), so it stays, at the value those checkpoints hold. The update ratio is
  // AgentConfig::learner_steps_per_env_step.
  float samples_per_insert = 128.0f;

  std::uint64_t seed = 0;
  // The way of teaching the learner its symmetry (Condition above; each but kNormal needs a mirror at
  // construction).
  Condition condition = Condition::kNormal;
  // Not tuned: 1 puts the penalty's gradient on the scale of the M-step's at the initial stddev
  // (0.7); the comparison on walk is to sweep it. Read only by the mirror_loss condition.
  float mirror_loss_weight = 1.0f;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;

  // Per-dimension mean KL bound as the loss uses it.
  float epsilonMeanPerDimension() const;
};

// A text listing of every field, one "name=value" per line (logs, checkpoint fingerprints).
std::string describe(const MpoConfig& config);

}  // namespace quadruped_mpo
