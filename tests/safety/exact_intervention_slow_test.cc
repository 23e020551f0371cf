// The target of issue 21 for the exact minimal intervention, at the default horizon N = 50 with
// the default formulation (savable row, speed-limit row): 1000 random states where the
// independent LP (exact_intervention_reference.h) says u_L is achievable, at least half with a
// row on ū₀ active in the weighted QP: |u_s − u_L| ≤ 1e-9. The same run with the counts
// printed: benchmarks/exact_intervention_experiment.cc.
#include <gtest/gtest.h>

#include "tests/safety/exact_intervention_expect.h"

namespace ecodrive {
namespace {

TEST(ExactInterventionSlow, ThousandStatesAtTheDefaultHorizon) {
  const TubeMpc mpc(exact_reference::MinInterventionConfig(/*horizon=*/50), DynamicsConfig{});
  exact_reference::ExpectExact(exact_reference::RunExactCheck(mpc, /*certifiable=*/1000, /*outside=*/200, /*seed=*/21),
                               1000, 200, 50);
}

}  // namespace
}  // namespace ecodrive
