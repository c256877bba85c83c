// Finding the MJCF and URDF shipped with the package: environment override, install, source tree.
#include <cstdlib>
#include <fstream>
#include <string>

#include "quadruped_sim/move_env.h"

#ifndef QUADRUPED_SIM_INSTALL_SHARE_DIR
#error "QUADRUPED_SIM_INSTALL_SHARE_DIR must be defined by the build"
#endif
#ifndef QUADRUPED_SIM_SOURCE_DIR
#error "QUADRUPED_SIM_SOURCE_DIR must be defined by the build"
#endif

namespace quadruped_sim {
namespace {

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

// relative is e.g. "models/quadruped.xml"; the source tree's path is the answer when nothing exists,
// so that the loader's error names a meaningful place.
std::string findShared(const std::string& relative) {
  const char* env = std::getenv("QUADRUPED_SIM_SHARE_DIR");
  if (env != nullptr && env[0] != '\0') {
    const std::string path = std::string(env) + "/" + relative;
    if (fileExists(path)) return path;
  }
  const std::string installed = std::string(QUADRUPED_SIM_INSTALL_SHARE_DIR) + "/" + relative;
  if (fileExists(installed)) return installed;
  return std::string(QUADRUPED_SIM_SOURCE_DIR) + "/" + relative;
}

}  // namespace

std::string defaultModelPath() { return findShared("models/quadruped.xml"); }

std::string defaultUrdfPath() { return findShared("urdf/quadruped.urdf"); }

}  // namespace quadruped_sim
