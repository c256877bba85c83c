#include "quadruped_mpo/experiment/policy_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/byte_codec.h"
#include "quadruped_common/crc32.h"
#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/core/layers.h"
#include "quadruped_mpo/core/mpo_fields.h"

namespace quadruped_mpo {

namespace {

constexpr char kMagic[8] = {'Q', 'M', 'P', 'O', 'P', 'O', 'L', 'F'};
// The header's size is bounded before anything is allocated for it (a forged length).
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;

// The format is little-endian; the writer and the reader run on one (x86-64, aarch64).
bool littleEndian() {
  const std::uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

std::string join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ",") + item;
  return text;
}

template <typename T>
std::string joinNumbers(const std::vector<T>& values) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  return out.str();
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  return items;
}

std::string headerText(const PolicyFile& f) {
  std::ostringstream h;
  h << "format=quadruped_mpo policy\n"
    << "observation_dim=" << f.observation_dim << "\naction_dim=" << f.action_dim << "\n"
    << "policy_layers=" << fieldText(f.policy_layers) << "\n"
    << "init_stddev=" << fieldText(f.init_stddev) << "\nmin_stddev=" << fieldText(f.min_stddev) << "\n"
    << "symmetrised=" << (f.symmetrised ? 1 : 0) << "\n"
    << "layer_norm_epsilon=" << fieldText(kLayerNormEpsilon) << "\n"
    << "network=linear-layernorm-tanh, (linear-elu)*, linear; outputs mean then stddev pre-activation\n"
    << "observation_names=" << join(f.observation_names) << "\naction_names=" << join(f.action_names) << "\n"
    << "action_space=" << f.action_space << "\n"
    << "action_low=" << joinNumbers(f.action_low) << "\naction_high=" << joinNumbers(f.action_high) << "\n"
    << "observation_mirror_permutation=" << joinNumbers(f.observation_mirror_permutation) << "\n"
    << "observation_mirror_signs=" << joinNumbers(f.observation_mirror_signs) << "\n"
    << "action_mirror_permutation=" << joinNumbers(f.action_mirror_permutation) << "\n"
    << "action_mirror_signs=" << joinNumbers(f.action_mirror_signs) << "\n"
    << "task=" << f.task << "\ncondition=" << f.condition << "\n"
    << "environment_steps=" << f.environment_steps << "\ngradient_steps=" << f.gradient_steps << "\n";
  // Only with a normaliser: a file without one is byte for byte what it always was.
  if (!f.observation_shift.empty() || !f.observation_scale.empty()) {
    h << "observation_shift=" << joinNumbers(f.observation_shift) << "\n"
      << "observation_scale=" << joinNumbers(f.observation_scale) << "\n"
      << "observation_clip=" << fieldText(ObservationNormalizer::kClip) << "\n";
  }
  if (f.action_repeat != 1) h << "action_repeat=" << f.action_repeat << "\n";
  return h.str();
}

// The header's key=value lines, every key once; `fail` throws.
template <typename Fail>
std::map<std::string, std::string> headerValues(const std::string& text, const Fail& fail) {
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || eq == 0) fail("has a header line that is not key=value: '" + line.substr(0, 80) + "'");
    if (!values.emplace(line.substr(0, eq), line.substr(eq + 1)).second) {
      fail("has the header key " + line.substr(0, eq) + " twice");
    }
  }
  return values;
}

// Parses a list of numbers of a field's type, naming the key.
template <typename T, typename Fail>
std::vector<T> numbers(const std::string& key, const std::string& text, const Fail& fail) {
  std::vector<T> values;
  for (const std::string& item : splitList(text)) {
    T value{};
    try {
      parseField(key, item, &value);
    } catch (const std::invalid_argument& e) {
      fail(std::string("has a bad ") + key + ": " + e.what());
    }
    values.push_back(value);
  }
  return values;
}

