#pragma once
/// @file The recorded human follower of an NGSIM event as a baseline: its own consumption
/// through the same EV model as every simulated vehicle, and its initial state.

#include "lib/world/energy.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {

/// What the recorded follower did over the steps an evaluation case runs.
struct RecordedFollower {
  double gap0_m = 0.0;             ///< recorded spacing at t = 0 (front to the leader's rear), m
  double speed0 = 0.0;             ///< recorded follower speed at t = 0, m/s
  double kj_per_km = 0.0;          ///< whole case (NaN: never moved)
  double kj_per_km_steady = 0.0;   ///< without the first transient_s seconds (NaN: none left)
  /// the steady part minus K(v_end) − K(v(k0)) (EnergyModel::KineticEnergy), as the simulated
  /// vehicles' *_steady_kinetic_neutral columns (NaN: none left)
  double kj_per_km_steady_kinetic_neutral = 0.0;
};

/// The follower's speeds are resampled to τ by the linear interpolation of the leader
/// profiles (ResampleLinear, the only smoothing) and differentiated exactly as the world
/// integrates a vehicle: a(k) = (v(k+1) − v(k))/τ, E = Σ P_mot(v(k), a(k))·τ, distance
/// Σ (v(k) + v(k+1))/2·τ, over k = 0 … steps − 1 (fewer if the record is shorter); the
/// steady part starts at k0 = ⌈transient_s/τ⌉, as for the simulated vehicles.
RecordedFollower MeasureRecordedFollower(const CarFollowingPair& pair, const EnergyModel& energy, double tau,
                                         int steps, double transient_s);

}  // namespace ecodrive
