#include "episode_turns.h"

#include <algorithm>

namespace quadruped_mpo_node {

bool EpisodeTurns::request(int sim) {
  if (owner_ < 0 || owner_ == sim) {
    owner_ = sim;
    withdraw(sim);
    return true;
  }
  if (!waiting(sim)) queue_.push_back(sim);
  return false;
}

int EpisodeTurns::release() {
  owner_ = -1;
  if (queue_.empty()) return -1;
  owner_ = queue_.front();
  queue_.pop_front();
  return owner_;
}

void EpisodeTurns::withdraw(int sim) { queue_.erase(std::remove(queue_.begin(), queue_.end(), sim), queue_.end()); }

bool EpisodeTurns::waiting(int sim) const { return std::find(queue_.begin(), queue_.end(), sim) != queue_.end(); }

}  // namespace quadruped_mpo_node