// Mlp's parameter count for these sizes: W and b of every linear layer, LayerNorm's gain and
// offset after the first (sizes at most 65536 each, so nothing overflows).
std::uint64_t parameterCount(int input, const std::vector<int>& hidden, int output) {
  std::uint64_t count = 2 * static_cast<std::uint64_t>(hidden[0]);
  std::uint64_t previous = static_cast<std::uint64_t>(input);
  for (int size : hidden) {
    count += previous * static_cast<std::uint64_t>(size) + static_cast<std::uint64_t>(size);
    previous = static_cast<std::uint64_t>(size);
  }
  return count + previous * static_cast<std::uint64_t>(output) + static_cast<std::uint64_t>(output);
}

}  // namespace

std::string policyFileBytes(const PolicyFile& file) {
  if (!littleEndian()) throw std::runtime_error("policy files are little-endian; this machine is not");
  const std::string header = headerText(file);
  quadruped_common::ByteWriter w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.put<std::uint32_t>(PolicyFile::kVersion);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(header.size()));
  w.putBytes(header.data(), header.size());
  w.put<std::uint64_t>(static_cast<std::uint64_t>(file.parameters.size()));
  w.putBytes(file.parameters.data(), sizeof(float) * static_cast<std::size_t>(file.parameters.size()));
  w.put<std::uint32_t>(quadruped_common::crc32(w.bytes().data(), w.bytes().size()));
  return w.bytes();
}

