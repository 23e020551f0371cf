#include <gtest/gtest.h>

#include <algorithm>

#include "lib/config/config_error.h"
#include "lib/experiment/certification_stage.h"
#include "lib/experiment/controller_factory.h"
#include "lib/experiment/model_assumptions.h"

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
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("idm"), std::string::npos) << e.what();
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
  edge.world.disturbance.prediction_bound = 0.2002;
  EXPECT_NE(DisturbanceError(edge), "");
  // A predictor whose error is not bounded by configuration is labelled at run time instead.
  edge.world.disturbance.predictor = "constant_speed";
  EXPECT_EQ(DisturbanceError(edge), "");
}

}  // namespace
}  // namespace ecodrive
