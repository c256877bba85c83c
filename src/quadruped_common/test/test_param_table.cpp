// The parameter-table machinery on a config of every supported type: the help lists each entry
// with the struct's default, a visitor reaches every field, the checks name the parameter.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "quadruped_common/node_help.h"
#include "quadruped_common/param_table.h"

namespace {

using quadruped_common::NodeHelp;
using quadruped_common::ParamCheck;
using quadruped_common::ParamChecker;
using quadruped_common::ParamInfo;
using quadruped_common::ParamNames;

// A config of every type a table supports.
struct ExampleConfig {
  int steps = 1000;
  double rate = 33.5;
  float scale = 0.25f;
  bool publish = true;
  std::uint64_t seed = 12345678901234ull;
  std::string frame = "odom";
  std::string prefix;
  std::vector<int> layers{256, 256};
  std::vector<std::string> sims{""};
};

template <typename Config, typename Visitor>
void forEachExampleParam(Config& c, Visitor&& visit) {
  visit(ParamInfo{"steps", "steps per episode", ParamCheck::kPositive}, c.steps);
  visit(ParamInfo{"rate", "Hz", ParamCheck::kNonNegative}, c.rate);
  visit(ParamInfo{"scale", "a float", ParamCheck::kFinite}, c.scale);
  visit(ParamInfo{"publish", "on or off"}, c.publish);
  visit(ParamInfo{"seed", "a large seed"}, c.seed);
  visit(ParamInfo{"frame", "the fixed frame", ParamCheck::kNotEmpty}, c.frame);
  visit(ParamInfo{"prefix", "frame prefix"}, c.prefix);
  visit(ParamInfo{"layers", "hidden sizes", ParamCheck::kNotEmpty}, c.layers);
  visit(ParamInfo{"sims", "namespaces"}, c.sims);
}

TEST(ParamTable, HelpListsEveryEntryWithTheStructsDefault) {
  NodeHelp help("pkg", "example_node", "An example.");
  const ExampleConfig defaults;
  forEachExampleParam(defaults, help);
  const std::string text = help.text();
  EXPECT_EQ(text.rfind("usage: rosrun pkg example_node ", 0), 0u) << text;
  for (const std::string line :
       {"~steps (1000): steps per episode", "~rate (33.5): Hz", "~scale (0.25): a float", "~publish (true): on or off",
        "~seed (12345678901234): a large seed", "~frame (odom): the fixed frame", "~prefix (''): frame prefix",
        "~layers ([256, 256]): hidden sizes", "~sims (['']): namespaces"}) {
    EXPECT_NE(text.find("  " + line + "\n"), std::string::npos) << line << " in\n" << text;
  }
  ParamNames names;
  forEachExampleParam(defaults, names);
  EXPECT_EQ(names.names.size(), 9u);
}

// Sets every visited field to a value other than its default.
struct ChangeEach {
  void operator()(const ParamInfo&, int& v) { v += 1; }
  void operator()(const ParamInfo&, double& v) { v += 1; }
  void operator()(const ParamInfo&, float& v) { v += 1; }
  void operator()(const ParamInfo&, bool& v) { v = !v; }
  void operator()(const ParamInfo&, std::uint64_t& v) { v += 1; }
  void operator()(const ParamInfo&, std::string& v) { v += "x"; }
  void operator()(const ParamInfo&, std::vector<int>& v) { v.push_back(1); }
  void operator()(const ParamInfo&, std::vector<std::string>& v) { v.push_back("x"); }
};

TEST(ParamTable, AReaderVisitsEveryField) {
  ExampleConfig c;
  forEachExampleParam(c, ChangeEach());
  const ExampleConfig d;
  EXPECT_NE(c.steps, d.steps);
  EXPECT_NE(c.rate, d.rate);
  EXPECT_NE(c.scale, d.scale);
  EXPECT_NE(c.publish, d.publish);
  EXPECT_NE(c.seed, d.seed);
  EXPECT_NE(c.frame, d.frame);
  EXPECT_NE(c.prefix, d.prefix);
  EXPECT_NE(c.layers, d.layers);
  EXPECT_NE(c.sims, d.sims);
}

TEST(ParamTable, ChecksNameTheParameterAndItsValue) {
  ExampleConfig c;
  EXPECT_NO_THROW(forEachExampleParam(c, ParamChecker()));
  const auto message = [](const ExampleConfig& bad) {
    try {
      forEachExampleParam(bad, ParamChecker());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(passed)");
  };
  ExampleConfig steps;
  steps.steps = 0;
  EXPECT_EQ(message(steps), "parameter ~steps = 0 must be > 0");
  ExampleConfig rate;
  rate.rate = -1;
  EXPECT_EQ(message(rate), "parameter ~rate = -1 must be finite and >= 0");
  ExampleConfig frame;
  frame.frame.clear();
  EXPECT_EQ(message(frame), "parameter ~frame = '' is empty");
  ExampleConfig layers;
  layers.layers.clear();
  EXPECT_EQ(message(layers), "parameter ~layers = [] is empty");
}

}  // namespace
