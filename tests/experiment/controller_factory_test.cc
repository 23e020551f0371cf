#include <gtest/gtest.h>

#include <algorithm>

#include "lib/config/config_error.h"
#include "lib/loop/certification_stage.h"
#include "lib/control/controller_registry.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/control/model_assumptions.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

TEST(ControllerFactory, BuildsIdmAndRejectsUnknownNames) {
  ExperimentConfig config;
  EXPECT_EQ(MakeController("idm", config)->Name(), "idm");
  const auto names = ControllerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "idm"), names.end());
  try {
    MakeController("no_such_controller", config);
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("idm"), std::string::npos) << e.what();
  }
}

// A tube MPC model given in ControllerOptions is the one the controller uses (shared by two
// controllers, as the evaluation shares it), and it drives the episode exactly as a model the
// controller builds itself.
TEST(ControllerFactory, SharedTubeMpcModelDrivesTheEpisodeAsAnOwnOne) {
  ExperimentConfig config;
  config.world.episode_steps = 60;
  const auto pool = std::make_shared<LeaderPool>(LoadLeaderPool(config.world.leader, "", config.world.dynamics.tau, 4));
  auto run = [&](Controller& controller) {
    WorldOptions wo;
    wo.seed = 7;
    VecWorld world(config.world, pool, wo);
    return RunEpisode(world, 0, controller);
  };
  ControllerOptions shared;
  shared.tube_mpc = std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics);
  const auto own = MakeController("rmpc", config);
  const auto first = MakeController("rmpc", config, shared), second = MakeController("rmpc", config, shared);
  EXPECT_EQ(shared.tube_mpc.use_count(), 3);  // held by both controllers
  const EpisodeTrace a = run(*own), b = run(*first), c = run(*second);
  ASSERT_EQ(a.rows.size(), 60u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  ASSERT_EQ(c.rows.size(), a.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    EXPECT_EQ(b.rows[k].u_cmd, a.rows[k].u_cmd) << k;
    EXPECT_EQ(c.rows[k].u_cmd, a.rows[k].u_cmd) << k;
    EXPECT_EQ(b.rows[k].status, a.rows[k].status) << k;
    EXPECT_EQ(b.rows[k].x1, a.rows[k].x1) << k;
  }
}

std::string DisturbanceError(const ExperimentConfig& c) {
  try {
    RequireDisturbanceWithinMpcBound(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// D4: the world's configured noise must fit the MPC's W unless a stress test says otherwise.
TEST(ModelAssumptions, WorldNoiseBeyondTheMpcsDisturbanceBoundIsRefused) {
  ExperimentConfig c;
  // The paper's numbers (tau = 0.5): |w1| <= 0.1 + 0.5*0.2 + 0.125*0.2 = 0.225 <= 0.3 and
  // |w2| <= 0.2 + 0.5*0.2 = 0.3 <= 0.3 (equality).
  EXPECT_EQ(DisturbanceError(c), "");
  c.world.disturbance.measurement_bound_s = 100.0;
  const std::string big = DisturbanceError(c);
  EXPECT_NE(big.find("mpc.disturbance_bound"), std::string::npos) << big;
  EXPECT_NE(big.find("world.disturbance.beyond_mpc_bound"), std::string::npos) << big;
  EXPECT_THROW(MakeController("rmpc", c), ConfigError);
  EXPECT_THROW(CertificationStage(c, 1), ConfigError);
  EXPECT_EQ(MakeController("idm", c)->Name(), "idm");  // no certificate, nothing to check
  c.world.disturbance.beyond_mpc_bound = true;  // a stress test, on purpose
  EXPECT_EQ(DisturbanceError(c), "");
  // W = {0} with noise on; fine once the noise is off.
  ExperimentConfig zero;
  zero.mpc.disturbance_bound = 0.0;
  EXPECT_NE(DisturbanceError(zero), "");
  zero.world.disturbance.enabled = false;
  EXPECT_EQ(DisturbanceError(zero), "");
  // w2 = b_v + tau n_p just above c_w: 0.2 + 0.5 * 0.2002 = 0.3001 > 0.3.
  ExperimentConfig edge;
  edge.world.disturbance.predictor = PvPredictor::kNoisyTruth;  // the preview whose noise n_p is bounded
  edge.world.disturbance.prediction_bound = 0.2002;
  EXPECT_NE(DisturbanceError(edge), "");
  // A predictor whose error is not bounded by configuration is labelled at run time instead.
  edge.world.disturbance.predictor = PvPredictor::kConstantSpeed;
  EXPECT_EQ(DisturbanceError(edge), "");
}

}  // namespace
}  // namespace ecodrive
