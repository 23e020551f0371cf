// The contract of a registered controller, checked for every entry of the registry through
// the same closed loop (RunEpisode), in the manner of Crocoddyl's factory-driven tests: a
// controller added to the table is tested here without a line of this file changing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lib/config/config_error.h"
#include "lib/control/constraint_check.h"
#include "lib/control/controller_registry.h"
#include "lib/control/controller_spec.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

// An exported policy of the paper's scenario C (5 observations).
const std::string kPolicy = std::string(ECODRIVE_SOURCE_DIR) + "/results/policies/paper_rmpc_rl_s1.best.pt";

ExperimentConfig ContractConfig() {
  ExperimentConfig c;
  c.world.episode_steps = 40;
  c.mpc.horizon = 10;
  return c;
}

ControllerOptions OptionsFor(const ControllerDescriptor& d) {
  ControllerOptions o;
  if (d.needs_policy) o.policy_path = kPolicy;
  return o;
}

EpisodeTrace RunOnce(Controller& controller, const ExperimentConfig& c) {
  const auto pool = std::make_shared<LeaderPool>(LoadLeaderPool(c.world.leader, "", c.world.dynamics.tau, 4));
  WorldOptions wo;
  wo.seed = 11;
  VecWorld world(c.world, pool, wo);
  return RunEpisode(world, 0, controller);
}

class ControllerContract : public ::testing::TestWithParam<std::string> {
 protected:
  const ControllerDescriptor& d() const { return FindController(GetParam()); }
};

TEST_P(ControllerContract, RunsTheClosedLoopAsItsDescriptorSays) {
  const ExperimentConfig c = ContractConfig();
  const auto controller = MakeController(d().name, c, OptionsFor(d()));
  EXPECT_EQ(controller->Name(), d().name);
  const EpisodeTrace a = RunOnce(*controller, c);
  ASSERT_EQ(a.rows.size(), 40u);
  EXPECT_EQ(a.controller, d().name);
  for (const TrajectoryRow& r : a.rows) {
    ASSERT_TRUE(std::isfinite(r.u_cmd)) << r.k;
    ASSERT_EQ(r.extra.size(), a.extra_columns.size()) << r.k;
    // A certified controller reports a status every step and applies u_s ∈ U; an uncertified
    // one reports none.
    EXPECT_EQ(r.status.has_value(), d().certified) << r.k;
    if (d().certified) EXPECT_TRUE(InInputSet(c.mpc, r.u_cmd)) << r.k << " u " << r.u_cmd;
    // A policy's own action is recorded (NaN for controllers without one).
    if (d().needs_policy) EXPECT_TRUE(std::isfinite(r.u_rl)) << r.k;
  }
  // Reset forgets the last episode: the same episode again gives the same decisions.
  const EpisodeTrace b = RunOnce(*controller, c);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    EXPECT_EQ(b.rows[k].u_cmd, a.rows[k].u_cmd) << k;
    EXPECT_EQ(b.rows[k].status, a.rows[k].status) << k;
  }
}

TEST_P(ControllerContract, RefusesWhatItsDescriptorRequires) {
  ExperimentConfig c = ContractConfig();
  if (d().needs_policy) {
    EXPECT_THROW(MakeController(d().name, c), ConfigError);
    // The spec parser refuses it before anything runs, naming the label.
    try {
      ParseControllerSpecs({"x:" + d().name}, {}, {"eval.controllers", "--policy", true}, c);
      ADD_FAILURE() << "no error without a policy";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
    }
  }
  c.world.disturbance.measurement_bound_s = 100.0;  // noise far beyond the certificate's W
  if (d().certified) {
    EXPECT_THROW(MakeController(d().name, c, OptionsFor(d())), ConfigError);
  } else {
    EXPECT_EQ(MakeController(d().name, c, OptionsFor(d()))->Name(), d().name);  // nothing to certify
  }
}

TEST_P(ControllerContract, SpecsTakeItsDefaultScenario) {
  const ExperimentConfig c = ContractConfig();
  std::vector<std::string> policies;
  if (d().needs_policy) policies.push_back("a=" + kPolicy);
  const auto specs = ParseControllerSpecs({"a:" + d().name}, policies, {"eval.controllers", "--policy", true}, c);
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0].factory, d().name);
  EXPECT_EQ(specs[0].scenario, d().default_scenario.value_or(c.world.scenario));
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredController, ControllerContract, ::testing::ValuesIn(ControllerNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(ControllerRegistry, NamesAreUniqueAndUnknownOnesAreRefusedWithTheKnownList) {
  const auto names = ControllerNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) EXPECT_NE(names[i], names[j]);
  try {
    FindController("no_such_controller");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    for (const auto& n : names) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST(ControllerRegistry, EveryRowOfTheTableHasOneFactoryInTheTablesOrder) {
  // The LibTorch-free table (controller_table.cc) and the factories (controller_registry.cc)
  // are two lists keyed by name: neither may hold a name the other lacks.
  EXPECT_EQ(FactoryNames(), ControllerNames());
}

TEST(ControllerSpecs, OneParserOneErrorTypeForEveryBadSpec) {
  const ExperimentConfig c = ContractConfig();
  const ControllerSpecSource eval{"eval.controllers", "eval.policies / --policy", true};
  const ControllerSpecSource cosim{"cosim.controllers", "cosim.policies / --policy", false};
  const auto specs = ParseControllerSpecs({"idm", "c:idm:C", "r:rmpc"}, {}, eval, c);
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[1].label, "c");
  EXPECT_EQ(specs[1].factory, "idm");
  EXPECT_EQ(specs[1].scenario, WorldScenario::kC);
  EXPECT_FALSE(ParseControllerSpecs({"r:rmpc"}, {}, cosim, c)[0].scenario.has_value());
  for (const auto& [entries, policies, source] :
       std::vector<std::tuple<std::vector<std::string>, std::vector<std::string>, ControllerSpecSource>>{
           {{"a:rmpc:C:x"}, {}, eval},           // too many parts
           {{"a:rmpc:C"}, {}, cosim},            // no scenario in cosim
           {{":rmpc"}, {}, eval},                // no label
           {{"a:nope"}, {}, eval},               // unknown controller
           {{"a:rmpc:D"}, {}, eval},             // unknown scenario
           {{"a", "a:rmpc"}, {}, eval},          // duplicate label (a = an unknown factory too)
           {{"rmpc", "rmpc"}, {}, eval},         // duplicate label
           {{"rmpc"}, {"rmpc"}, eval},           // policy not LABEL=path
           {{"rmpc"}, {"b=p.pt"}, eval},         // policy for no label
       })
    EXPECT_THROW(ParseControllerSpecs(entries, policies, source, c), ConfigError) << entries[0];
}

}  // namespace
}  // namespace ecodrive
