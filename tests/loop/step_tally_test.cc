// The step tally of a hand-made sequence of steps, counted by hand, and its summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "lib/loop/step_tally.h"

namespace ecodrive {
namespace {

StepRecord Step(double u_L, double u_s, std::optional<CertificationStatus> status) {
  StepRecord r;
  r.u_L = u_L;
  r.u_s = u_s;
  r.status = status;
  return r;
}

/// `r` with the verdicts of its transition.
StepRecord Transition(StepRecord r, bool x_in_X, bool x_next_in_X, std::optional<bool> w_in_W, bool judged = true) {
  r.x_in_X = x_in_X;
  r.x_next_in_X = x_next_in_X;
  r.w_in_W = w_in_W;
  r.judged = judged;
  return r;
}

TEST(StepTally, CountsAHandMadeSequenceOfStatusesAndTransitions) {
  using S = CertificationStatus;
  StepTally t;
  // 1. certified, corrected by 0.05 (no intervention), w ∈ W, X → X.
  StepRecord s1 = Transition(Step(1.0, 0.95, S::kCertified), true, true, true);
  s1.certify_ms = 2.0;
  t.Add(s1);
  // 2. shifted plan, corrected by 0.5 (intervention), w ∉ W, X → outside X.
  StepRecord s2 = Transition(Step(1.0, 0.5, S::kFallbackShiftedPlan), true, false, false);
  s2.certify_ms = 6.0;
  t.Add(s2);
  // 3. certified from outside X, corrected by 0.2, w ∈ W, still outside X: what the tube forbids.
  t.Add(Transition(Step(-1.0, -1.2, S::kCertified), false, false, true));
  // 4. brake backup without a u_L, realised u ∉ U, preview and prediction flags, a transition
  // the world cannot judge (a new leader): its X and W verdicts do not count.
  StepRecord s4 = Transition(Step(std::nan(""), -3.0, S::kBackupBrake), true, false, false, /*judged=*/false);
  s4.u_applied_in_U = false;
  s4.preview_beyond_bound = true;
  s4.prediction_error = true;
  t.Add(s4);
  // 5. uncertified (u_s = u_L); 6. infeasible and 7. invalid input, corrected by exactly the threshold.
  t.Add(Step(2.0, 2.0, std::nullopt));
  t.Add(Step(0.0, 0.0, S::kInfeasible));
  t.Add(Step(kInterventionThreshold, 0.0, S::kInvalidInput));

  EXPECT_EQ(t.steps, 7);
  EXPECT_EQ(t.violation_steps, 2);  // 2, 3 (4 is not judged)
  EXPECT_EQ(t.state_violations, 2);
  EXPECT_EQ(t.exits_from_X, 1);     // 2
  EXPECT_EQ(t.input_violations, 1); // 4 (counted whether judged or not)
  EXPECT_EQ(t.fallbacks, 4);        // 2, 4, 6, 7
  EXPECT_EQ(t.fallbacks_shifted_plan, 1);
  EXPECT_EQ(t.fallbacks_backup_brake, 1);
  EXPECT_EQ(t.fallbacks_linear_feedback, 1);
  EXPECT_EQ(t.fallbacks_invalid_input, 1);
  EXPECT_EQ(t.interventions, 2);    // 2 (0.5), 3 (0.2); 7 is at the threshold, not above it
  EXPECT_EQ(t.tube_flags, 1);       // 2
  EXPECT_EQ(t.violations_certified_in_W, 1);  // 3
  EXPECT_EQ(t.preview_flags, 1);
  EXPECT_EQ(t.prediction_error_flags, 1);
  EXPECT_DOUBLE_EQ(t.certify_ms_sum, 8.0);
  EXPECT_DOUBLE_EQ(t.certify_ms_max, 6.0);
  EXPECT_DOUBLE_EQ(t.certify_ms_mean(), 8.0 / 7.0);
  ASSERT_EQ(t.corrections.size(), 6u);  // every step with a u_L, in order
  EXPECT_NEAR(t.corrections[0], 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(t.corrections[1], 0.5);
  EXPECT_NEAR(t.corrections[2], 0.2, 1e-15);
  EXPECT_EQ(t.corrections[3], 0.0);

  const InterventionStats iv = t.Interventions();
  EXPECT_EQ(iv.steps, 6);
  EXPECT_NEAR(iv.frac_above, 2.0 / 6.0, 1e-15);
}

TEST(StepTally, SaveAndLoadRestoreEveryCounter) {
  StepTally t;
  StepRecord r = Transition(Step(1.0, 0.0, CertificationStatus::kBackupBrake), true, false, false);
  r.certify_ms = 1.5;
  t.Add(r);
  t.Add(Step(0.5, 0.5, CertificationStatus::kCertified));
  std::stringstream bytes;
  t.Save(bytes);
  StepTally u;
  u.Load(bytes, "test");
  std::stringstream again;
  u.Save(again);
  EXPECT_EQ(again.str(), bytes.str());
  EXPECT_EQ(u.steps, 2);
  EXPECT_EQ(u.fallbacks_backup_brake, 1);
  EXPECT_EQ(u.tube_flags, 1);
  EXPECT_EQ(u.corrections, t.corrections);
  StepTally truncated;
  std::stringstream short_bytes(bytes.str().substr(0, 10));
  EXPECT_ANY_THROW(truncated.Load(short_bytes, "test"));
}

TEST(InterventionStats, HandComputedMeanPercentileAndShare) {
  // Finite values 0, 0.05, 0.2, 0.3: mean 0.1375; two of four above 0.1; p95 at position
  // 0.95·3 = 2.85 between 0.2 and 0.3: 0.285 (numpy.percentile gives the same).
  const InterventionStats s = SummariseInterventions({0.3, std::nan(""), 0.0, 0.2, 0.05});
  EXPECT_EQ(s.steps, 4);
  EXPECT_DOUBLE_EQ(s.mean, 0.1375);
  EXPECT_DOUBLE_EQ(s.frac_above, 0.5);
  EXPECT_NEAR(s.p95, 0.285, 1e-15);
  // Exactly at the threshold is not above it; one value is its own percentile.
  const InterventionStats one = SummariseInterventions({kInterventionThreshold});
  EXPECT_EQ(one.frac_above, 0.0);
  EXPECT_EQ(one.p95, kInterventionThreshold);
  EXPECT_TRUE(std::isnan(SummariseInterventions({std::nan("")}).mean));
}

}  // namespace
}  // namespace ecodrive