PolicyFile readPolicyFileBytes(const std::string& bytes, const std::string& name) {
  auto fail = [&name](const std::string& what) { throw std::runtime_error("policy file '" + name + "' " + what); };
  if (!littleEndian()) fail("cannot be read here: the format is little-endian and this machine is not");

  // Envelope: magic, checksum, version.
  const std::size_t fixed = sizeof(kMagic) + 2 * sizeof(std::uint32_t);
  if (bytes.size() < fixed + sizeof(std::uint64_t) + sizeof(std::uint32_t)) {
    fail("is truncated (" + std::to_string(bytes.size()) + " bytes)");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) fail("is not a policy file (bad magic)");
  const std::size_t body = bytes.size() - sizeof(std::uint32_t);
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + body, sizeof(stored_crc));
  quadruped_common::ByteReader r(bytes, sizeof(kMagic), body, [&fail](const std::string& what) {
    fail("is truncated in its " + what);
  });
  const auto version = r.get<std::uint32_t>("version");
  if (version != PolicyFile::kVersion) {
    fail("has format version " + std::to_string(version) + ", this reader " + std::to_string(PolicyFile::kVersion));
  }
  if (quadruped_common::crc32(bytes.data(), body) != stored_crc) fail("is corrupt (CRC-32 mismatch)");

  // Header.
  const auto header_bytes = r.get<std::uint32_t>("header length");
  if (header_bytes > kMaxHeaderBytes) fail("has a header of " + std::to_string(header_bytes) + " bytes (at most 1 MiB)");
  std::string header(header_bytes, '\0');
  r.getBytes(header.data(), header_bytes, "header");
  const std::map<std::string, std::string> h = headerValues(header, fail);
  auto value = [&](const char* key) -> const std::string& {
    const auto it = h.find(key);
    if (it == h.end()) fail(std::string("has no ") + key + " in its header");
    return it->second;
  };
  if (value("format") != "quadruped_mpo policy") fail("has format '" + value("format") + "'");
  double epsilon = 0;
  try {
    parseField("layer_norm_epsilon", value("layer_norm_epsilon"), &epsilon);
  } catch (const std::invalid_argument& e) {
    fail(std::string("has a bad header value: ") + e.what());
  }
  if (epsilon != kLayerNormEpsilon) {
    fail("has layer_norm_epsilon " + value("layer_norm_epsilon") + " where this network uses " + fieldText(kLayerNormEpsilon));
  }
  PolicyFile f;
  try {
    parseField("observation_dim", value("observation_dim"), &f.observation_dim);
    parseField("action_dim", value("action_dim"), &f.action_dim);
    parseField("policy_layers", value("policy_layers"), &f.policy_layers);
    parseField("init_stddev", value("init_stddev"), &f.init_stddev);
    parseField("min_stddev", value("min_stddev"), &f.min_stddev);
    parseField("symmetrised", value("symmetrised"), &f.symmetrised);
    std::uint64_t steps = 0;
    parseField("environment_steps", value("environment_steps"), &steps);
    f.environment_steps = static_cast<std::int64_t>(steps);
    parseField("gradient_steps", value("gradient_steps"), &steps);
    f.gradient_steps = static_cast<std::int64_t>(steps);
  } catch (const std::invalid_argument& e) {
    fail(std::string("has a bad header value: ") + e.what());
  }
  f.observation_names = splitList(value("observation_names"));
  f.action_names = splitList(value("action_names"));
  f.action_space = value("action_space");
  f.action_low = numbers<double>("action_low", value("action_low"), fail);
  f.action_high = numbers<double>("action_high", value("action_high"), fail);
  f.observation_mirror_permutation = numbers<int>("observation_mirror_permutation", value("observation_mirror_permutation"), fail);
  f.observation_mirror_signs = numbers<int>("observation_mirror_signs", value("observation_mirror_signs"), fail);
  f.action_mirror_permutation = numbers<int>("action_mirror_permutation", value("action_mirror_permutation"), fail);
  f.action_mirror_signs = numbers<int>("action_mirror_signs", value("action_mirror_signs"), fail);
  f.task = value("task");
  f.condition = value("condition");
  // The normaliser, optional: both vectors or neither, with the clip this reader applies.
  if (h.count("observation_shift") || h.count("observation_scale") || h.count("observation_clip")) {
    f.observation_shift = numbers<float>("observation_shift", value("observation_shift"), fail);
    f.observation_scale = numbers<float>("observation_scale", value("observation_scale"), fail);
    double clip = 0;
    try {
      parseField("observation_clip", value("observation_clip"), &clip);
    } catch (const std::invalid_argument& e) {
      fail(std::string("has a bad header value: ") + e.what());
    }
    if (clip != ObservationNormalizer::kClip) {
      fail("has observation_clip " + value("observation_clip") + " where this reader clips at " +
           fieldText(ObservationNormalizer::kClip));
    }
  }

  // The action repeat, optional (absent: 1).
  if (h.count("action_repeat")) {
    try {
      parseField("action_repeat", value("action_repeat"), &f.action_repeat);
    } catch (const std::invalid_argument& e) {
      fail(std::string("has a bad header value: ") + e.what());
    }
    if (f.action_repeat < 1 || f.action_repeat > AgentConfig::kMaxActionRepeat) {
      fail("has action_repeat " + value("action_repeat") + " (1 to " + std::to_string(AgentConfig::kMaxActionRepeat) + ")");
    }
  }

  // Sizes against each other: every list as long as its dimension, sane layers and stddev.
  if (f.observation_dim < 1 || f.action_dim < 1 || f.observation_dim > 65536 || f.action_dim > 65536) {
    fail("has observation_dim or action_dim outside 1 to 65536");
  }
  if (f.policy_layers.empty() || f.policy_layers.size() > 64) fail("has " + std::to_string(f.policy_layers.size()) + " policy_layers (1 to 64)");
  for (int size : f.policy_layers) {
    if (size < 1 || size > 65536) fail("has a policy layer of size " + std::to_string(size));
  }
  if (!(std::isfinite(f.init_stddev) && f.init_stddev > 0) || !(std::isfinite(f.min_stddev) && f.min_stddev >= 0)) {
    fail("has a stddev scale that is not finite and positive");
  }
  const auto expect = [&](std::size_t size, int dim, const char* key) {
    if (size != static_cast<std::size_t>(dim)) {
      fail(std::string("has ") + std::to_string(size) + " " + key + " for " + std::to_string(dim) + " entries");
    }
  };
  expect(f.observation_names.size(), f.observation_dim, "observation_names");
  expect(f.action_names.size(), f.action_dim, "action_names");
  expect(f.action_low.size(), f.action_dim, "action_low");
  expect(f.action_high.size(), f.action_dim, "action_high");
  expect(f.observation_mirror_permutation.size(), f.observation_dim, "observation_mirror_permutation");
  expect(f.observation_mirror_signs.size(), f.observation_dim, "observation_mirror_signs");
  expect(f.action_mirror_permutation.size(), f.action_dim, "action_mirror_permutation");
  expect(f.action_mirror_signs.size(), f.action_dim, "action_mirror_signs");
  if (!f.observation_shift.empty() || !f.observation_scale.empty()) {
    expect(f.observation_shift.size(), f.observation_dim, "observation_shift");
    expect(f.observation_scale.size(), f.observation_dim, "observation_scale");
    for (int i = 0; i < f.observation_dim; ++i) {
      if (!std::isfinite(f.observation_shift[i]) || !(std::isfinite(f.observation_scale[i]) && f.observation_scale[i] > 0)) {
        fail("has an observation normaliser that is not finite with scale > 0 at entry " + std::to_string(i));
      }
    }
  }
  if (f.action_space != "canonical" && f.action_space != "raw") fail("has action_space '" + f.action_space + "'");
  for (int k = 0; k < f.action_dim; ++k) {
    if (!(std::isfinite(f.action_low[k]) && std::isfinite(f.action_high[k]) && f.action_low[k] < f.action_high[k])) {
      fail("has an action range that is not low < high at entry " + std::to_string(k));
    }
  }
  try {
    mirrorOf(f);
  } catch (const std::invalid_argument& e) {
    fail(std::string("has a mirror that is not a signed permutation: ") + e.what());
  }

  // Parameters: exactly the network's count (counted, not allocated: the header may be forged),
  // present in full before anything is allocated for them, all finite.
  const std::uint64_t needed = parameterCount(f.observation_dim, f.policy_layers, 2 * f.action_dim);
  const auto count = r.get<std::uint64_t>("parameter count");
  if (count != needed) {
    fail("has " + std::to_string(count) + " parameters where policy_layers " + fieldText(f.policy_layers) + " need " +
         std::to_string(needed));
  }
  if (count > (body - r.offset()) / sizeof(float)) fail("is truncated in its parameters");
  f.parameters.resize(static_cast<Eigen::Index>(count));
  r.getBytes(f.parameters.data(), sizeof(float) * count, "parameters");
  if (!r.atEnd()) fail("has trailing bytes after its parameters");
  if (!f.parameters.allFinite()) fail("has a parameter that is not finite");
  return f;
}

