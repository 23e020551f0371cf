#include "lib/config/config_loader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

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

}  // namespace
}  // namespace ecodrive
