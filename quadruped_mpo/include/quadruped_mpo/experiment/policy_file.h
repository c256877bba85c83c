// A trained policy alone, in a small file a robot can load without the suite: the policy network's
// weights, the observation and action layout with names, the action mapping, the sagittal mirror,
// a format version and a CRC-32 (quadruped_mpo/doc/policy_file.md documents the format; the
// numpy reader scripts/read_policy.py computes the same mean action).
//
// Layout (little-endian): magic "QMPOPOLF", u32 format version, u32 header length H, H bytes of
// header text ("key=value" lines, PolicyFile's fields), u64 parameter count P, P float32 (the
// network's flat parameters, Mlp's layout), u32 CRC-32 of every byte before it.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mpo_mirror.h"

namespace quadruped_mpo {

struct PolicyFile {
  static constexpr std::uint32_t kVersion = 1;

  // The network: observation -> Linear -> LayerNorm -> tanh -> (Linear -> ELU)* -> Linear, whose
  // 2 * action_dim outputs are the mean and the stddev pre-activation x, stddev = softplus(x) *
  // init_stddev / softplus(0) + min_stddev. symmetrised: the equivariant condition's policy, mean
  // (f(s) + M_a f(M_s s)) / 2.
  int observation_dim = 0;
  int action_dim = 0;
  std::vector<int> policy_layers;
  float init_stddev = 0;
  float min_stddev = 0;
  bool symmetrised = false;
  Eigen::VectorXf parameters;
  // observation_normalization: the network's input is clip((s - observation_shift) *
  // observation_scale, -10, 10), inside the symmetrisation. Empty (the header keys absent): s.
  std::vector<float> observation_shift, observation_scale;
  // Environment steps each mean action is held for (the run's action_repeat); the header key is
  // written only when it is not 1, and its absence reads as 1.
  int action_repeat = 1;

  // What the numbers are: one name per observation entry (block.source.kind.component) and per
  // action entry (the actuator), how an action reaches the actuators (canonical: [-1, 1] onto
  // [action_low, action_high]; raw: clipped to it), and the mirror (out[i] = sign[i] in[perm[i]]).
  std::vector<std::string> observation_names, action_names;
  std::string action_space;
  std::vector<double> action_low, action_high;
  std::vector<int> observation_mirror_permutation, observation_mirror_signs;
  std::vector<int> action_mirror_permutation, action_mirror_signs;

  // Where it came from.
  std::string task, condition;
  std::int64_t environment_steps = 0, gradient_steps = 0;
};

// The file's bytes and back. readPolicyFileBytes throws std::runtime_error naming `name` and what is
// wrong: truncated, not a policy file (magic), another version, corrupt (CRC-32), a header that does
// not parse or is missing a key, sizes that disagree with each other or with the parameter count.
std::string policyFileBytes(const PolicyFile& file);
PolicyFile readPolicyFileBytes(const std::string& bytes, const std::string& name);

// The same through a file, written atomically; read names the path.
void writePolicyFile(const std::string& path, const PolicyFile& file);
PolicyFile readPolicyFile(const std::string& path);
// Whether path starts as a policy file does (its magic): the tools' way to tell it from a checkpoint.
bool isPolicyFile(const std::string& path);

// The policy the file describes (with its mirror when symmetrised).
GaussianPolicy<float> policyOf(const PolicyFile& file);
MpoMirror mirrorOf(const PolicyFile& file);

}  // namespace quadruped_mpo
