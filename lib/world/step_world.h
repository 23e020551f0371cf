#pragma once
/// @file The world the one closed-loop step (lib/loop) drives: lanes of following vehicles (a
/// CAV behind its leader), each observed, given an input and stepped together. VecWorld (E
/// simulated episodes) is one; SUMO's CAVs are meant to be another, so that the same loop can
/// train and evaluate in either. The types of a step's outcome live here with it.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "lib/world/car_following.h"
#include "lib/world/reward.h"

namespace ecodrive {

/// Positions (m) and speeds (m/s) of the three vehicles of one env. In scenario A the CAV
/// slot is empty: s_c = v_c = NaN.
struct PhysicalState {
  double s_p, v_p, s_c, v_c, s_h, v_h;
};

/// What one env did in one Step (the transition k → k+1).
struct StepInfo {
  int k = 0;                  ///< episode step of the transition (state before it)
  double reward = 0.0;        ///< Σ terms, or collision_penalty (terminate_on_collision)
  RewardTerms terms;          ///< r_c, r_h, r_t, r_s (A: all 0; B: r_h = 0)
  bool collision = false;     ///< gap_pc ≤ collision_gap after the step (A: PV–HDV gap)
  bool collision_ch = false;  ///< gap_ch ≤ collision_gap after the step (reported only)
  bool terminal = false;      ///< ended by a collision (only with terminate_on_collision)
  bool truncated = false;     ///< ended by the time limit episode_steps
  bool done = false;          ///< terminal || truncated
  double gap_pc = 0.0;        ///< s_p − s_c after the step, m (A: s_p − s_h)
  double gap_ch = 0.0;        ///< s_c − s_h after the step, m (A: NaN)
  Eigen::Vector2d x_before{0.0, 0.0};  ///< car-following state x(k) (A: PV–HDV)
  Eigen::Vector2d x_after{0.0, 0.0};   ///< x(k+1), before any auto-reset
  double u_applied = 0.0;     ///< CAV acceleration realised after the stop clamp, m/s²
  double a_p = 0.0;           ///< PV profile acceleration a_p(k), m/s²
  double a_h = 0.0;           ///< HDV realised acceleration (IDM × noise, clamp), m/s²
  double a_h_estimated = 0.0; ///< â_h = f_IDM(T̂(k), …) used by r_h, m/s²
  double power_c_W = 0.0;     ///< P_mot(v_c(k), u_applied), W (A: 0)
  double power_h_W = 0.0;     ///< P_mot(v_h(k), a_h), W
  double T_hat = 0.0;         ///< T̂ after this step's update, s
};

/// Statistics of one finished episode.
struct EpisodeSummary {
  int env = 0;
  std::uint64_t episode = 0;  ///< per-env episode serial (0 = first)
  int profile_index = 0, profile_id = 0;
  int steps = 0;
  double time_headway = 0.0;     ///< HDV's true T, s
  double mean_abs_T_error = 0.0; ///< mean over steps of |T̂(k) − T|, s
  double final_T_hat = 0.0;
  double return_total = 0.0;     ///< Σ reward
  double energy_c_J = 0.0, distance_c_m = 0.0, kj_per_km_c = 0.0;  ///< A: NaN
  double energy_h_J = 0.0, distance_h_m = 0.0, kj_per_km_h = 0.0;
  double holistic_kj_per_km = 0.0;  ///< CAV + HDV kJ/km (A: HDV only)
  double min_gap_pc = 0.0, min_gap_ch = 0.0;  ///< over the episode incl. k = 0, m
  int collisions = 0;     ///< steps with gap_pc ≤ collision_gap
  int collisions_ch = 0;  ///< steps with gap_ch ≤ collision_gap
  bool ended_by_collision = false;
};

/// Output of one Step, owned by the caller and reused between steps.
struct StepBatch {
  std::vector<StepInfo> info;            ///< [E]
  std::vector<double> next_observation;  ///< [E × observation_dim], before any auto-reset
  std::vector<EpisodeSummary> finished;  ///< one entry per env whose episode ended
};

/// Lanes of following vehicles stepped together; lane indices are 0..num_envs()−1.
class StepWorld {
 public:
  virtual ~StepWorld() = default;
  virtual int num_envs() const = 0;
  /// The size of one lane's observation (ObservationDim of the scenario).
  virtual int observation_dim() const = 0;
  /// τ, h, d0 of the car-following model the controllers assume.
  virtual const CarFollowingModel& model() const = 0;
  /// The lane's episode step k.
  virtual int EpisodeStep(int env) const = 0;
  /// The lane's observation (SPEC §7 order, physical units) to out[0..observation_dim()−1].
  virtual void Observation(int env, double* out) const = 0;
  /// The car-following state x(k) the CAV measures.
  virtual Eigen::Vector2d CarFollowingState(int env) const = 0;
  /// ā_p(0..horizon−1 | k) to out[0..horizon−1].
  virtual void PredictLeaderAcceleration(int env, int horizon, double* out) const = 0;
  /// Positions and speeds of the lane's vehicles.
  virtual PhysicalState State(int env) const = 0;
  /// T̂ of the vehicle behind the CAV, s.
  virtual double EstimatedTimeHeadway(int env) const = 0;
  /// Applies u_applied[e] to every lane with active[e] != 0 (nullptr: all) and advances; fills
  /// `out` (info per lane, next observations, finished episodes).
  virtual void Step(const double* u_applied, StepBatch* out, const std::uint8_t* active) = 0;
};

}  // namespace ecodrive
