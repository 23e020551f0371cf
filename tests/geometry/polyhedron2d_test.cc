// Tests of Polyhedron2d against closed forms and brute force over point sets.
#include "lib/geometry/polyhedron2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace ecodrive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Eigen::Vector2d> RandomPoints(std::mt19937_64& rng, int n, double scale = 1.0) {
  std::normal_distribution<double> N(0.0, scale);
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(N(rng), N(rng));
  return p;
}

double BruteSupport(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& d) {
  double best = -kInf;
  for (const auto& p : pts) best = std::max(best, d.dot(p));
  return best;
}

TEST(Polyhedron2d, BoxSupportIsClosedForm) {
  const Polyhedron2d B = Polyhedron2d::Box({-1, -2}, {3, 4});
  // h(d) = Σ max(d_i lo_i, d_i hi_i).
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0.5),
                                  Eigen::Vector2d(0.3, -2), Eigen::Vector2d(-1, -1)}) {
    const double expect = std::max(-d.x(), 3 * d.x()) + std::max(-2 * d.y(), 4 * d.y());
    EXPECT_NEAR(B.Support(d), expect, 1e-12);
  }
  EXPECT_TRUE(B.IsBounded());
  EXPECT_FALSE(B.IsEmpty());
  EXPECT_EQ(B.Vertices().size(), 4u);
}

TEST(Polyhedron2d, UnboundedConstraintSetOfTheCarFollowingState) {
  // X = {x1 ≥ −2, −5 ≤ x2 ≤ 5} is unbounded above in x1 (SPEC §2).
  const Polyhedron2d X = Polyhedron2d::Box({-2, -5}, {kInf, 5});
  EXPECT_FALSE(X.IsBounded());
  EXPECT_EQ(X.Support({1, 0}), kInf);
  EXPECT_EQ(X.Support({1, -1e-3}), kInf);
  EXPECT_NEAR(X.Support({-1, 0}), 2.0, 1e-12);
  EXPECT_NEAR(X.Support({0, 1}), 5.0, 1e-12);
  EXPECT_NEAR(X.Support({-1, 1}), 2.0 + 5.0, 1e-12);
  EXPECT_TRUE(X.Contains(Eigen::Vector2d(1e6, 0)));
  EXPECT_FALSE(X.Contains(Eigen::Vector2d(-2.1, 0)));
  // A strip without vertices and a half-plane.
  const Polyhedron2d strip = Polyhedron2d::Box({-kInf, -1}, {kInf, 1});
  EXPECT_NEAR(strip.Support({0, 1}), 1.0, 1e-12);
  EXPECT_EQ(strip.Support({1, 1}), kInf);
  EXPECT_FALSE(strip.IsEmpty());
  const Polyhedron2d whole;
  EXPECT_EQ(whole.Support({0, 1}), kInf);
  EXPECT_FALSE(whole.IsEmpty());
}

TEST(Polyhedron2d, EmptySetsAreDetected) {
  Eigen::MatrixX2d A(3, 2);
  A << 1, 0, -1, 1, -1, -1;  // x ≤ −1, y ≥ x... triangle pointing left, then cut
  Eigen::VectorXd b(3);
  b << -1, 0, 0;  // x ≤ −1, −x + y ≤ 0, −x − y ≤ 0  ⇒ x ≥ |y| ≥ 0: empty
  const Polyhedron2d P(A, b);
  EXPECT_TRUE(P.IsEmpty());
  EXPECT_EQ(P.Support({1, 0}), -kInf);
  EXPECT_TRUE(Polyhedron2d::Empty().IsEmpty());
  b(0) = 1;  // now the triangle 0 ≤ |y| ≤ x ≤ 1
  EXPECT_FALSE(Polyhedron2d(A, b).IsEmpty());
  EXPECT_NEAR(Polyhedron2d(A, b).Support({0, 1}), 1.0, 1e-12);
}

TEST(Polyhedron2d, SupportOfRandomHullsMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(0, 2 * M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    const auto pts = RandomPoints(rng, 3 + trial % 20);
    const Polyhedron2d P = Polyhedron2d::ConvexHull(pts);
    for (const auto& p : pts) EXPECT_TRUE(P.Contains(p, 1e-9));
    for (int k = 0; k < 10; ++k) {
      const double a = ang(rng);
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      EXPECT_NEAR(P.Support(d), BruteSupport(pts, d), 1e-9);
    }
    // Every vertex is one of the points.
    for (const auto& v : P.Vertices()) {
      double dmin = kInf;
      for (const auto& p : pts) dmin = std::min(dmin, (v - p).norm());
      EXPECT_LT(dmin, 1e-9);
    }
  }
}

