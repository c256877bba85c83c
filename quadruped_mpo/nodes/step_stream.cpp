#include "step_stream.h"

#include <algorithm>

namespace quadruped_mpo_node {

const char* toString(StepVerdict verdict) {
  switch (verdict) {
    case StepVerdict::kStale: return "stale";
    case StepVerdict::kFirst: return "first";
    case StepVerdict::kNext: return "next";
    case StepVerdict::kBroken: return "broken";
  }
  return "?";
}

StepVerdict StepStream::accept(std::uint64_t episode_id, std::uint32_t step_index, bool first, bool last) {
  // Older than the floor or than the last step handled: a duplicate or a leftover.
  const bool older = episode_id < floor_ ||
                     (has_step_ && (episode_id < episode_id_ || (episode_id == episode_id_ && step_index <= step_index_)));
  if (older) {
    ++stale_;
    return StepVerdict::kStale;
  }
  if (first) {
    has_step_ = true;
    episode_id_ = episode_id;
    step_index_ = step_index;
    in_episode_ = !last;
    return StepVerdict::kFirst;
  }
  if (in_episode_ && episode_id == episode_id_ && step_index == step_index_ + 1) {
    step_index_ = step_index;
    in_episode_ = !last;
    return StepVerdict::kNext;
  }
  // A step missing before this one, or an episode whose start we never saw: cut it off entirely.
  ++broken_;
  in_episode_ = false;
  floor_ = std::max(floor_, episode_id + 1);
  return StepVerdict::kBroken;
}

void StepStream::skipBefore(std::uint64_t episode_id) { floor_ = std::max(floor_, episode_id); }

}  // namespace quadruped_mpo_node
