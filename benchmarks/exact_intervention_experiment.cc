// The exact-minimal-intervention experiment of issue 21 with the default MpcConfig (the
// savable row, the speed-limit row) and mpc.objective = min_intervention: random states where
// the independent LP (tests/safety/exact_intervention_reference.h) says u_L is achievable,
// how many have a row on ū₀ active in the weighted QP, and how many certified u_s lie within
// 1e-9 of u_L. Not a timed test: one run takes minutes (the LP is Ipopt, twice per state).
//
//   build/bin/exact_intervention_experiment [STATES [OUTSIDE [SEED [HORIZON]]]]
//
// Defaults 1000, 200, 21, 50. Exit status 0 iff every state inside the range is certified
// with |u_s − u_L| ≤ 1e-9, at least half have a row on ū₀ active, every one beyond it is
// certified within 1e-6 (the LP's accuracy) of the range's end, and no certified plan breaks
// G z ≤ h.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/safety/exact_intervention_reference.h"

namespace {

const char* StepName(ecodrive::ExactInterventionStep s) {
  using ecodrive::ExactInterventionStep;
  switch (s) {
    case ExactInterventionStep::kAlreadyExact: return "already_exact";
    case ExactInterventionStep::kCombined: return "combined";
    case ExactInterventionStep::kClosest: return "closest";
    case ExactInterventionStep::kCombinationRejected: return "combination_rejected";
    case ExactInterventionStep::kSecondNotSolved: return "second_not_solved";
  }
  return "?";
}

int ArgOr(int argc, char** argv, int i, int fallback) { return argc > i ? std::atoi(argv[i]) : fallback; }

}  // namespace

int main(int argc, char** argv) {
  using namespace ecodrive;
  const int states = ArgOr(argc, argv, 1, 1000), outside = ArgOr(argc, argv, 2, 200);
  const unsigned seed = static_cast<unsigned>(ArgOr(argc, argv, 3, 21));
  const int horizon = ArgOr(argc, argv, 4, 50);
  const MpcConfig config = exact_reference::MinInterventionConfig(horizon);
  const TubeMpc mpc(config, DynamicsConfig{});
  std::printf(
      "MpcConfig: the default (brake_savable %d, respect_speed_limit %d, stop_aware %d, backup %s) with "
      "objective min_intervention, N = %d, seed %u\n",
      config.brake_savable, config.respect_speed_limit, config.stop_aware, ChoiceText(config.backup).c_str(), horizon,
      seed);
  const exact_reference::ExactCheckCounts c = exact_reference::RunExactCheck(mpc, states, outside, seed);
  std::printf("states with u_L inside the LP's range: %d (asked %d)\n", c.states, states);
  std::printf("  with a row on u0 active in the weighted QP: %d (the upper row: %d; speed limit binding: %d)\n",
              c.first_input_row, c.upper_row_active, c.speed_limited);
  std::printf("  where the weighted QP alone missed u_L by > 1e-9: %d; weighted QP not verified: %d\n",
              c.weighted_missed, c.weighted_unsolved);
  std::printf("  certified with |u_s - u_L| <= 1e-9: %d; not certified: %d; max |u_s - u_L| %.3g\n", c.exact,
              c.not_certified, c.max_error);
  std::printf("states with u_L beyond the range: %d (asked %d), max |u_s - end| %.3g\n", c.outside, outside,
              c.max_outside_error);
  std::printf("certified plans breaking G z <= h: %d; draws braking without a QP (u_up <= u_b): %d\n",
              c.plan_violations, c.skipped_braking);
  for (const auto& m : c.misses)
    std::printf("  miss: x = (%.6g, %.6g) v_c %.6g u_L %.12g u_s %.12g range [%.9g, %.9g] u_up %.9g status %s "
                "step %s\n",
                m.x(0), m.x(1), m.v_c, m.u_l, m.u_s, m.lo, m.hi, m.u_up, ToString(m.status).c_str(),
                StepName(m.step));
  const bool ok = c.states == states && c.exact == c.states && 2 * c.first_input_row >= c.states &&
                  c.outside == outside && c.max_outside_error <= 1e-6 && c.plan_violations == 0 &&
                  c.not_certified == 0;
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
