// libFuzzer target: arbitrary bytes as a policy file (policy_file.h). The reader must refuse a bad
// file with std::runtime_error naming it, or read it; a file it reads must give a policy that acts
// and must write and read back to the same fields. A crash, a sanitizer report, a hang or a broken
// round trip is a bug. Built as a fuzzer with -DQUADRUPED_FUZZ=ON (launch_scripts/scripts/fuzz.sh)
// and replayed over its corpus by test_fuzz_policy_file_corpus in the normal suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/experiment/policy_file.h"

namespace {

// An oracle failure: abort so that libFuzzer (and the corpus test) reports it with the input.
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_policy_file: invariant violated: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  quadruped_mpo::PolicyFile file;
  try {
    file = quadruped_mpo::readPolicyFileBytes(bytes, "fuzz input");
  } catch (const std::runtime_error&) {
    return 0;  // refused by name: what a bad file must get
  }
  // A file that reads acts, and writes back to a file that reads to the same fields.
  const quadruped_mpo::GaussianPolicy<float> policy = quadruped_mpo::policyOf(file);
  quadruped_mpo::GaussianPolicy<float>::Workspace ws;
  policy.forward(ws, Eigen::VectorXf::Zero(file.observation_dim));
  require(ws.mean.rows() == file.action_dim && ws.mean.cols() == 1, "the mean has the action's size");
  const quadruped_mpo::PolicyFile again =
      quadruped_mpo::readPolicyFileBytes(quadruped_mpo::policyFileBytes(file), "round trip");
  require(again.parameters == file.parameters && again.policy_layers == file.policy_layers &&
              again.observation_names == file.observation_names && again.action_low == file.action_low &&
              again.action_mirror_permutation == file.action_mirror_permutation &&
              again.symmetrised == file.symmetrised && again.task == file.task,
          "a file read writes back to the same fields");
  return 0;
}
