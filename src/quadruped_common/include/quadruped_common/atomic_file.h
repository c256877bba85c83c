// Files that are either wholly the old version or wholly the new one: write to a temporary
// file in the same directory, flush it to disk, then rename it over the target.
#pragma once

#include <string>

namespace quadruped_common {

// Writes contents to path atomically. Throws std::runtime_error naming path (and the system's
// reason) when it cannot; the previous file at path is then untouched.
void writeFileAtomically(const std::string& path, const std::string& contents);

// Reads the whole file at path. Throws std::runtime_error naming path when it cannot.
std::string readWholeFile(const std::string& path);

}  // namespace quadruped_common
