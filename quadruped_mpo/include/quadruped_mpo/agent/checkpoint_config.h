// The settings an agent checkpoint was made with, and the config that loads it. A checkpoint
// records every hyper-parameter (its fingerprint, describe()'s listing); an agent loads it only
// with exactly those. checkpointConfig() rebuilds them from the file, so a run resumes, and a tool
// reads a run, with the settings it was made with, whatever the defaults are today; what the caller
// asks for is checked only where it shapes the networks and the replay.
#pragma once

#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"

namespace quadruped_mpo {

// What a checkpoint of an agent of this config records and Agent::load compares: every
// hyper-parameter except who runs the gradient steps and where torso_upright is (a lockstep run
// may resume free-running and back).
std::string agentCheckpointFingerprint(const AgentConfig& config);

// The fingerprint stored in the agent checkpoint at path, after checking its envelope (size,
// magic, version, byte order, CRC-32); std::runtime_error naming the file and the problem.
std::string readAgentCheckpointFingerprint(const std::string& path);

// The fields that shape what a checkpoint holds (the tensors' and the replay's sizes, the
// observation and action layout) and the condition's switches (what the run is): requested and
// the file must agree on these.
const std::vector<std::string>& checkpointShapeFields();

// requested with every other field the checkpoint's: std::runtime_error naming the file and the
// first shape field that differs ("policy_layers: the checkpoint has 64,64, this run 256,256"), or
// a fingerprint that does not parse. taken (if not null) gets "name=value (asked: value)" for each
// field the file changed. The result's fingerprint is the file's.
AgentConfig checkpointConfig(const std::string& path, const AgentConfig& requested,
                             std::vector<std::string>* taken = nullptr);

// Every field the checkpoint's, its shapes too (a tool or a test that reads a checkpoint alone);
// what a checkpoint does not record (upright_index, the schedule) is AgentConfig's default.
// std::runtime_error as above.
AgentConfig checkpointConfig(const std::string& path);

}  // namespace quadruped_mpo
