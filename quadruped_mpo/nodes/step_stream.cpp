#include "step_stream.h"

#include <algorithm>

namespace quadruped_mpo_node {

const char* toString(StepVerdict verdict) {
  switch (verdict) {
    case StepVerdict::kStale: return "stale";
    case StepVerdict::kFirst: return "first";
    case StepVerdict::kNext: return "next";
    case StepVerdict::kBroken: return "broken";
    case StepVerdict::kRestarted: return "restarted";
  }
  return "?";
}

StepVerdict StepStream::accept(std::uint64_t session, std::uint64_t episode_id, std::uint32_t step_index, bool first,
                               bool last) {
  // Another session: the sim restarted under us, and its ids mean nothing next to the old ones.
  if (has_session_ && session != session_) {
    beginSession(session);
    ++restarts_;
    floor_ = episode_id + 1;  // this step is not the learner's to take: it resets the sim
    return StepVerdict::kRestarted;
  }
  if (!has_session_) beginSession(session);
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

bool StepStream::skipBefore(std::uint64_t session, std::uint64_t episode_id) {
  const bool restarted = has_session_ && session != session_;
  if (restarted) ++restarts_;
  if (!has_session_ || restarted) beginSession(session);
  floor_ = std::max(floor_, episode_id);
  return restarted;
}

void StepStream::beginSession(std::uint64_t session) {
  has_session_ = true;
  session_ = session;
  has_step_ = false;
  in_episode_ = false;
  floor_ = 0;
}

}  // namespace quadruped_mpo_node
