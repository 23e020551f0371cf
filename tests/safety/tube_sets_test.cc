// Offline sets of the tube MPC against the SPEC §9 reference values and independent checks.
#include "lib/safety/tube_sets.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ecodrive {
namespace {

class DefaultSets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sets_ = new TubeSets(ComputeTubeSets(MpcConfig::PaperFormulation(), DynamicsConfig{})); }  // SPEC §9 values
  static void TearDownTestSuite() { delete sets_; }
  static TubeSets* sets_;
};
TubeSets* DefaultSets::sets_ = nullptr;

TEST_F(DefaultSets, ErrorDynamicsFromTheSpec) {
  // τ = h = 0.5: B = [0.125, 0.5], B_c = H B = [−0.125 − 0.25, −0.5].
  const ErrorDynamics& d = sets_->dynamics;
  EXPECT_DOUBLE_EQ(d.A(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(d.B(0), 0.125);
  EXPECT_DOUBLE_EQ(d.Bc(0), -0.375);
  EXPECT_DOUBLE_EQ(d.Bc(1), -0.5);
}

TEST_F(DefaultSets, LqrMatchesReferenceAndSolvesTheDare) {
  const LqrSolution& l = sets_->lqr;
  EXPECT_NEAR(l.K(0), 0.6406, 5e-4);
  EXPECT_NEAR(l.K(1), 1.0192, 5e-4);
  EXPECT_NEAR(l.spectral_radius, 0.641, 1e-3);
  EXPECT_NEAR(l.P(0, 0), 3.1819, 5e-4);
  EXPECT_NEAR(l.P(0, 1), 0.7357, 5e-4);
  EXPECT_NEAR(l.P(1, 1), 2.8544, 5e-4);
  // Residual recomputed here from the DARE's definition.
  const Eigen::Matrix2d& A = sets_->dynamics.A;
  const Eigen::Vector2d& B = sets_->dynamics.Bc;
  const Eigen::Matrix2d& P = l.P;
  const double S = 1.0 + B.dot(P * B);
  const Eigen::Matrix2d rhs = Eigen::Matrix2d::Identity() + A.transpose() * P * A -
                              (A.transpose() * P * B) * (B.transpose() * P * A) / S;
  EXPECT_LE((rhs - P).cwiseAbs().maxCoeff(), 1e-9);
  // Gain optimality condition: K = −(R + BᵀPB)⁻¹ BᵀPA.
  EXPECT_LE((l.K + (B.transpose() * P * A) / S).norm(), 1e-12);
}

TEST_F(DefaultSets, ZIsRobustInvariantOnItsVertices) {
  const Polyhedron2d& Z = sets_->Z;
  const Eigen::Matrix2d& AK = sets_->lqr.AK;
  const double c = MpcConfig{}.disturbance_bound;
  for (const auto& z : Z.Vertices())
    for (const Eigen::Vector2d& w : {Eigen::Vector2d(c, c), Eigen::Vector2d(c, -c),
                                    Eigen::Vector2d(-c, c), Eigen::Vector2d(-c, -c)})
      EXPECT_TRUE(Z.Contains(AK * z + w, 1e-9));
  EXPECT_LE(sets_->rpi_violation, 1e-9);
}

TEST_F(DefaultSets, ZExtentsMatchTheReference) {
  const Polyhedron2d& Z = sets_->Z;
  const Eigen::Vector2d Kt = sets_->lqr.K.transpose();
  EXPECT_NEAR(Z.Support({1, 0}), 1.183, 2e-3);
  EXPECT_NEAR(Z.Support({-1, 0}), 1.183, 2e-3);
  EXPECT_NEAR(Z.Support({0, 1}), 1.200, 2e-3);
  EXPECT_NEAR(Z.Support(Kt), 1.138, 2e-3);
  // Independent of the Minkowski sums: the series Σ_i h_W((A_Kⁱ)ᵀ d) = Σ_i c ‖(A_Kⁱ)ᵀ d‖₁
  // is the support of the exact mRPI set; Z is within ε (per unit ∞-ball) above it.
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Kt}) {
    double series = 0;
    Eigen::Matrix2d Ai = Eigen::Matrix2d::Identity();
    for (int i = 0; i < 400; ++i, Ai = sets_->lqr.AK * Ai) series += 0.3 * (Ai.transpose() * d).lpNorm<1>();
    EXPECT_GE(Z.Support(d), series - 1e-9);
    EXPECT_LE(Z.Support(d), series + MpcConfig{}.mrpi_epsilon * d.lpNorm<1>() + 1e-9);
  }
}

