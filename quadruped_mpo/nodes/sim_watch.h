// How one sim answers the learner: the lockstep handshake's deadline and the outages of the sim.
// After an answer (an action) the learner awaits the sim's next step; without one for `timeout`
// seconds the answer is sent again once, and after as long again the sim's episode is given up
// (the learner resets it: its episode ends there as interrupted). An outage runs from such a give-up
// or a failed reset to the next reset that works; its length and the failed resets in it are what
// the learner says when the sim is back. ROS-free: times are wall seconds the caller passes in.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "step_stream.h"

namespace quadruped_mpo_node {

class SimWatch {
 public:
  enum class Check {
    kFine,    // nothing awaited, or still within the timeout
    kResend,  // the timeout passed once: send the answer again
    kGiveUp,  // twice: the sim's episode is given up (an outage begins unless one runs)
  };

  // An answer went out at now: a step is awaited.
  void answered(double now);
  // A step of the sim arrived: nothing is awaited any more.
  void stepped() { awaiting_ = false; }
  // What the deadline says at now (timeout <= 0: never anything but kFine).
  Check check(double now, double timeout);

  // A reset failed at now (the sim unreachable or gone): an outage begins unless one runs.
  void resetFailed(double now);
  // Whether a reset may be tried at now: always outside an outage; in one, retry seconds after
  // the last failed reset (an unreachable host is asked a few times a second, not at every tick).
  bool resetDue(double now, double retry) const;
  // A reset worked at now: the length in seconds of the outage it ends, or a negative number when
  // none ran.
  double resetWorked(double now);

  // An answer went out and no step came since (nor a give-up or a reset).
  bool awaiting() const { return awaiting_; }
  bool inOutage() const { return in_outage_; }
  // When the running outage began (meaningful while inOutage()).
  double outageStart() const { return outage_start_; }
  // The failed resets of the running outage (or of the last one, after it ended).
  std::uint64_t outageFailedResets() const { return outage_failed_resets_; }

  std::uint64_t resentAnswers() const { return resent_; }
  std::uint64_t timeouts() const { return timeouts_; }  // episodes given up for want of a step
  std::uint64_t failedResets() const { return failed_resets_; }
  std::uint64_t outages() const { return outages_; }  // ended ones
  double longestOutage() const { return longest_outage_; }

 private:
  void beginOutage(double now);

  bool awaiting_ = false;
  bool resent_once_ = false;
  double answered_at_ = 0;
  bool in_outage_ = false;
  double outage_start_ = 0;
  double failed_at_ = 0;
  std::uint64_t outage_failed_resets_ = 0;
  std::uint64_t resent_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t failed_resets_ = 0;
  std::uint64_t outages_ = 0;
  double longest_outage_ = 0;
};

// The faults of the learner's sims, summed over them: what its statistics message and done marker
// say of lost, unreachable and restarted sims.
struct SimFaults {
  std::uint64_t timeouts = 0;         // episodes given up for want of a step (SimWatch::kGiveUp)
  std::uint64_t resent_answers = 0;
  std::uint64_t failed_resets = 0;
  std::uint64_t outages = 0;          // ended ones: the sim answered a reset again
  double longest_outage_s = 0;
  std::uint64_t restarts = 0;         // new sim processes (StepStream::restarts)
  std::uint64_t broken_episodes = 0;  // episodes cut at a gap in the steps (StepStream::brokenEpisodes)

  void add(const SimWatch& watch, const StepStream& stream);
  // The done marker's "key=value" lines: sim_timeouts, sim_resent_answers, sim_failed_resets,
  // sim_outages, sim_longest_outage_s, sim_restarts, sim_broken_episodes.
  std::vector<std::pair<std::string, std::string>> doneLines() const;
};

}  // namespace quadruped_mpo_node
