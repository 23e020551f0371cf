#include "lib/config/config_loader.h"

#include "lib/config/config_checker.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ecodrive {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(::testing::TempDir()) + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    LoadExperimentConfig(path, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoader, EmbeddedDefaultsAreThePapersNumbers) {
  const ExperimentConfig c = LoadExperimentConfig("");
  EXPECT_DOUBLE_EQ(c.world.dynamics.tau, 0.5);
  EXPECT_DOUBLE_EQ(c.mpc.disturbance_bound, 0.3);
  EXPECT_EQ(c.mpc.horizon, 50);
  EXPECT_EQ(c.td3.replay_capacity, 20000);
  EXPECT_DOUBLE_EQ(c.td3.exploration_decay, 0.9992);
  EXPECT_EQ(c.world.drivers.count, 100);
}

TEST(ConfigLoader, FileValuesAndOverridesApply) {
  const std::string path = WriteTemp("ok.yaml", "seed: 7\nworld:\n  episode_steps: 40\n");
  const ExperimentConfig c = LoadExperimentConfig(path, {"mpc.horizon=20", "td3.hidden=[8, 4]"});
  EXPECT_EQ(c.seed, 7);
  EXPECT_EQ(c.world.episode_steps, 40);
  EXPECT_EQ(c.mpc.horizon, 20);
  EXPECT_EQ(c.td3.hidden, (std::vector<int>{8, 4}));
}

TEST(ConfigLoader, UnknownKeyNamesFileAndPath) {
  const std::string path = WriteTemp("unknown.yaml", "world:\n  dynamics:\n    tauu: 0.5\n");
  const std::string msg = ErrorOf(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("world.dynamics.tauu"), std::string::npos) << msg;
}

TEST(ConfigLoader, WrongTypeAndRangeAreRejected) {
  const std::string type = ErrorOf(WriteTemp("type.yaml", "mpc:\n  horizon: fifty\n"));
  EXPECT_NE(type.find("mpc.horizon"), std::string::npos) << type;
  EXPECT_NE(type.find("integer"), std::string::npos) << type;
  const std::string range = ErrorOf(WriteTemp("range.yaml", "world:\n  dynamics:\n    tau: -1\n"));
  EXPECT_NE(range.find("world.dynamics.tau"), std::string::npos) << range;
  EXPECT_NE(range.find("> 0"), std::string::npos) << range;
  const std::string choice = ErrorOf("", {"world.scenario=D"});
  EXPECT_NE(choice.find("world.scenario"), std::string::npos) << choice;
  EXPECT_NE(choice.find("--set"), std::string::npos) << choice;
}

TEST(ConfigLoader, CrossFieldChecks) {
  const std::string msg = ErrorOf("", {"mpc.u_min=4"});
  EXPECT_NE(msg.find("mpc.u_max"), std::string::npos) << msg;
}

TEST(ConfigLoader, ResolvedYamlRoundTrips) {
  const ExperimentConfig a = LoadExperimentConfig("", {"world.reward.alpha_c=0.000123", "name=x"});
  const std::string path = WriteTemp("resolved.yaml", ToYaml(a));
  const ExperimentConfig b = LoadExperimentConfig(path);
  EXPECT_EQ(ToYaml(a), ToYaml(b));
  EXPECT_DOUBLE_EQ(b.world.reward.alpha_c, 0.000123);
  EXPECT_EQ(b.name, "x");
}


bool Has(const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; }

