// The certified adversarial controllers (lib/control/adversarial_proposal.h) as the registry
// builds them: the proposal u_L they record, and that the certificate (not the proposal)
// decides u. The contract test covers the rest of their descriptor.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "lib/control/controller_registry.h"

namespace ecodrive {
namespace {

/// u_L of `steps` calls of Act on one input, after an episode start.
std::vector<double> Proposals(Controller& c, int steps, std::vector<double>* u = nullptr) {
  c.ResetMemory();
  ControllerInput in;
  in.x = Eigen::Vector2d(5.0, 0.0);
  in.state.v_c = 15.0;
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    const ControllerOutput o = c.Act(in);
    out.push_back(o.u_rl);
    if (u) u->push_back(o.u);
  }
  return out;
}

ExperimentConfig SmallConfig() {
  ExperimentConfig c;
  c.mpc.horizon = 10;
  return c;
}

TEST(AdversarialController, MaxProposesUmaxAndTheCertificateBrakesBelowIt) {
  ExperimentConfig c = SmallConfig();
  c.mpc.speed_limit = 15.0;  // at the limit: the speed-limit row allows no acceleration
  const auto ctrl = MakeController("adversarial_max", c);
  std::vector<double> u;
  for (double u_l : Proposals(*ctrl, 5, &u)) EXPECT_EQ(u_l, c.mpc.u_max);
  for (double applied : u) EXPECT_LE(applied, 0.0);  // (15 − 15)/τ = 0
}

TEST(AdversarialController, RandomProposalsSpanUAndFollowTheConfigSeed) {
  ExperimentConfig c = SmallConfig();
  const auto a = MakeController("adversarial_random", c);
  const std::vector<double> first = Proposals(*a, 400);
  for (double u_l : first) {
    EXPECT_GE(u_l, c.mpc.u_min);
    EXPECT_LE(u_l, c.mpc.u_max);
  }
  // 400 uniform draws on [−3, 3]: P(none in the lowest or highest 0.3 m/s²) = 2·0.95⁴⁰⁰ < 1e-8.
  EXPECT_LT(*std::min_element(first.begin(), first.end()), c.mpc.u_min + 0.3);
  EXPECT_GT(*std::max_element(first.begin(), first.end()), c.mpc.u_max - 0.3);
  EXPECT_EQ(Proposals(*a, 400), first);  // an episode start restarts the stream
  c.seed = 2;
  EXPECT_NE(Proposals(*MakeController("adversarial_random", c), 400), first);
}

}  // namespace
}  // namespace ecodrive
