#pragma once
/// @file Reward terms of the eco-driving MDP (SPEC §7), as pure functions.

#include "lib/config/world_config.h"

namespace ecodrive {

/// The four terms of r = r_c + r_h + r_t + r_s (scenario B: r_h = 0).
struct RewardTerms {
  double r_c = 0.0;  ///< CAV energy term
  double r_h = 0.0;  ///< estimated HDV energy term
  double r_t = 0.0;  ///< traffic-efficiency (large time gap) term
  double r_s = 0.0;  ///< safety (time-to-collision) term
  double Total() const { return r_c + r_h + r_t + r_s; }
};

/// clip(−α P τ, −clip, clip): r_c with (α_c, P_mot(v_c, u_c)) and r_h with (α_h, P_mot(v_h, â_h));
/// the paper's clip is 1 (RewardConfig::energy_clip).
double EnergyReward(double alpha, double power_W, double tau, double clip = 1.0);

/// Cliff (the paper): r_t = −α_t s_pc if TG = s_pc / v_c ≥ threshold, else 0. A stopped CAV
/// (v_c ≤ 0) has an infinite time gap, so r_t applies whenever s_pc > 0 there.
/// Hinge: r_t = −α_t e − α_t2 e², e = max(0, s_pc − (hinge_standstill_gap + threshold max(v_c, 0))).
double EfficiencyReward(const RewardConfig& config, double gap_pc, double v_c);

/// Time to collision −s_pc / (v_p − v_c) for v_p < v_c (+∞ otherwise), clamped to at
/// least ttc_floor so that log stays finite (this also covers s_pc ≤ 0).
double TimeToCollision(const RewardConfig& config, double gap_pc, double v_p, double v_c);

/// r_s = log(TTC / ttc_threshold) if 0 ≤ TTC ≤ ttc_threshold, else 0.
double SafetyReward(const RewardConfig& config, double gap_pc, double v_p, double v_c);

}  // namespace ecodrive