// D1: an integer is range-checked in its own type, never narrowed from a wider one.
TEST(ConfigLoader, IntegerBeyondItsTypeIsRejectedNotWrappedAround) {
  const std::string int_max = std::to_string(std::numeric_limits<int>::max());
  const std::string two_pow_32 = std::to_string(std::int64_t{1} << 32);  // wraps to 0 in an int
  const std::string episodes = ErrorOf("", {"train.episodes=" + two_pow_32});
  EXPECT_TRUE(Has(episodes, "train.episodes")) << episodes;
  EXPECT_TRUE(Has(episodes, "[1, " + int_max + "]")) << episodes;
  EXPECT_TRUE(Has(episodes, two_pow_32)) << episodes;
  // 2^32 + 10 would wrap to 10.
  const std::string horizon = ErrorOf(WriteTemp("wrap.yaml", "mpc:\n  horizon: " + std::to_string((std::int64_t{1} << 32) + 10) + "\n"));
  EXPECT_TRUE(Has(horizon, "mpc.horizon")) << horizon;
  EXPECT_TRUE(Has(horizon, "(line 2)")) << horizon;
  EXPECT_FALSE(ErrorOf("", {"train.checkpoint.every_episodes=" + two_pow_32}).empty());
  EXPECT_FALSE(ErrorOf("", {"td3.hidden=[8, " + two_pow_32 + "]"}).empty());
  // The largest value of the type itself is accepted; one more is not.
  EXPECT_EQ(LoadExperimentConfig("", {"train.episodes=" + int_max}).train.episodes, std::numeric_limits<int>::max());
  const std::int64_t seed_max = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(LoadExperimentConfig("", {"seed=" + std::to_string(seed_max)}).seed, seed_max);
  EXPECT_TRUE(Has(ErrorOf("", {"seed=9223372036854775808"}), "key 'seed'"));
  // The range is printed in the type's integers, its largest value in full (not 9.22337e+18),
  // by the reader and by the checker of configs built in code alike.
  const std::string seed_range = "an integer in [0, " + std::to_string(seed_max) + "]";
  const std::string negative_seed = ErrorOf("", {"seed=-1"});
  EXPECT_TRUE(Has(negative_seed, seed_range)) << negative_seed;
  ExperimentConfig built;
  built.seed = -1;
  try {
    ValidateExperimentConfig(built, "test");
    ADD_FAILURE() << "seed -1 passed the checker";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Has(e.what(), seed_range)) << e.what();
  }
  EXPECT_EQ(LoadExperimentConfig("", {"eval.leader_time_headways=[+1.5]"}).eval.leader_time_headways[0], 1.5);
  // Not integers: a fraction, an exponent, hex.
  for (const char* v : {"2.5", "1e3", "0x10", "12abc"}) {
    EXPECT_TRUE(Has(ErrorOf("", {std::string("mpc.horizon=") + v}), "an integer")) << v;
  }
}

// D10: a non-finite real passes no bound (".inf > 0" was accepted) and the key is named.
TEST(ConfigLoader, NonFiniteRealsAreRejectedWithTheKey) {
  for (const char* v : {".inf", "-.inf", ".nan", "1e400", "inf"}) {
    const std::string msg = ErrorOf("", {std::string("mpc.q1=") + v});
    EXPECT_TRUE(Has(msg, "mpc.q1")) << v << ": " << msg;
    EXPECT_TRUE(Has(msg, "finite")) << v << ": " << msg;
  }
  EXPECT_FALSE(ErrorOf("", {"mpc.x1_min=.inf"}).empty());  // even with no bounds at all
  EXPECT_FALSE(ErrorOf("", {"eval.leader_time_headways=[1.0, .nan]"}).empty());
  // A denormal is a finite number.
  const double denormal = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(LoadExperimentConfig("", {"world.initial.speed_diff_pc=5e-324"}).world.initial.speed_diff_pc, denormal);
}

// D8: a key given twice and a second document are errors, not "the first one wins".
TEST(ConfigLoader, DuplicateKeysAndExtraDocumentsAreRejected) {
  const std::string top = ErrorOf(WriteTemp("dup.yaml", "seed: 1\nname: a\nseed: 2\n"));
  EXPECT_TRUE(Has(top, "'seed'")) << top;
  EXPECT_TRUE(Has(top, "lines 1 and 3")) << top;
  const std::string nested = ErrorOf(WriteTemp("dup2.yaml", "mpc:\n  horizon: 10\n  horizon: 20\n"));
  EXPECT_TRUE(Has(nested, "mpc.horizon")) << nested;
  const std::string docs = ErrorOf(WriteTemp("docs.yaml", "seed: 1\n---\nseed: 2\n"));
  EXPECT_TRUE(Has(docs, "2 YAML documents")) << docs;
}

// D9: an empty value is an error, not a silent reset to the default.
TEST(ConfigLoader, EmptyValuesAndEmptyFilesAreRejected) {
  const std::string set = ErrorOf("", {"seed="});
  EXPECT_TRUE(Has(set, "--set 'seed='")) << set;
  EXPECT_TRUE(Has(set, "empty value")) << set;
  const std::string key = ErrorOf(WriteTemp("empty_key.yaml", "name: x\nseed:\n"));
  EXPECT_TRUE(Has(key, "key 'seed'")) << key;
  EXPECT_TRUE(Has(key, "got nothing")) << key;
  const std::string map = ErrorOf(WriteTemp("empty_map.yaml", "world:\nseed: 3\n"));
  EXPECT_TRUE(Has(map, "key 'world'")) << map;
  const std::string file = ErrorOf(WriteTemp("empty.yaml", "# only a comment\n"));
  EXPECT_TRUE(Has(file, "empty")) << file;
  EXPECT_TRUE(Has(ErrorOf("", {"td3.hidden=[8, ~]"}), "td3.hidden[1]"));
  // An empty string is a value.
  EXPECT_EQ(LoadExperimentConfig("", {"name=''"}).name, "");
}

