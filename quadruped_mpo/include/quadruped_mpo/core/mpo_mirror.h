// The sagittal mirror on the learner's vectors, apart from the extensions that use it
// (mirror_augmentation.h, mirror_loss.h, equivariant_networks.h), so that the networks can hold one.
#pragma once

#include "quadruped_symmetry/signed_permutation.h"

namespace quadruped_mpo {

// From quadruped_symmetry, e.g. SagittalMirror's observation and action members.
struct MpoMirror {
  quadruped_symmetry::SignedPermutation observation;
  quadruped_symmetry::SignedPermutation action;
};

}  // namespace quadruped_mpo
