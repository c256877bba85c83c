// Left/right pairing of names by side tokens ("front_left" <-> "front_right"): the one rule by
// which joints, actuators and sensors find their mirror counterparts.
#pragma once

#include <string>
#include <vector>

namespace quadruped_symmetry {

// Which words mark a side. A token is a whole word of the name: the name is split at the
// separator characters, so "front_left" and "left_hip" have the token "left", "leftover" has none.
// Tokens match case-insensitively. Several spellings per side are allowed ({"left", "l"}).
struct SideTokens {
  std::vector<std::string> left = {"left"};
  std::vector<std::string> right = {"right"};
  std::string separators = "_";

  // Throws std::invalid_argument naming the bad token (empty, containing a separator, or on both sides).
  void validate() const;
};

enum class Side { kNone, kLeft, kRight };

// The side of a name: kNone without tokens; a name with tokens of both sides is kLeft or kRight by
// its first token (it still has a counterpart: both tokens swap).
Side sideOf(const std::string& name, const SideTokens& tokens);

// The name with every left token replaced by the first right spelling and vice versa; the case of
// each token follows the original ("Left" -> "Right", "LEFT" -> "RIGHT"). Names without tokens
// come back unchanged.
std::string swapSide(const std::string& name, const SideTokens& tokens);

// counterpart[i] is the index of the name that names[i] mirrors onto: itself for a name without
// side tokens, else the unique name equal to it with the sides swapped (compared case-insensitively
// and with all spellings of a side equivalent). `what` names the kind of names ("joint", "sensor")
// in the errors. Throws std::invalid_argument for a repeated name, a side-token name without
// counterpart, and two names that claim the same counterpart.
std::vector<int> pairBySide(const std::vector<std::string>& names, const SideTokens& tokens,
                            const std::string& what);

}  // namespace quadruped_symmetry
