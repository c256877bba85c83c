// Which of one sim's EnvSteps the learner hands to the agent: every step once, in order, and never
// two episodes joined into one transition. ROS-free (the node's decisions, unit-tested).
#pragma once

#include <cstdint>

namespace quadruped_mpo_node {

enum class StepVerdict {
  kStale,   // already handled, or older than what was handled (a duplicate, an episode before a reset): ignore
  kFirst,   // opens an episode
  kNext,    // the step right after the last one handled, in the same episode
  kBroken,  // neither: a gap in step_index, or a non-first step of an episode the learner never opened.
            // That episode ends here; its later steps are stale; the learner needs a new first step.
  kRestarted,  // another session: the sim was restarted, its episode ids count afresh. Whatever ran
               // is over; the stream starts again at the next first step of the new session.
};

const char* toString(StepVerdict verdict);

class StepStream {
 public:
  // Classifies a step by its EnvStep header fields and records it unless it is stale.
  StepVerdict accept(std::uint64_t session, std::uint64_t episode_id, std::uint32_t step_index, bool first, bool last);

  // After a reset that opened episode_id of session: steps of earlier episodes (and of any other
  // session) are stale from now on. True when session replaces another one the stream had: the
  // sim restarted before its new process sent a step (counted in restarts()).
  bool skipBefore(std::uint64_t session, std::uint64_t episode_id);

  // An episode is open (its first step handled, its last one not yet).
  bool inEpisode() const { return in_episode_; }
  std::uint64_t brokenEpisodes() const { return broken_; }
  std::uint64_t staleSteps() const { return stale_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  // Starts the stream afresh in session (what a new sim process sends).
  void beginSession(std::uint64_t session);

  bool has_session_ = false;
  std::uint64_t session_ = 0;
  bool has_step_ = false;
  std::uint64_t episode_id_ = 0;  // of the last step handled
  std::uint32_t step_index_ = 0;
  bool in_episode_ = false;
  std::uint64_t floor_ = 0;       // episodes below this are stale
  std::uint64_t broken_ = 0;
  std::uint64_t stale_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace quadruped_mpo_node
