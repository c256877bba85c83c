#include "quadruped_sim/divergence.h"

#include <cmath>
#include <string>

namespace quadruped_sim {
namespace {

// The warnings that mean the physics can no longer be trusted (MuJoCo resets the state on bad qpos,
// qvel or qacc, so a finite state alone would hide them).
struct WatchedWarning {
  int id;
  const char* what;
};
constexpr WatchedWarning kWatched[] = {
    {mjWARN_BADQPOS, "bad qpos (NaN, Inf or huge value), MuJoCo reset the state"},
    {mjWARN_BADQVEL, "bad qvel (NaN, Inf or huge value), MuJoCo reset the state"},
    {mjWARN_BADQACC, "bad qacc (NaN, Inf or huge value), MuJoCo reset the state"},
    {mjWARN_CONTACTFULL, "contact buffer full"},
    {mjWARN_CNSTRFULL, "constraint buffer full"},
};

// Names the first non-finite entry of values, or returns empty.
std::string firstNonFinite(const char* name, const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(values[i]);
  }
  return std::string();
}

}  // namespace

void clearInstabilityWarnings(mjData* d) {
  for (const WatchedWarning& w : kWatched) d->warning[w.id].number = 0;
}

std::string checkDivergence(const mjModel* m, const mjData* d) {
  // MuJoCo's own verdict first: it also explains a state that was reset to finite values.
  for (const WatchedWarning& w : kWatched) {
    if (d->warning[w.id].number > 0) {
      return std::string(w.what) + " (index " + std::to_string(d->warning[w.id].lastinfo) + ")";
    }
  }
  // Then values MuJoCo let through.
  std::string bad = firstNonFinite("qpos", d->qpos, m->nq);
  if (bad.empty()) bad = firstNonFinite("qvel", d->qvel, m->nv);
  if (bad.empty()) bad = firstNonFinite("act", d->act, m->na);
  return bad.empty() ? std::string() : "non-finite " + bad;
}

bool allFinite(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

}  // namespace quadruped_sim
