// Tests of the mRPI outer approximation and the Gilbert–Tan MPI set against closed forms.
#include "lib/geometry/invariant_sets.h"

#include <gtest/gtest.h>

namespace ecodrive {
namespace {

TEST(MinimalRpi, ScaledIdentityHasTheGeometricSeriesBox) {
  // x⁺ = a x + w, |w|∞ ≤ c: the mRPI set is the box c/(1 − a).
  const double a = 0.5, c = 0.3, eps = 1e-4;
  const Eigen::Matrix2d A = a * Eigen::Matrix2d::Identity();
  const Polyhedron2d W = Polyhedron2d::Box({-c, -c}, {c, c});
  const MrpiApproximation Z = MinimalRpiOuterApproximation(A, W, eps);
  const double exact = c / (1 - a);
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1)}) {
    EXPECT_GE(Z.set.Support(d), exact - 1e-12);
    EXPECT_LE(Z.set.Support(d), exact + eps);
  }
  EXPECT_LE(RpiViolation(A, Z.set, W), 1e-12);
}

TEST(MinimalRpi, RotatingContractionIsRobustInvariantOnItsVertices) {
  Eigen::Matrix2d A;
  A << 0.6, -0.5, 0.4, 0.5;  // complex eigenvalues, ρ < 1
  ASSERT_LT(A.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  const Polyhedron2d W = Polyhedron2d::Box({-0.3, -0.2}, {0.3, 0.2});
  const MrpiApproximation Z = MinimalRpiOuterApproximation(A, W, 1e-5);
  const auto zv = Z.set.Vertices();
  const auto wv = W.Vertices();
  for (const auto& z : zv)
    for (const auto& w : wv) EXPECT_TRUE(Z.set.Contains(A * z + w, 1e-9));
  // Contains W (the first term) and the two-step reachable set A W ⊕ W.
  EXPECT_TRUE(Z.set.Contains(MinkowskiSum(W, W.LinearMap(A))));
}

TEST(MaximalInvariant, ShiftRegisterClosedForm) {
  // x⁺ = (x2, 0) in C = {|x1| ≤ 1, |x2| ≤ 2}: O∞ = {|x1| ≤ 1, |x2| ≤ 1}.
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  const MaximalInvariantSet O =
      MaximalPositivelyInvariantSet(A, Polyhedron2d::Box({-1, -2}, {1, 2}), 50);
  ASSERT_TRUE(O.converged);
  EXPECT_NEAR(O.set.Support({0, 1}), 1.0, 1e-12);
  EXPECT_NEAR(O.set.Support({0, -1}), 1.0, 1e-12);
  EXPECT_NEAR(O.set.Support({1, 0}), 1.0, 1e-12);
  EXPECT_LE(InvarianceViolation(A, O.set), 1e-12);
}

TEST(MaximalInvariant, InvariantSetIsReturnedUnchangedAndResultIsInvariant) {
  const Polyhedron2d C = Polyhedron2d::Box({-1, -1}, {1, 1});
  const MaximalInvariantSet O = MaximalPositivelyInvariantSet(0.5 * Eigen::Matrix2d::Identity(), C, 10);
  ASSERT_TRUE(O.converged);
  EXPECT_EQ(O.iterations, 0);
  EXPECT_TRUE(O.set.Contains(C) && C.Contains(O.set));
  Eigen::Matrix2d A;
  A << 1.0, 0.5, -0.6, 0.4;
  ASSERT_LT(A.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  const MaximalInvariantSet R = MaximalPositivelyInvariantSet(A, C, 200);
  ASSERT_TRUE(R.converged);
  for (const auto& v : R.set.Vertices()) EXPECT_TRUE(R.set.Contains(A * v, 1e-9));
  EXPECT_TRUE(C.Contains(R.set));
}

}  // namespace
}  // namespace ecodrive