TEST_F(DefaultSets, TightenedBoundsAreBoundsMinusSupportOfZ) {
  // Support of Z computed independently from its vertices.
  const auto v = sets_->Z.Vertices();
  auto hz = [&](const Eigen::Vector2d& d) {
    double m = -1e300;
    for (const auto& p : v) m = std::max(m, d.dot(p));
    return m;
  };
  const MpcConfig c = MpcConfig::PaperFormulation();
  const Polyhedron2d& Xb = sets_->Xbar;
  EXPECT_NEAR(-Xb.Support({-1, 0}), c.x1_min + hz({-1, 0}), 1e-9);
  EXPECT_NEAR(Xb.Support({0, 1}), c.x2_max - hz({0, 1}), 1e-9);
  EXPECT_NEAR(-Xb.Support({0, -1}), c.x2_min + hz({0, -1}), 1e-9);
  const Eigen::Vector2d Kt = sets_->lqr.K.transpose();
  EXPECT_NEAR(sets_->Ubar(1), c.u_max - hz(Kt), 1e-9);
  EXPECT_NEAR(sets_->Ubar(0), c.u_min + hz(-Kt), 1e-9);
  // SPEC §9 reference: X̄ ≈ {x1 ≥ −0.817, |x2| ≤ 3.800}, Ū ≈ [−1.862, 1.862].
  EXPECT_NEAR(-Xb.Support({-1, 0}), -0.817, 2e-3);
  EXPECT_NEAR(Xb.Support({0, 1}), 3.800, 2e-3);
  EXPECT_NEAR(sets_->Ubar(1), 1.862, 2e-3);
  EXPECT_NEAR(sets_->Ubar(0), -1.862, 2e-3);
}

TEST_F(DefaultSets, TerminalSetIsInvariantAndAdmissible) {
  const Polyhedron2d& Xf = sets_->Xf;
  const Eigen::Matrix2d& AK = sets_->lqr.AK;
  const auto verts = Xf.Vertices();
  ASSERT_GE(verts.size(), 3u);
  for (const auto& x : verts) {
    EXPECT_TRUE(Xf.Contains(AK * x, 1e-9));
    EXPECT_TRUE(sets_->Xbar.Contains(x, 1e-9));
    const double u = sets_->lqr.K * x;
    EXPECT_LE(u, sets_->Ubar(1) + 1e-9);
    EXPECT_GE(u, sets_->Ubar(0) - 1e-9);
  }
  EXPECT_TRUE(Xf.Contains(Eigen::Vector2d::Zero()));
}

TEST(TubeSets, TooLargeDisturbanceNamesTheSetAndTheShortfall) {
  MpcConfig c;
  c.disturbance_bound = 0.6;  // Z doubles: K Z exceeds U? X̄ in x2: 2·2.4 < 10, Ū: 2·2.28 < 6
  c.u_min = -1.0;
  c.u_max = 1.0;
  try {
    ComputeTubeSets(c, DynamicsConfig{});
    FAIL() << "expected TubeSetError";
  } catch (const TubeSetError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Ū"), std::string::npos) << m;
    EXPECT_NE(m.find("short by"), std::string::npos) << m;
  }
  MpcConfig d;
  d.x2_max_hard = true;       // the paper's X, bounded in x2
  d.disturbance_bound = 1.5;  // x2 extent of Z ≈ 6 > 10/2
  try {
    ComputeTubeSets(d, DynamicsConfig{});
    FAIL() << "expected TubeSetError";
  } catch (const TubeSetError& e) {
    EXPECT_NE(std::string(e.what()).find("X̄"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ecodrive
