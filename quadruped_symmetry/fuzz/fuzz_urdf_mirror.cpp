// libFuzzer target: arbitrary bytes as URDF XML -> the joint mirror and the Move environment's full
// sagittal mirror. A refusal (any std::exception) is the right answer to a bad URDF; a crash, a
// sanitizer report, a hang or a mirror that is not a valid involution is a bug. Built as a fuzzer
// with -DQUADRUPED_FUZZ=ON (launch_scripts/scripts/fuzz.sh) and replayed over its corpus by
// test_fuzz_urdf_mirror_corpus in the normal suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "quadruped_sim/move_env.h"
#include "quadruped_symmetry/joint_mirror.h"
#include "quadruped_symmetry/move_mirror.h"
#include "quadruped_symmetry/sagittal_mirror.h"
#include "quadruped_symmetry/urdf_joints.h"

namespace {

// An oracle failure: abort so that libFuzzer (and the corpus test) reports it with the input.
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_urdf_mirror: invariant violated: %s\n", what);
    std::abort();
  }
}

// The joint mirror must be a signed involution on the movable joints.
void checkJointMirror(const quadruped_symmetry::JointMirror& mirror) {
  const int n = mirror.size();
  require(static_cast<int>(mirror.counterpart.size()) == n && static_cast<int>(mirror.sign.size()) == n,
          "joint mirror sizes");
  for (int i = 0; i < n; ++i) {
    const int j = mirror.counterpart[i];
    require(j >= 0 && j < n, "counterpart index in range");
    require(mirror.counterpart[j] == i, "counterpart of the counterpart is the joint");
    require(mirror.sign[i] == 1 || mirror.sign[i] == -1, "sign is +1 or -1");
    require(mirror.sign[j] == mirror.sign[i], "a pair shares its sign");
    require(mirror.index(mirror.names[i]) == i, "index() finds the joint");
  }
}

// The environment is loaded once: the fuzzed part is the URDF, not the MJCF.
const quadruped_sim::MoveEnv& environment() {
  static const quadruped_sim::MoveEnv env{quadruped_sim::MoveEnvConfig{}};
  return env;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  // The joint layer alone: parse, derive, check.
  try {
    const quadruped_symmetry::RobotJoints robot = quadruped_symmetry::loadUrdfString(xml, "", "fuzz input");
    checkJointMirror(quadruped_symmetry::deriveJointMirror(robot));
  } catch (const std::exception&) {
    // A refusal with a message is what bad input should get.
  }
  // The whole derivation against the Move layout, as the symmetry and learner nodes run it.
  try {
    const quadruped_symmetry::SagittalMirror mirror =
        quadruped_symmetry::deriveMoveMirrorFromUrdfString(environment(), xml, "fuzz input");
    require(mirror.observation.size() == quadruped_sim::MoveEnv::kObservationSize, "observation map size");
    require(mirror.action.size() == quadruped_sim::MoveEnv::kActionSize, "action map size");
    require(mirror.observation.isInvolution() && mirror.action.isInvolution() && mirror.joints.isInvolution(),
            "maps are involutions");
    require(!quadruped_symmetry::toJson(mirror).empty(), "JSON of the map");
  } catch (const std::exception&) {
  }
  return 0;
}
