#pragma once
/// @file The falsifier's leader profiles: four families, each a map from normalised
/// parameters θ ∈ [0, 1]ⁿ to a speed profile whose true accelerations stay inside the stated
/// bounds, so that a search (random draws, perturbations) never leaves them.

#include <string>
#include <vector>

#include "lib/world/leader_profile.h"

namespace ecodrive {

/// What every profile obeys: a(k) ∈ [−decel_max, accel_max], v(k) ∈ [0, speed_max].
struct LeaderBounds {
  double decel_max = 4.5;   ///< m/s² (magnitude)
  double accel_max = 2.5;   ///< m/s²
  double speed_max = 35.0;  ///< m/s
  double hard_stop_speed_min = 20.0;  ///< hard_stop starts in [this, speed_max], m/s
  double tau = 0.5;         ///< s
  double duration = 60.0;   ///< s (the profile has round(duration/τ) + 1 samples)
};

/// The families: "stop_and_go" (three cycles: brake to standstill, stand, accelerate to a
/// speed, cruise), "oscillation" (a sinusoidal speed tracked within the bounds), "hard_stop"
/// (cruise at 20–35 m/s, then brake to standstill and stay), "random_piecewise" (twelve
/// segments of constant acceleration). Throws std::invalid_argument for another name.
int FamilyParameterCount(const std::string& family);

/// The profile of `family` at θ (size FamilyParameterCount; values are clamped to [0, 1]).
/// `v0` is the leader's start speed where the family does not set it (hard_stop sets it from
/// θ, oscillation from its mean, amplitude and phase). Accelerations are the commanded ones
/// clipped to the bounds, speeds clipped to [0, speed_max]; rounding is corrected so that
/// LeaderProfile::accel stays inside the bounds exactly.
LeaderProfile MakeFamilyProfile(const std::string& family, const std::vector<double>& theta, double v0,
                                const LeaderBounds& bounds, int id = 0);

/// Integrates commanded accelerations from v0: v(k+1) = v(k) + τ clip(a(k)), clipped to
/// [0, speed_max] (a clip only shrinks |a|); what every family builds on.
std::vector<double> IntegrateWithinBounds(double v0, const std::vector<double>& accel_command,
                                          const LeaderBounds& bounds);

}  // namespace ecodrive
