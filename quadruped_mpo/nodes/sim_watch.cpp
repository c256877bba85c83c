#include "sim_watch.h"

#include <algorithm>
#include <sstream>

namespace quadruped_mpo_node {

void SimWatch::answered(double now) {
  awaiting_ = true;
  resent_once_ = false;
  answered_at_ = now;
}

SimWatch::Check SimWatch::check(double now, double timeout) {
  if (!awaiting_ || timeout <= 0 || now - answered_at_ < timeout) return Check::kFine;
  if (!resent_once_) {
    resent_once_ = true;
    answered_at_ = now;
    ++resent_;
    return Check::kResend;
  }
  awaiting_ = false;
  ++timeouts_;
  beginOutage(now);
  return Check::kGiveUp;
}

void SimWatch::resetFailed(double now) {
  awaiting_ = false;
  failed_at_ = now;
  ++failed_resets_;
  beginOutage(now);
  ++outage_failed_resets_;
}

bool SimWatch::resetDue(double now, double retry) const {
  return !in_outage_ || outage_failed_resets_ == 0 || now - failed_at_ >= retry;
}

double SimWatch::resetWorked(double now) {
  awaiting_ = false;
  if (!in_outage_) return -1.0;
  in_outage_ = false;
  ++outages_;
  const double length = std::max(0.0, now - outage_start_);
  longest_outage_ = std::max(longest_outage_, length);
  return length;
}

void SimWatch::beginOutage(double now) {
  if (in_outage_) return;
  in_outage_ = true;
  outage_start_ = now;
  outage_failed_resets_ = 0;
}

void SimFaults::add(const SimWatch& watch, const StepStream& stream) {
  timeouts += watch.timeouts();
  resent_answers += watch.resentAnswers();
  failed_resets += watch.failedResets();
  outages += watch.outages();
  longest_outage_s = std::max(longest_outage_s, watch.longestOutage());
  restarts += stream.restarts();
  broken_episodes += stream.brokenEpisodes();
}

std::vector<std::pair<std::string, std::string>> SimFaults::doneLines() const {
  std::ostringstream longest;
  longest << longest_outage_s;
  return {{"sim_timeouts", std::to_string(timeouts)},
          {"sim_resent_answers", std::to_string(resent_answers)},
          {"sim_failed_resets", std::to_string(failed_resets)},
          {"sim_outages", std::to_string(outages)},
          {"sim_longest_outage_s", longest.str()},
          {"sim_restarts", std::to_string(restarts)},
          {"sim_broken_episodes", std::to_string(broken_episodes)}};
}

}  // namespace quadruped_mpo_node