// D19: an error in a --set value cites that --set, not a line of the config file.
TEST(ConfigLoader, OverrideErrorsCiteTheOverrideNotAFileLine) {
  const std::string path = WriteTemp("lines.yaml", "name: a\nseed: 3\nmpc:\n  horizon: 10\n");
  const std::string range = ErrorOf(path, {"mpc.horizon=0"});
  EXPECT_TRUE(Has(range, "--set 'mpc.horizon=0'")) << range;
  EXPECT_FALSE(Has(range, "line")) << range;
  const std::string unknown = ErrorOf(path, {"mpc.horizn=3"});
  EXPECT_TRUE(Has(unknown, "--set 'mpc.horizn=3'")) << unknown;
  EXPECT_FALSE(Has(unknown, "(line")) << unknown;
  // A mapping set by --set is the source of the keys below it.
  const std::string nested = ErrorOf(path, {"mpc={horizon: -1}"});
  EXPECT_TRUE(Has(nested, "--set 'mpc={horizon: -1}'")) << nested;
  // So is a list set by --set for its items: no "line 1" of the override's own text.
  const std::string item = ErrorOf(path, {"td3.hidden=[32,abc]"});
  EXPECT_TRUE(Has(item, "--set 'td3.hidden=[32,abc]': key 'td3.hidden[1]'")) << item;
  EXPECT_FALSE(Has(item, "line")) << item;
  EXPECT_FALSE(Has(item, "lines.yaml")) << item;
  const std::string in_list = WriteTemp("list_item.yaml", "name: a\ntd3:\n  hidden: [32,\n    abc]\n");
  const std::string listed = ErrorOf(in_list, {"seed=4"});
  EXPECT_TRUE(Has(listed, "list_item.yaml: key 'td3.hidden[1]'")) << listed;
  EXPECT_TRUE(Has(listed, "(line 4)")) << listed;
  // With overrides present, an error in the file still cites the file and its line.
  const std::string in_file = ErrorOf(WriteTemp("bad_line.yaml", "name: a\nmpc:\n  horizon: 0\n"), {"seed=4"});
  EXPECT_TRUE(Has(in_file, "bad_line.yaml: key 'mpc.horizon'")) << in_file;
  EXPECT_TRUE(Has(in_file, "(line 3)")) << in_file;
}

// D11: settings that cannot work, or would exhaust memory, are refused at load time.
TEST(ConfigLoader, ResourceAndLearningLimitsAreChecked) {
  const std::string replay = ErrorOf("", {"td3.replay_capacity=1"});  // warmup 16: no update ever
  EXPECT_TRUE(Has(replay, "td3.warmup_transitions")) << replay;
  EXPECT_TRUE(Has(ErrorOf("", {"mpc.horizon=100000"}), "mpc.horizon"));
  EXPECT_TRUE(Has(ErrorOf("", {"train.num_envs=1000000"}), "train.num_envs"));
  EXPECT_TRUE(Has(ErrorOf("", {"td3.hidden=[100000000]"}), "td3.hidden[0]"));
  EXPECT_EQ(ErrorOf("", {"td3.replay_capacity=16"}), "");
}

// D17: the default data_dir ("../shared/data") also resolves when run from elsewhere.
TEST(ConfigLoader, DefaultDataDirWorksFromAnyDirectory) {
  namespace fs = std::filesystem;
  if (std::getenv("ECODRIVE_DATA_DIR")) GTEST_SKIP() << "ECODRIVE_DATA_DIR is set";
  const fs::path checkout_data = fs::path(ECODRIVE_SOURCE_DIR) / "../shared/data";
  if (!fs::exists(checkout_data)) GTEST_SKIP() << "no " << checkout_data;
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::path("/"));
  const std::string dir = ResolveDataDir(ExperimentConfig{});
  fs::current_path(cwd);
  EXPECT_TRUE(fs::equivalent(dir, checkout_data)) << dir;
  // An explicit path is taken as given.
  ExperimentConfig c;
  c.data_dir = "/no/such/data";
  EXPECT_EQ(ResolveDataDir(c), "/no/such/data");
}

