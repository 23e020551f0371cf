// Policies carry their settings (issue 24 item 3): the sidecar of a policy is compared with a
// run's settings; a mismatch is refused unless allowed, a missing sidecar warns, an uncertified
// controller is not held to the certifier's settings, and a broken sidecar names its line.
#include "lib/control/policy_settings.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_error.h"

namespace ecodrive {
namespace {

// A policy file name in a fresh directory (the policy itself is never read here).
std::string PolicyPath(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "policy_settings_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir + "/policy.pt";
}

void WriteSidecar(const std::string& policy, const ExperimentConfig& trained) {
  std::ofstream(PolicySettingsPath(policy))
      << PolicySettingsText(PolicySettingsOf(trained, ChoiceText(trained.world.disturbance.predictor)));
}

// The ConfigError's message, or "" if none was thrown.
std::string Refusal(const std::vector<ControllerSpec>& specs, const ExperimentConfig& run, bool allow,
                    std::string* warnings) {
  std::ostringstream warn;
  try {
    CheckPolicySettings(specs, run, ChoiceText(run.world.disturbance.predictor), allow, warn);
  } catch (const ConfigError& e) {
    *warnings = warn.str();
    return e.what();
  }
  *warnings = warn.str();
  return "";
}

TEST(PolicySettings, SidecarPathAndRoundTrip) {
  EXPECT_EQ(PolicySettingsPath("runs/a/best_policy.pt"), "runs/a/best_policy.settings.yaml");
  EXPECT_EQ(PolicySettingsPath("runs/a/policy"), "runs/a/policy.settings.yaml");
  ExperimentConfig c;
  c.mpc.objective = MpcObjective::kMinIntervention;
  c.mpc.r_l = 12.5;
  c.world.disturbance.predictor = PvPredictor::kConstantAccel;
  const std::string policy = PolicyPath("roundtrip");
  WriteSidecar(policy, c);
  const PolicySettings read = ReadPolicySettings(PolicySettingsPath(policy));
  const PolicySettings made = PolicySettingsOf(c, "constant_accel");
  ASSERT_EQ(read.size(), made.size());
  for (std::size_t i = 0; i < made.size(); ++i) {
    EXPECT_EQ(read[i].key, made[i].key);
    EXPECT_EQ(read[i].value, made[i].value) << made[i].key;
    EXPECT_EQ(read[i].scope, made[i].scope) << made[i].key;
  }
  EXPECT_NE(PolicySettingsText(made).find("mpc.objective: min_intervention\n"), std::string::npos);
  EXPECT_NE(PolicySettingsText(made).find("mpc.r_l: 12.5\n"), std::string::npos);
  EXPECT_NE(PolicySettingsText(made).find("mpc.disturbance_bound: 0.3\n"), std::string::npos);  // shortest digits
  EXPECT_NE(PolicySettingsText(made).find("predictor: constant_accel\n"), std::string::npos);
}

TEST(PolicySettings, MismatchRefusedUnlessAllowedAndMissingSidecarWarns) {
  ExperimentConfig trained;
  trained.mpc.objective = MpcObjective::kPaper;
  const std::string policy = PolicyPath("mismatch");
  WriteSidecar(policy, trained);
  const std::vector<ControllerSpec> certified = {{"rmpc_rl", "rmpc_rl", std::nullopt, policy}};
  std::string warnings;
  // The same settings: nothing said, also when a number was written with other digits.
  EXPECT_EQ(Refusal(certified, trained, false, &warnings), "");
  EXPECT_EQ(warnings, "");
  {
    std::string text = PolicySettingsText(PolicySettingsOf(trained, ChoiceText(trained.world.disturbance.predictor)));
    text.replace(text.find("mpc.disturbance_bound: 0.3"), 26, "mpc.disturbance_bound: 0.29999999999999999");
    std::ofstream(PolicySettingsPath(policy)) << text;
  }
  EXPECT_EQ(Refusal(certified, trained, false, &warnings), "");
  // Another certifier objective and predictor: refused, naming the policy, keys, values, the flag.
  ExperimentConfig run = trained;
  run.mpc.objective = MpcObjective::kMinIntervention;
  run.world.disturbance.predictor = PvPredictor::kNoisyTruth;
  const std::string refusal = Refusal(certified, run, false, &warnings);
  for (const std::string& part : std::vector<std::string>{policy, "mpc.objective: trained with paper, this run has min_intervention",
                                 "predictor: trained with constant_speed, this run has noisy_truth",
                                 "--allow-policy-mismatch"})
    EXPECT_NE(refusal.find(part), std::string::npos) << part << "\n" << refusal;
  EXPECT_EQ(refusal.find("mpc.r_l"), std::string::npos) << refusal;  // equal keys are not listed
  // Allowed: the same list as a warning.
  EXPECT_EQ(Refusal(certified, run, true, &warnings), "");
  EXPECT_NE(warnings.find("mpc.objective: trained with paper, this run has min_intervention"), std::string::npos)
      << warnings;
  // Uncertified, the certifier's settings do not apply; what the policy observes does.
  const std::vector<ControllerSpec> plain = {{"rl", "rl", std::nullopt, policy}};
  EXPECT_EQ(Refusal(plain, run, false, &warnings), "");
  run.world.scenario = WorldScenario::kB;
  EXPECT_NE(Refusal(plain, run, false, &warnings).find("world.scenario: trained with C, this run has B"),
            std::string::npos);
  // No sidecar (a committed policy from before): a warning, not a refusal.
  const std::string old = PolicyPath("old");
  EXPECT_EQ(Refusal({{"rmpc_rl", "rmpc_rl", std::nullopt, old}}, run, false, &warnings), "");
  EXPECT_NE(warnings.find("has no settings file " + PolicySettingsPath(old)), std::string::npos) << warnings;
}

TEST(PolicySettings, BrokenSidecarNamesFileAndLine) {
  const std::string policy = PolicyPath("broken");
  std::ofstream(PolicySettingsPath(policy)) << "# comment\nmpc.objective: paper\nmpc.objective=paper\n";
  try {
    ReadPolicySettings(PolicySettingsPath(policy));
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(PolicySettingsPath(policy) + ":3: expected 'key: value'"), std::string::npos)
        << e.what();
  }
  std::ofstream(PolicySettingsPath(policy)) << "mpc.colour: red\n";
  EXPECT_THROW(ReadPolicySettings(PolicySettingsPath(policy)), ConfigError);
}

}  // namespace
}  // namespace ecodrive
