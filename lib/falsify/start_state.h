#pragma once
/// @file Brake-savable start states: the claim (lib/safety/README.md, "Brake-savability row")
/// covers a CAV that starts in a state the certifier's own check calls savable, so the
/// falsifier draws only such states.

#include "lib/config/experiment_config.h"

namespace ecodrive {

/// The true state at k = 0: bumper gap s_pc (m) and the two speeds (m/s).
struct StartState {
  double gap = 0.0, v_c = 0.0, v_p = 0.0;
};

/// Whether the certifier finds (gap, v_c, v_p) brake-savable for EVERY measurement within
/// the world's bounds: BrakeSavableInputBound(...).savable at the pessimistic measurement
/// (gap − b_s, v_p − b_v), lowered by mpc.disturbance_bound as the certifier lowers it,
/// against mpc.leader_decel_max. Savability is monotone in the gap and the leader speed, so
/// the pessimistic measurement decides.
bool SavableForEveryMeasurement(const ExperimentConfig& config, double gap, double v_c, double v_p);

/// The smallest gap (to 1e-9 m) at which SavableForEveryMeasurement holds for (v_c, v_p).
double SmallestSavableGap(const ExperimentConfig& config, double v_c, double v_p);

/// A start state from normalised parameters: v_c = θ_vc · falsify.speed_max, the leader at
/// v_p (set by its profile), gap = SmallestSavableGap + 1e-6 + falsify.start_gap_range · θ_gap²
/// (squared: half the draws within a quarter of the range, near the savable boundary).
StartState DrawSavableStart(const ExperimentConfig& config, double theta_gap, double theta_vc, double v_p);

}  // namespace ecodrive
