// Robust control invariance against closed forms (a decoupled integrator embedded in 2-D) and
// against an independent sampled check of the defining property.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "lib/geometry/robust_control_invariant.h"

namespace ecodrive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x1⁺ = x1 + u + a, x2⁺ = x2 (inert), inside C = [−1, 1]².
ScalarInputSystem2d Integrator(double u_bound, double a_bound) {
  ScalarInputSystem2d s;
  s.b = {1.0, 0.0};
  s.e = {1.0, 0.0};
  s.u_lo = -u_bound;
  s.u_hi = u_bound;
  s.a_lo = -a_bound;
  s.a_hi = a_bound;
  return s;
}

TEST(RobustPreSet, IntegratorClosedForm) {
  // Pre([−r, r]) = {x1 : ∃|u| ≤ ū: |x1 + u| ≤ r − ā} = [−(r − ā + ū), r − ā + ū].
  const Polyhedron2d C = Polyhedron2d::Box({-1, -1}, {1, 1});
  const Polyhedron2d pre = RobustPreSet(Integrator(0.2, 0.3), C);
  EXPECT_NEAR(pre.Support({1, 0}), 0.9, 1e-12);
  EXPECT_NEAR(pre.Support({-1, 0}), 0.9, 1e-12);
  EXPECT_NEAR(pre.Support({0, 1}), 1.0, 1e-12);
}

TEST(MaximalRobustControlInvariantSet, InputStrongerThanDisturbanceKeepsC) {
  const Polyhedron2d C = Polyhedron2d::Box({-1, -1}, {1, 1});
  const auto r = MaximalRobustControlInvariantSet(Integrator(0.4, 0.3), C, 50);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NEAR(r.set.Support({1, 0}), 1.0, 1e-12);
}

TEST(MaximalRobustControlInvariantSet, DisturbanceStrongerThanInputLeavesNothing) {
  // Each iteration removes ā − ū = 0.1 from each side: empty after 10.
  const Polyhedron2d C = Polyhedron2d::Box({-1, -1}, {1, 1});
  const auto r = MaximalRobustControlInvariantSet(Integrator(0.2, 0.3), C, 50);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.set.IsEmpty());
}

TEST(MaximalRobustControlInvariantSet, UnboundedDisturbanceOnOneSideIsHandled) {
  // a ∈ [−0.1, ∞) pushes x1 up without bound: with C bounded above nothing survives; with
  // C = {x1 ≥ −1} (unbounded above) the set is C itself.
  auto sys = Integrator(0.2, 0.1);
  sys.a_hi = kInf;
  EXPECT_TRUE(RobustPreSet(sys, Polyhedron2d::Box({-1, -1}, {1, 1})).IsEmpty());
  const Polyhedron2d half = Polyhedron2d::Box({-1, -kInf}, {kInf, kInf});
  const auto r = MaximalRobustControlInvariantSet(sys, half, 10);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(-r.set.Support({-1, 0}), -1.0, 1e-12);
  EXPECT_FALSE(r.set.IsBounded());
}

TEST(MaximalRobustControlInvariantSet, DoubleIntegratorSetHoldsItsDefinitionOnSamples) {
  // x⁺ = [[1, 1], [0, 1]] x + [0.5, 1] u + [0.5, 1] a, |u| ≤ 1, |a| ≤ 0.5, C = {|x| ≤ 5}.
  ScalarInputSystem2d s;
  s.A << 1, 1, 0, 1;
  s.b = {0.5, 1.0};
  s.e = {0.5, 1.0};
  s.u_lo = -1;
  s.u_hi = 1;
  s.a_lo = -0.5;
  s.a_hi = 0.5;
  const auto r = MaximalRobustControlInvariantSet(s, Polyhedron2d::Box({-5, -5}, {5, 5}), 200);
  ASSERT_TRUE(r.converged);
  ASSERT_FALSE(r.set.IsEmpty());
  EXPECT_LE(RobustControlInvarianceViolation(s, r.set), 1e-9);
  // Independent check: for sampled x in the set, some u on a fine grid keeps both extreme
  // disturbances (enough by convexity) inside.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-5, 5);
  int inside = 0;
  for (int t = 0; t < 4000; ++t) {
    const Eigen::Vector2d x(U(rng), U(rng));
    bool has_u = false;
    for (int i = 0; i <= 2000 && !has_u; ++i) {
      const double u = -1.0 + 2.0 * i / 2000.0;
      has_u = r.set.Contains(s.A * x + s.b * u + s.e * s.a_lo, 1e-6) &&
              r.set.Contains(s.A * x + s.b * u + s.e * s.a_hi, 1e-6);
    }
    if (r.set.MaxViolation(x) <= 0) {
      ++inside;
      EXPECT_TRUE(has_u) << x.transpose();
    }
  }
  EXPECT_GT(inside, 100);
}

}  // namespace
}  // namespace ecodrive
