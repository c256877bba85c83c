#include "quadruped_symmetry/side_names.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool contains(const std::vector<std::string>& spellings, const std::string& word) {
  const std::string w = lower(word);
  return std::any_of(spellings.begin(), spellings.end(), [&](const std::string& s) { return lower(s) == w; });
}

// A word of a name: its text and where it starts.
struct Word {
  std::string text;
  std::size_t begin;
};

std::vector<Word> split(const std::string& name, const std::string& separators) {
  std::vector<Word> words;
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= name.size(); ++i) {
    if (i == name.size() || separators.find(name[i]) != std::string::npos) {
      if (i > begin) words.push_back({name.substr(begin, i - begin), begin});
      begin = i + 1;
    }
  }
  return words;
}

Side sideOfWord(const std::string& word, const SideTokens& tokens) {
  if (contains(tokens.left, word)) return Side::kLeft;
  if (contains(tokens.right, word)) return Side::kRight;
  return Side::kNone;
}

// The replacement spelling takes the case pattern of the word it replaces.
std::string matchCase(const std::string& replacement, const std::string& original) {
  const bool all_upper = std::all_of(original.begin(), original.end(),
                                     [](unsigned char c) { return !std::isalpha(c) || std::isupper(c); });
  const bool first_upper = !original.empty() && std::isupper(static_cast<unsigned char>(original[0]));
  std::string out = lower(replacement);
  if (all_upper) {
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::toupper(c); });
  } else if (first_upper && !out.empty()) {
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  }
  return out;
}

// The name as a comparison key: lower case, every separator the first one, each side word
// replaced by a marker of its side (swapped when `swapped`), so every spelling compares equal.
std::string key(const std::string& name, const SideTokens& tokens, bool swapped) {
  std::string out;
  std::size_t pos = 0;
  for (const Word& w : split(name, tokens.separators)) {
    out += std::string(w.begin - pos, tokens.separators[0]);
    Side side = sideOfWord(w.text, tokens);
    if (swapped && side != Side::kNone) side = side == Side::kLeft ? Side::kRight : Side::kLeft;
    out += side == Side::kLeft ? "\x01L" : side == Side::kRight ? "\x01R" : lower(w.text);
    pos = w.begin + w.text.size();
  }
  return out + std::string(name.size() - pos, tokens.separators[0]);
}

}  // namespace

void SideTokens::validate() const {
  // Each side has a spelling; no spelling is empty, holds a separator, or marks both sides.
  if (left.empty() || right.empty()) {
    throw std::invalid_argument("side tokens: the " + std::string(left.empty() ? "left" : "right") +
                                " side has no token");
  }
  if (separators.empty()) throw std::invalid_argument("side tokens: no separator characters");
  for (const auto* side : {&left, &right}) {
    for (const std::string& t : *side) {
      if (t.empty()) throw std::invalid_argument("side tokens: an empty token");
      if (t.find_first_of(separators) != std::string::npos) {
        throw std::invalid_argument("side tokens: token '" + t + "' contains a separator of '" + separators + "'");
      }
    }
  }
  for (const std::string& t : left) {
    if (contains(right, t)) throw std::invalid_argument("side tokens: '" + t + "' is both a left and a right token");
  }
}

Side sideOf(const std::string& name, const SideTokens& tokens) {
  for (const Word& w : split(name, tokens.separators)) {
    const Side side = sideOfWord(w.text, tokens);
    if (side != Side::kNone) return side;
  }
  return Side::kNone;
}

std::string swapSide(const std::string& name, const SideTokens& tokens) {
  std::string out;
  std::size_t pos = 0;
  for (const Word& w : split(name, tokens.separators)) {
    out += name.substr(pos, w.begin - pos);
    const Side side = sideOfWord(w.text, tokens);
    if (side == Side::kLeft) {
      out += matchCase(tokens.right.front(), w.text);
    } else if (side == Side::kRight) {
      out += matchCase(tokens.left.front(), w.text);
    } else {
      out += w.text;
    }
    pos = w.begin + w.text.size();
  }
  return out + name.substr(pos);
}

std::vector<int> pairBySide(const std::vector<std::string>& names, const SideTokens& tokens,
                            const std::string& what) {
  tokens.validate();
  // Index the names by key; two names with one key (a repeated name, or "hip_left" and "HIP_LEFT")
  // would both claim the same counterpart.
  std::map<std::string, int> by_key;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto [it, inserted] = by_key.emplace(key(names[i], tokens, false), static_cast<int>(i));
    if (!inserted) {
      const std::string& other = names[it->second];
      throw std::invalid_argument(what + " names '" + other + "' and '" + names[i] +
                                  (other == names[i] ? "' repeat one name"
                                                     : "' differ only in case or side spelling") +
                                  ", so both would claim the counterpart '" + swapSide(names[i], tokens) + "'");
    }
  }
  // The counterpart has the swapped key; names without side tokens are their own.
  std::vector<int> counterpart(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (sideOf(names[i], tokens) == Side::kNone) {
      counterpart[i] = static_cast<int>(i);
      continue;
    }
    const auto it = by_key.find(key(names[i], tokens, true));
    if (it == by_key.end()) {
      throw std::invalid_argument(what + " '" + names[i] + "' has a side token but no counterpart '" +
                                  swapSide(names[i], tokens) + "'");
    }
    counterpart[i] = it->second;
  }
  return counterpart;
}

}  // namespace quadruped_symmetry
