// Settings kept as data: a YAML file mapping hyper-parameters by their names (the tables of
// mpo_fields.h and agent_fields.h: the learner node's ~parameters, train_move's flags without the
// dashes) to values. The presets are such files (launch_scripts/config/<name>.yaml); train_move
// --config FILE and the launch files' config:= take any other.
#pragma once

#include <string>

#include "quadruped_mpo/agent/agent_config.h"

namespace quadruped_mpo {

// Sets config's fields from the YAML file at path (scalars; lists as sequences or "A,B"; booleans
// true/false or 0/1), and the condition from its key condition (normal | augmented | mirror_loss |
// equivariant). A run's settings.yaml (settings_file.h) is such a file: its run: mapping, the
// driver's, is passed over. Throws std::invalid_argument naming the file and the key for a file
// that does not parse or is not a mapping, an unknown key, a key set by the condition
// (augmentation, ...), or a value not of the field's type; config is unchanged then. The caller
// validates the result. With a section, the mapping under that top-level key instead of the whole
// file (a study preset's `settings`, launch_scripts/config/study/); a missing or null section sets
// nothing.
void applyConfigFile(const std::string& path, AgentConfig* config, const std::string& section = "");

// The same for settings given as YAML text (a learner bag's, bag_recorder.h); source names them in
// the errors.
void applyConfigText(const std::string& text, const std::string& source, AgentConfig* config);

// Where the presets are: $QUADRUPED_PRESET_DIR when set, else the installed quadruped_launch
// share's config/, else the source tree's launch_scripts/config/.
std::string presetDirectory();

}  // namespace quadruped_mpo
