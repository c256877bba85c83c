// Prints the sagittal mirror of the Move environment's observations and actions as JSON.
//   rosrun quadruped_symmetry print_mirror [--urdf PATH] [--model PATH]
// Defaults: the URDF and MJCF shipped with quadruped_sim. Exit status 1 (message on stderr) when
// the mirror cannot be derived, 2 for bad arguments.
#include <cstring>
#include <iostream>
#include <string>

#include "quadruped_symmetry/move_mirror.h"

int main(int argc, char** argv) {
  std::string urdf;
  std::string model;
  // Arguments: --urdf PATH, --model PATH, --help.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--urdf" || arg == "--model") && i + 1 < argc) {
      (arg == "--urdf" ? urdf : model) = argv[++i];
    } else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: print_mirror [--urdf PATH] [--model PATH]\n"
                   "Prints the mirror map (observation_perm/sign, action_perm/sign, names, joint pairs) as JSON.\n"
                   "Defaults: quadruped_sim's URDF (" << quadruped_sim::defaultUrdfPath() << ") and MJCF ("
                << quadruped_sim::defaultModelPath() << ").\n";
      return 0;
    } else {
      std::cerr << "print_mirror: unknown or incomplete argument '" << arg << "' (try --help)\n";
      return 2;
    }
  }
  try {
    const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror(urdf, model);
    std::cout << quadruped_symmetry::toJson(mirror);
  } catch (const std::exception& e) {
    std::cerr << "print_mirror: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
