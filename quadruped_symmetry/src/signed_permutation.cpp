#include "quadruped_symmetry/signed_permutation.h"

#include <stdexcept>
#include <string>

namespace quadruped_symmetry {

SignedPermutation::SignedPermutation(std::vector<int> perm, std::vector<int> sign)
    : perm_(std::move(perm)), sign_(std::move(sign)) {
  // Sizes agree.
  if (perm_.size() != sign_.size()) {
    throw std::invalid_argument("signed permutation: " + std::to_string(perm_.size()) +
                                " permutation entries but " + std::to_string(sign_.size()) + " signs");
  }
  // Each index in range and used once; each sign +-1.
  std::vector<int> used(perm_.size(), -1);
  for (std::size_t i = 0; i < perm_.size(); ++i) {
    const int p = perm_[i];
    if (p < 0 || p >= static_cast<int>(perm_.size())) {
      throw std::invalid_argument("signed permutation: entry " + std::to_string(i) + " points to " +
                                  std::to_string(p) + ", outside 0.." + std::to_string(perm_.size() - 1));
    }
    if (used[p] >= 0) {
      throw std::invalid_argument("signed permutation: entries " + std::to_string(used[p]) + " and " +
                                  std::to_string(i) + " both take input " + std::to_string(p));
    }
    used[p] = static_cast<int>(i);
    if (sign_[i] != 1 && sign_[i] != -1) {
      throw std::invalid_argument("signed permutation: sign of entry " + std::to_string(i) + " is " +
                                  std::to_string(sign_[i]) + ", not +1 or -1");
    }
  }
  sign_float_.assign(sign_.begin(), sign_.end());
}

SignedPermutation SignedPermutation::identity(int n) {
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  return SignedPermutation(std::move(perm), std::vector<int>(n, 1));
}

bool SignedPermutation::isInvolution() const {
  // Twice: out[i] = sign[i] * sign[perm[i]] * in[perm[perm[i]]] must be in[i].
  for (std::size_t i = 0; i < perm_.size(); ++i) {
    if (perm_[perm_[i]] != static_cast<int>(i) || sign_[i] * sign_[perm_[i]] != 1) return false;
  }
  return true;
}

void SignedPermutation::apply(float* out, const float* in) const {
  for (std::size_t i = 0; i < perm_.size(); ++i) out[i] = sign_float_[i] * in[perm_[i]];
}

void SignedPermutation::apply(double* out, const double* in) const {
  for (std::size_t i = 0; i < perm_.size(); ++i) out[i] = sign_[i] * in[perm_[i]];
}

Eigen::VectorXf SignedPermutation::apply(const Eigen::VectorXf& in) const {
  if (in.size() != size()) {
    throw std::invalid_argument("signed permutation of size " + std::to_string(size()) +
                                " applied to a vector of size " + std::to_string(in.size()));
  }
  Eigen::VectorXf out(in.size());
  apply(out.data(), in.data());
  return out;
}

Eigen::VectorXd SignedPermutation::apply(const Eigen::VectorXd& in) const {
  if (in.size() != size()) {
    throw std::invalid_argument("signed permutation of size " + std::to_string(size()) +
                                " applied to a vector of size " + std::to_string(in.size()));
  }
  Eigen::VectorXd out(in.size());
  apply(out.data(), in.data());
  return out;
}

void SignedPermutation::applyToColumns(Eigen::MatrixXf& out, const Eigen::MatrixXf& in) const {
  if (in.rows() != size()) {
    throw std::invalid_argument("signed permutation of size " + std::to_string(size()) +
                                " applied to a batch of " + std::to_string(in.rows()) + " rows");
  }
  out.resize(in.rows(), in.cols());
  // Column-major: each column is one sample, permuted in place of a gather per element.
  for (Eigen::Index c = 0; c < in.cols(); ++c) apply(out.col(c).data(), in.col(c).data());
}

}  // namespace quadruped_symmetry
