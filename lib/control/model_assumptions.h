#pragma once
/// @file Load-time check of the world's configured noise against the certificate's
/// assumption w ∈ W = {‖w‖∞ ≤ mpc.disturbance_bound} (SPEC §3, §9).

#include "lib/config/experiment_config.h"

namespace ecodrive {

/// Throws ConfigError when the configured disturbance bounds of the world (measurement
/// noise b_s, b_v and, for the noisy_truth predictor, the prediction noise n_p) give a
/// componentwise bound on w (DisturbanceBound) beyond mpc.disturbance_bound: every step
/// could then leave the tube and the certificate guarantees nothing. The message names the
/// keys, both bounds and the opt-out world.disturbance.beyond_mpc_bound: true (a stress test).
/// Prediction errors of the constant_speed / constant_accel predictors and leaders that
/// leave the assumptions are not known here; the tube monitor labels those steps at run time.
/// Call it wherever a certifier is built from a config.
void RequireDisturbanceWithinMpcBound(const ExperimentConfig& config);

}  // namespace ecodrive
