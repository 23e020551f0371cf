// The stage form of the condensed QP's rows (staged_rows.h) against the dense matrices it
// replaces on the solver's hot path, for random decisions and predictions.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "lib/safety/staged_rows.h"
#include "lib/safety/tube_qp.h"
#include "lib/safety/tube_sets.h"

namespace ecodrive {
namespace {

Eigen::VectorXd Random(int n, std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> U(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = U(rng);
  return v;
}

TEST(StagedRows, EqualTheDenseProductsForBothFormulationsAndRowSets) {
  std::mt19937_64 rng(11);
  for (const MpcConfig& mpc : {MpcConfig{}, MpcConfig::PaperFormulation()}) {
    const TubeSets sets = ComputeTubeSets(mpc, DynamicsConfig{});
    for (const AppliedInputRows rows : {AppliedInputRows{false, false}, AppliedInputRows{true, false},
                                        AppliedInputRows{true, true}, AppliedInputRows{false, true}}) {
      const CondensedQp qp = BuildCondensedQp(sets, mpc.horizon, RlObjective(mpc), rows);
      ASSERT_TRUE(HasStageForm(qp));
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd z = Random(qp.n, rng, 10.0), ap = Random(qp.N, rng, 3.0);
        Eigen::VectorXd xs, gz, rows;
        ConstraintProduct(qp, z, &xs, &gz);
        const Eigen::VectorXd dense_gz = qp.G * z;
        EXPECT_LE((gz - dense_gz).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + dense_gz.cwiseAbs().maxCoeff()));
        NominalStates(qp, &z, &ap, &xs);
        const Eigen::VectorXd plan = qp.S * z + qp.Ca2 * ap;
        EXPECT_LE((xs - plan).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + plan.cwiseAbs().maxCoeff()));
        NominalStates(qp, nullptr, &ap, &xs);
        StagedRowValues(qp, xs, nullptr, &rows);
        const Eigen::VectorXd ha = qp.Ha * ap;
        EXPECT_LE((rows + ha).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + ha.cwiseAbs().maxCoeff()));
      }
    }
  }
}

TEST(StagedRows, AWrongStageFormIsRefused) {
  const MpcConfig mpc;
  const TubeSets sets = ComputeTubeSets(mpc, DynamicsConfig{});
  CondensedQp qp = BuildCondensedQp(sets, mpc.horizon, RlObjective(mpc), AppliedInputRows{true, true});
  EXPECT_NO_THROW(VerifyStagedRows(qp));
  CondensedQp wrong_row = qp;
  wrong_row.row_a(qp.terminal_offset, 0) += 1e-3;  // one terminal row
  EXPECT_THROW(VerifyStagedRows(wrong_row), std::logic_error);
  CondensedQp wrong_dynamics = qp;
  wrong_dynamics.Bc(1) *= 1.0001;
  EXPECT_THROW(VerifyStagedRows(wrong_dynamics), std::logic_error);
  CondensedQp none = qp;
  none.row_a.resize(0, 2);
  EXPECT_FALSE(HasStageForm(none));
  EXPECT_THROW(VerifyStagedRows(none), std::logic_error);
}

}  // namespace
}  // namespace ecodrive
