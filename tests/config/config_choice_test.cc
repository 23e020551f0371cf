// Config choices (lib/config/config_choice.h): each choice key reads every one of its words
// into its enum and writes the same word back, so config.yaml and --set keep their spelling.
// The words are listed here by hand, as the v.Choice lists had them before the enums.
#include "lib/config/config_choice.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_checker.h"
#include "lib/config/config_loader.h"

namespace ecodrive {
namespace {

struct ChoiceKey {
  std::string key;
  std::vector<std::string> words;  // in the order an error message lists them
};

const std::vector<ChoiceKey>& AllChoiceKeys() {
  static const std::vector<ChoiceKey> keys = {
      {"cosim.human.car_follow_model", {"Krauss", "IDM", "EIDM"}},
      {"cosim.scenario", {"traffic", "scripted_cut_in", "ring"}},
      {"cosim.predictor", {"constant_speed", "constant_accel"}},
      {"cosim.free_road_leader", {"equilibrium", "lookahead"}},
      {"eval.protocol", {"paper", "per_event", "leaders"}},
      {"eval.start", {"gap_pc", "recorded_follower"}},
      {"mpc.objective", {"paper", "min_intervention"}},
      {"mpc.solver", {"active_set", "ipopt"}},
      {"mpc.terminal_set", {"robust", "nominal"}},
      {"mpc.backup", {"brake", "linear_feedback"}},
      {"train.validation.metric", {"return", "holistic_kj_per_km", "holistic_kj_per_km_steady"}},
      {"train.algorithm", {"rmpc_rl", "rl"}},
      {"train.stored_action", {"u_L", "u_s"}},
      {"world.disturbance.predictor", {"noisy_truth", "truth", "constant_speed", "constant_accel"}},
      {"world.disturbance.pv_noise", {"transition", "measurement", "measurement_vertices", "measurement_optimistic"}},
      {"world.reward.efficiency", {"cliff", "hinge"}},
      {"world.leader.source", {"synthetic", "ngsim_events", "ngsim_platoons", "drive_cycle", "recorded", "pool"}},
      {"world.scenario", {"A", "B", "C"}},
  };
  return keys;
}

// What some words need of other keys to pass the cross-field checks.
std::vector<std::string> Companions(const std::string& assignment) {
  static const std::map<std::string, std::vector<std::string>> needs = {
      {"mpc.backup=linear_feedback", {"mpc.brake_savable=false"}},
      {"eval.start=recorded_follower", {"eval.protocol=per_event"}},
      {"eval.protocol=leaders", {"eval.leader_files=[cycles/us06.csv]"}},
      {"world.leader.source=recorded", {"world.leader.file=recorded_leaders_x.csv"}},
      {"world.leader.source=pool", {"world.leader.window_length=60", "world.leader.pool_synthetic=2"}},
  };
  const auto it = needs.find(assignment);
  return it == needs.end() ? std::vector<std::string>{} : it->second;
}

std::string ScalarAt(const YAML::Node& root, const std::string& dotted) {
  YAML::Node node = YAML::Clone(root);
  std::stringstream path(dotted);
  for (std::string part; std::getline(path, part, '.');) node = node[part];
  return node.IsScalar() ? node.Scalar() : "<not a scalar>";
}

TEST(ConfigChoice, EveryWordReadsAndIsWrittenBackAsTheSameWord) {
  for (const ChoiceKey& k : AllChoiceKeys()) {
    for (const std::string& word : k.words) {
      std::vector<std::string> sets = Companions(k.key + "=" + word);
      sets.push_back(k.key + "=" + word);
      const ExperimentConfig c = LoadExperimentConfig("", sets);
      const std::string yaml = ToYaml(c);
      EXPECT_EQ(ScalarAt(YAML::Load(yaml), k.key), word) << k.key;
      // The written config reads back to the same config (what a run directory's config.yaml does).
      const std::string path = std::string(::testing::TempDir()) + "choice_roundtrip.yaml";
      { std::ofstream(path) << yaml; }
      EXPECT_EQ(ToYaml(LoadExperimentConfig(path, {})), yaml) << k.key << "=" << word;
    }
  }
}

TEST(ConfigChoice, AnUnknownWordIsRefusedListingTheWordsInOrder) {
  for (const ChoiceKey& k : AllChoiceKeys()) {
    std::string expected = "expected one of";
    for (const auto& w : k.words) expected += " '" + w + "'";
    std::string message;
    try {
      LoadExperimentConfig("", {k.key + "=no_such_word"});
    } catch (const ConfigError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find("key '" + k.key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << k.key << ": " << message;
    EXPECT_NE(message.find("--set '" + k.key + "=no_such_word'"), std::string::npos) << message;
  }
  // Words are exact: a case change is another word.
  EXPECT_THROW(LoadExperimentConfig("", {"mpc.backup=Brake"}), ConfigError);
}

TEST(ConfigChoice, ParseAndTextAreInverseAndACastValueIsRefusedInCode) {
  for (const auto& w : ChoiceWords(BackupPolicy{})) EXPECT_EQ(ParseChoice<BackupPolicy>(w.word), w.value);
  EXPECT_EQ(ChoiceText(WorldScenario::kB), "B");
  EXPECT_FALSE(ParseChoice<WorldScenario>("D").has_value());
  std::ostringstream streamed;
  streamed << CosimScenario::kScriptedCutIn;
  EXPECT_EQ(streamed.str(), "scripted_cut_in");
  ExperimentConfig c;
  c.mpc.solver = static_cast<MpcSolver>(9);
  try {
    ValidateExperimentConfig(c, "in code");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'mpc.solver': expected one of 'active_set' 'ipopt', got <invalid 9>"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ecodrive
