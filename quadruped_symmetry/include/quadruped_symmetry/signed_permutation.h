// A signed permutation of a vector: out[i] = sign[i] * in[perm[i]]. The sagittal mirror of the
// quadruped's observations and actions is one of these each (see sagittal_mirror.h).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace quadruped_symmetry {

class SignedPermutation {
 public:
  SignedPermutation() = default;

  // Validates that perm is a permutation of 0..n-1 and every sign is +1 or -1;
  // throws std::invalid_argument saying which entry is wrong.
  SignedPermutation(std::vector<int> perm, std::vector<int> sign);

  // The identity of size n.
  static SignedPermutation identity(int n);

  int size() const { return static_cast<int>(perm_.size()); }
  const std::vector<int>& perm() const { return perm_; }
  const std::vector<int>& sign() const { return sign_; }

  // True when applying the map twice gives back the input.
  bool isInvolution() const;

  // out[i] = sign[i] * in[perm[i]] for i < size(); out and in must not overlap.
  void apply(float* out, const float* in) const;
  void apply(double* out, const double* in) const;

  // The mirror of one vector (size must match: std::invalid_argument otherwise).
  Eigen::VectorXf apply(const Eigen::VectorXf& in) const;
  Eigen::VectorXd apply(const Eigen::VectorXd& in) const;

  // Batches hold one sample per column (size() x B): out.row(i) = sign[i] * in.row(perm[i]).
  // out is resized; it must not alias in.
  void applyToColumns(Eigen::MatrixXf& out, const Eigen::MatrixXf& in) const;

 private:
  std::vector<int> perm_;
  std::vector<int> sign_;
  std::vector<float> sign_float_;
};

}  // namespace quadruped_symmetry
