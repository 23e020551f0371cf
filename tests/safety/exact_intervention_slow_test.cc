// The target of issue 21 for the exact minimal intervention, at the default horizon N = 50:
// 1000 random states where the independent LP (exact_intervention_check.h) says u_L is
// achievable, at least half with a row on ū₀ active in the weighted QP: |u_s − u_L| ≤ 1e-9.
#include <gtest/gtest.h>

#include "tests/safety/exact_intervention_check.h"

namespace ecodrive {
namespace {

TEST(ExactInterventionSlow, ThousandStatesAtTheDefaultHorizon) {
  const TubeMpc mpc(testing_exact::FilterConfig(/*horizon=*/50), DynamicsConfig{});
  testing_exact::ExpectExact(testing_exact::RunExactCheck(mpc, /*certifiable=*/1000, /*outside=*/200, /*seed=*/21),
                             1000, 200, 50);
}

}  // namespace
}  // namespace ecodrive
