#pragma once
/// @file The bound behind recorded car-following segments (issue 24's SUMO bound: the CAV-only
/// optimum behind the leaders the `idm` CAVs met, cosim.record_leaders): the problem of one
/// segment, the recorded CAV's own inputs, and one replay that measures the recorded CAV and
/// the bound's inputs alike.

#include <vector>

#include "lib/bound/clairvoyant_bound.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive::bound {

/// The CAV-only problem of a recorded segment: the leader from its recorded speeds (ballistic
/// positions, s_p(k+1) = s_p(k) + τ (v_p(k) + v_p(k+1))/2, as SUMO moves it), the CAV's start
/// from the recorded gap and speed, its end at the recorded final speed (terminal_speed_c: the
/// window's kinetic energy is the recorded CAV's), follower_weight 0. The HDV the NLP still simulates is an
/// IDM driver (T = world.idm.time_headway) at s0 + T·v_c(0) behind the CAV at the CAV's speed,
/// in no objective. Throws std::invalid_argument if the segment is not sampled at τ.
BoundProblem ProblemBehindRecorded(const CarFollowingPair& segment, const WorldConfig& world, const MpcConfig& mpc,
                                   const TimeGapBand& band);

/// The recorded CAV's accelerations (v(k+1) − v(k))/τ, k = 0..N−1.
std::vector<double> RecordedInputs(const CarFollowingPair& segment, double tau);

/// The mean time gap gap/v_c over the samples with v_c ≥ 1 m/s of all segments (as evaluate's
/// mean_time_gap_s), s; NaN if there is none.
double RecordedMeanTimeGap(const std::vector<CarFollowingPair>& segments);

/// The CAV of `problem` under inputs u (exact double integrator) behind its leader.
struct CavReplay {
  std::vector<double> s_c, v_c;     ///< k = 0..N
  double energy_J = 0.0, distance_m = 0.0;
  double kinetic_change_J = 0.0;    ///< K(v_c(N)) − K(v_c(0))
  double kj_per_km = 0.0;
  /// E − (K(v_c(N)) − K(v_c(0))) over the distance (EnergyModel::KineticEnergy).
  double kj_per_km_kinetic_neutral = 0.0;
  double mean_time_gap_s = 0.0;     ///< over k = 0..N−1 with v_c ≥ 1 m/s (NaN: none)
  double min_gap_m = 0.0;           ///< over k = 0..N
  /// Steps k = 0..N−1 that leave the bound's set: u(k) ∉ U or v_c(k+1) < 0, or x(k+1) ∉ X
  /// (x1 ≥ x1_min, x2_min ≤ x2 ≤ x2_max), each by more than 1e-9.
  int steps_outside_bound_set = 0;
  /// The largest s_pc(k) − (TG v_c(k) + standstill_gap) over k ≥ the band's start step, m.
  double max_band_excess_m = 0.0;
};
CavReplay ReplayCav(const BoundProblem& problem, const std::vector<double>& u);

}  // namespace ecodrive::bound