TEST(ConfigLoader, EveryShippedConfigLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(ECODRIVE_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_EQ(ErrorOf(entry.path().string()), "") << entry.path();
  }
}

TEST(ConfigLoader, ARemovedKeyOfAnOlderVersionLoadsWithWhatItMeant) {
  const std::string path = WriteTemp("old.yaml", "mpc:\n  horizon: 20\n  fast_path: false\n");
  std::vector<std::string> notes;
  const ExperimentConfig c = LoadExperimentConfig(path, {}, &notes);
  EXPECT_EQ(c.mpc.horizon, 20);
  ASSERT_EQ(notes.size(), 2u);
  // The removed key, with what it did and what replaced it.
  EXPECT_NE(notes[0].find(path), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("'mpc.fast_path' is ignored"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("mpc.solver"), std::string::npos) << notes[0];
  // The keys it lacks take today's defaults: named (a whole absent mapping by its name), the
  // ones it has are not.
  EXPECT_NE(notes[1].find("mpc.brake_savable"), std::string::npos) << notes[1];
  EXPECT_NE(notes[1].find(" world,"), std::string::npos) << notes[1];
  EXPECT_EQ(notes[1].find("mpc.horizon"), std::string::npos) << notes[1];
  EXPECT_EQ(notes[1].find("mpc.fast_path"), std::string::npos) << notes[1];
  // A removed key given twice is still a duplicate; a current config gets no notes.
  EXPECT_NE(ErrorOf(WriteTemp("old2.yaml", "mpc:\n  fast_path: true\n  fast_path: true\n")).find("given twice"),
            std::string::npos);
  LoadExperimentConfig(WriteTemp("new.yaml", "mpc:\n  horizon: 20\n"), {}, &notes);
  EXPECT_TRUE(notes.empty());
}

TEST(ConfigLoader, EveryCommittedResultConfigLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(ECODRIVE_SOURCE_DIR) + "/results")) {
    if (entry.path().filename() != "config.yaml") continue;
    std::vector<std::string> notes;
    try {
      LoadExperimentConfig(entry.path().string(), {}, &notes);
    } catch (const ConfigError& e) {
      ADD_FAILURE() << e.what();
    }
    ++n;
  }
  EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace ecodrive

namespace ecodrive {
namespace {

// Configs built or changed in code get the YAML loader's rules: the same key is rejected
// for the same value both ways.
TEST(ValidateExperimentConfig, ConfigsBuiltInCodeGetTheYamlRules) {
  EXPECT_NO_THROW(ValidateExperimentConfig(ExperimentConfig{}, "test"));
  struct Case {
    std::function<void(ExperimentConfig&)> change;
    std::string override_text;  // the same change as a --set
    std::string key;            // the key both messages name
  };
  const std::vector<Case> cases = {
      {[](ExperimentConfig& c) { c.mpc.horizon = 0; }, "mpc.horizon=0", "mpc.horizon"},
      {[](ExperimentConfig& c) { c.train.num_envs = 5000; }, "train.num_envs=5000", "train.num_envs"},
      {[](ExperimentConfig& c) {
         c.td3.hidden = {64, 0};
       },
       "td3.hidden=[64, 0]", "td3.hidden[1]"},
      {[](ExperimentConfig& c) { c.world.dynamics.tau = std::numeric_limits<double>::infinity(); },
       "world.dynamics.tau=.inf", "world.dynamics.tau"},
      {[](ExperimentConfig& c) { c.world.scenario = static_cast<WorldScenario>(25); }, "world.scenario=Z",
       "world.scenario"},
      {[](ExperimentConfig& c) { c.mpc.x2_min = 10.0; }, "mpc.x2_min=10", "mpc.x2_max"},  // x2_max > x2_min
  };
  for (const Case& k : cases) {
    ExperimentConfig c;
    k.change(c);
    std::string in_code;
    try {
      ValidateExperimentConfig(c, "test config");
    } catch (const ConfigError& e) {
      in_code = e.what();
    }
    EXPECT_NE(in_code.find("test config: key '" + k.key + "': expected"), std::string::npos) << k.key << ": " << in_code;
    const std::string from_yaml = ErrorOf("", {k.override_text});
    EXPECT_NE(from_yaml.find("key '" + k.key + "'"), std::string::npos) << k.key << ": " << from_yaml;
  }
}

}  // namespace
}  // namespace ecodrive
