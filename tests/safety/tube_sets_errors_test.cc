// Errors of ComputeTubeSets name the mpc.* / world.dynamics.* keys involved and what was expected.
#include <gtest/gtest.h>

#include <string>

#include "lib/safety/tube_sets.h"

namespace ecodrive {
namespace {

std::string TubeSetMessage(const MpcConfig& mpc, const DynamicsConfig& dynamics = {}) {
  try {
    ComputeTubeSets(mpc, dynamics);
  } catch (const TubeSetError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(TubeSetErrors, NominalTerminalSetOutsideXNamesTheKeyNotTheIterationLimit) {
  // The boundary comes from the tube itself: 0 ∈ int X̄ iff x1_min + max_{z∈Z} z1 < 0.
  const MpcConfig paper = MpcConfig::PaperFormulation();
  const double z1_hi = ComputeTubeSets(paper, {}).Z.Support({1, 0});
  ASSERT_GT(z1_hi, 0.0);

  MpcConfig inside = paper;
  inside.x1_min = -z1_hi - 0.05;
  EXPECT_EQ(TubeSetMessage(inside), "");

  for (const double x1_min : {-z1_hi + 0.05, 5.0}) {
    MpcConfig outside = paper;
    outside.x1_min = x1_min;
    const std::string m = TubeSetMessage(outside);
    EXPECT_TRUE(Has(m, "mpc.x1_min = ")) << m;
    EXPECT_TRUE(Has(m, "mpc.x1_min < ")) << m;
    EXPECT_TRUE(Has(m, "does not help")) << m;
    EXPECT_FALSE(Has(m, "(raise mpc.terminal_max_iterations")) << m;
  }

  MpcConfig x2 = paper;
  x2.x2_min = 0.1;
  const std::string m = TubeSetMessage(x2);
  EXPECT_TRUE(Has(m, "mpc.x2_min = 0.1")) << m;
}

TEST(TubeSetErrors, IterationLimitStillSuggestsMoreIterations) {
  MpcConfig nominal = MpcConfig::PaperFormulation();
  nominal.terminal_max_iterations = 1;
  EXPECT_TRUE(Has(TubeSetMessage(nominal), "mpc.terminal_max_iterations = 1 iterations (raise"));
  MpcConfig robust;  // the safe formulation's robust X_f
  ASSERT_EQ(robust.terminal_set, TerminalSetKind::kRobust);
  robust.terminal_max_iterations = 1;
  EXPECT_TRUE(Has(TubeSetMessage(robust), "mpc.terminal_max_iterations = 1 iterations (raise"));
}

TEST(TubeSetErrors, RiccatiNonConvergenceNamesTheWeightsAndTheStep) {
  MpcConfig c;
  c.r = 1e30;  // the closed loop is the open-loop double integrator: P grows without settling
  const std::string m = TubeSetMessage(c);
  EXPECT_TRUE(Has(m, "Riccati recursion did not converge")) << m;
  EXPECT_TRUE(Has(m, "mpc.r = 1e+30")) << m;
  EXPECT_TRUE(Has(m, "mpc.q1")) << m;
  EXPECT_TRUE(Has(m, "world.dynamics.tau = 0.5")) << m;
}

TEST(TubeSetErrors, SlowClosedLoopNamesTheWeightsAndEpsilon) {
  MpcConfig c;
  c.r = 1e10;  // converges, but ρ(A + B K) ≈ 1: the mRPI series does not reach ε
  const std::string m = TubeSetMessage(c);
  EXPECT_TRUE(Has(m, "tube Z")) << m;
  EXPECT_TRUE(Has(m, "mpc.r = 1e+10")) << m;
  EXPECT_TRUE(Has(m, "mpc.mrpi_epsilon")) << m;
}

TEST(TubeSetErrors, TooSmallEpsilonNamesIt) {
  MpcConfig c;
  c.mrpi_epsilon = 1e-8;
  const std::string m = TubeSetMessage(c);
  EXPECT_TRUE(Has(m, "not robust positively invariant")) << m;
  EXPECT_TRUE(Has(m, "mpc.mrpi_epsilon = 1e-08")) << m;
}

}  // namespace
}  // namespace ecodrive