void writePolicyFile(const std::string& path, const PolicyFile& file) {
  quadruped_common::writeFileAtomically(path, policyFileBytes(file));
}

PolicyFile readPolicyFile(const std::string& path) {
  std::string bytes;
  try {
    bytes = quadruped_common::readWholeFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("policy file '" + path + "' cannot be read: " + e.what());
  }
  return readPolicyFileBytes(bytes, path);
}

bool isPolicyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof(kMagic)] = {};
  in.read(magic, sizeof(magic));
  return in.gcount() == static_cast<std::streamsize>(sizeof(magic)) && std::memcmp(magic, kMagic, sizeof(kMagic)) == 0;
}

MpoMirror mirrorOf(const PolicyFile& file) {
  return MpoMirror{quadruped_symmetry::SignedPermutation(file.observation_mirror_permutation, file.observation_mirror_signs),
                   quadruped_symmetry::SignedPermutation(file.action_mirror_permutation, file.action_mirror_signs)};
}

GaussianPolicy<float> policyOf(const PolicyFile& file) {
  GaussianPolicy<float> policy(file.observation_dim, file.policy_layers, file.action_dim, file.init_stddev,
                               file.min_stddev);
  policy.network().parameters() = file.parameters;
  if (file.symmetrised) policy.setMirror(mirrorOf(file));
  if (!file.observation_shift.empty()) {
    policy.setObservationNormalizer(ObservationNormalizer(
        Eigen::Map<const Eigen::VectorXf>(file.observation_shift.data(), static_cast<Eigen::Index>(file.observation_shift.size())),
        Eigen::Map<const Eigen::VectorXf>(file.observation_scale.data(), static_cast<Eigen::Index>(file.observation_scale.size()))));
  }
  return policy;
}

}  // namespace quadruped_mpo