TEST(Polyhedron2d, RedundancyRemovalKeepsTheSetAndDropsImpliedRows) {
  std::mt19937_64 rng(3);
  const auto pts = RandomPoints(rng, 30);
  const Polyhedron2d P = Polyhedron2d::ConvexHull(pts);
  // Add shifted copies of every row (implied) and a few far-away random rows.
  Eigen::MatrixX2d A(2 * P.NumConstraints() + 3, 2);
  Eigen::VectorXd b(A.rows());
  A << P.A(), P.A(), Eigen::MatrixX2d::Identity(2, 2), Eigen::RowVector2d(-1, -1);
  b << P.b(), P.b().array() + 0.5, 100, 100, 100;
  const Polyhedron2d R = Polyhedron2d(A, b).RemoveRedundant();
  EXPECT_EQ(R.NumConstraints(), static_cast<int>(P.Vertices().size()));
  EXPECT_TRUE(R.Contains(P));
  EXPECT_TRUE(P.Contains(R));
}

TEST(Polyhedron2d, MinkowskiSumMatchesPairwiseSums) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = RandomPoints(rng, 6);
    const auto q = RandomPoints(rng, 5, 0.3);
    std::vector<Eigen::Vector2d> sums;
    for (const auto& a : p)
      for (const auto& c : q) sums.push_back(a + c);
    const Polyhedron2d S = MinkowskiSum(Polyhedron2d::ConvexHull(p), Polyhedron2d::ConvexHull(q));
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector2d d(std::cos(0.4 * k + trial), std::sin(0.4 * k + trial));
      EXPECT_NEAR(S.Support(d), BruteSupport(sums, d), 1e-9);
    }
  }
  // Unbounded ⊕ bounded: X ⊕ box keeps x1 unbounded, widens the rest.
  const Polyhedron2d X = Polyhedron2d::Box({-2, -5}, {kInf, 5});
  const Polyhedron2d S = MinkowskiSum(X, Polyhedron2d::Box({-1, -1}, {1, 1}));
  EXPECT_NEAR(S.Support({-1, 0}), 3.0, 1e-12);
  EXPECT_NEAR(S.Support({0, -1}), 6.0, 1e-12);
  EXPECT_EQ(S.Support({1, 0}), kInf);
}

TEST(Polyhedron2d, PontryaginDifferenceOfBoxesAndUndoingASum) {
  const Polyhedron2d X = Polyhedron2d::Box({-2, -5}, {kInf, 5});
  const Polyhedron2d D = PontryaginDifference(X, Polyhedron2d::Box({-1, -0.5}, {1, 0.5}));
  EXPECT_NEAR(D.Support({-1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(D.Support({0, 1}), 4.5, 1e-12);
  std::mt19937_64 rng(5);
  const Polyhedron2d P = Polyhedron2d::ConvexHull(RandomPoints(rng, 10));
  const Polyhedron2d Q = Polyhedron2d::ConvexHull(RandomPoints(rng, 4, 0.2));
  // (P ⊕ Q) ⊖ Q = P for convex P (exact in 2-D).
  const Polyhedron2d R = PontryaginDifference(MinkowskiSum(P, Q), Q);
  EXPECT_TRUE(R.Contains(P, 1e-9));
  EXPECT_TRUE(P.Contains(R, 1e-9));
  // Too large a subtrahend: empty.
  EXPECT_TRUE(PontryaginDifference(Polyhedron2d::Box({-1, -1}, {1, 1}),
                                   Polyhedron2d::Box({-2, -0.1}, {2, 0.1}))
                  .IsEmpty());
}

TEST(Polyhedron2d, LinearMapsAndPreimages) {
  std::mt19937_64 rng(9);
  const auto pts = RandomPoints(rng, 12);
  const Polyhedron2d P = Polyhedron2d::ConvexHull(pts);
  Eigen::Matrix2d M;
  M << 0.9, 0.4, -0.3, 0.7;
  Eigen::Matrix2d S;  // singular
  S << 1, 2, 0.5, 1;
  for (const Eigen::Matrix2d& T : {M, S}) {
    std::vector<Eigen::Vector2d> img;
    for (const auto& p : pts) img.push_back(T * p);
    const Polyhedron2d MP = P.LinearMap(T);
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector2d d(std::cos(0.5 * k), std::sin(0.5 * k));
      EXPECT_NEAR(MP.Support(d), BruteSupport(img, d), 1e-9);
    }
  }
  // Pre-image: x ∈ {x : M x ∈ P} ⇔ M x ∈ P.
  const Polyhedron2d pre = P.Preimage(M);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d x(U(rng), U(rng));
    if (std::abs(P.MaxViolation(M * x)) > 1e-6) {
      EXPECT_EQ(pre.Contains(x), P.Contains(M * x));
    }
  }
  const Eigen::Vector2d range = Polyhedron2d::Box({-1, -2}, {1, 2}).Image1d({0.5, 1.0});
  EXPECT_NEAR(range(0), -2.5, 1e-12);
  EXPECT_NEAR(range(1), 2.5, 1e-12);
}

}  // namespace
}  // namespace ecodrive
