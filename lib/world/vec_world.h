#pragma once
/// @file VecWorld: E independent PV → CAV → HDV episodes stepped together (SPEC §1–§7).

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "lib/config/world_config.h"
#include "lib/world/car_following.h"
#include "lib/world/energy.h"
#include "lib/world/idm.h"
#include "lib/world/leader_profile.h"
#include "lib/world/reward.h"
#include "lib/world/step_world.h"
#include "lib/world/time_headway_estimator.h"
#include "lib/world/vehicle.h"

namespace ecodrive {

/// How a VecWorld is built (what is not in WorldConfig).
struct WorldOptions {
  int num_envs = 1;
  std::uint64_t seed = 1;   ///< run seed; env e uses stream StreamSeed(seed, first_env_index + e)
  int first_env_index = 0;  ///< lets env i of a batch be reproduced alone (num_envs = 1, first_env_index = i)
  /// Unfiltered RL baseline: a PV–CAV collision ends the episode (terminal) and the step's
  /// reward is reward.collision_penalty instead of the sum of the terms.
  bool terminate_on_collision = false;
  bool auto_reset = true;   ///< reset an env as soon as its episode ends (after Step reports it)
};

/// Choices for ResetEnv; NaN / −1 mean "as in training" (drawn from the env's RNG or config).
struct EnvResetOptions {
  int profile_index = -1;  ///< index into the pool (LeaderPool::IndexOfId maps ids); −1: uniform draw
  double time_headway = std::numeric_limits<double>::quiet_NaN();  ///< HDV T, s; NaN: population/fixed
  double gap_pc = std::numeric_limits<double>::quiet_NaN();        ///< s_pc(0), m; NaN: initial.gap_pc
  double gap_ch = std::numeric_limits<double>::quiet_NaN();        ///< s_ch(0), m; NaN: initial.gap_ch
  /// v_c(0), m/s (A: the HDV's); NaN: from world.initial. The HDV keeps its offset
  /// speed_h − speed_c of world.initial.
  double speed_c = std::numeric_limits<double>::quiet_NaN();
};

/// E independent episodes of the world, stepped together. Per env: its own RNG stream
/// (std::mt19937_64 seeded from (run seed, env index)), leader profile (from a shared
/// immutable pool), HDV T, episode clock, T̂ estimator, energy accounting; automatic
/// reset. State is kept as flat per-quantity arrays (struct of arrays).
///
/// Scenarios: "A" PV → HDV (no CAV; the CAV input is ignored), "B" PV → CAV → HDV with
/// observation [s_pc, v_p − v_c, v_c] and r = r_c + r_t + r_s, "C" observation
/// [s_pc, s_ch, v_p − v_c, v_c, v_h] and r = r_c + r_h + r_t + r_s. Scenario A observes the
/// HDV: [s_ph, v_p − v_h, v_h]. Observations are in physical units (m, m/s), double
/// (a float overload converts).
///
/// One transition (env e, step k):
///  1. CAV: u_eff = max(u_applied[e], −v_c/τ) (stop clamp), x_c ← A x_c + B u_eff.
///  2. HDV: a_h = (1 + Δa_h) f_IDM(T, v_h, s_ch, v_h − v_c), stop-clamped, x_h ← A x_h + B a_h.
///  3. PV: x_p ← A (x_p + Δ_p) + B a_p(k) (StepPv). With a measurement mode of
///     world.disturbance.pv_noise the PV moves by its profile alone (Δ_p = 0 in StepPv) and
///     MeasurementError(Δ_p) is what the CAV's measurement of the PV at k+1 is off by
///     (at reset the error is drawn after the profile and T draws).
///  4. T̂ update from (v_h(k), s_ch(k), v_c(k), v_h(k+1)).
///  5. r_c from P(v_c(k), u_eff), r_h from P(v_h(k), â_h(k)) with â_h = f_IDM(T̂(k), …);
///     r_t, r_s and the collision check on the state after the step (k+1).
/// RNG draws per step: Δs, Δv, then the HDV factor (none when disturbances are off).
/// Reset draws the profile index (unless given), then the T index (unless given/fixed).
/// Positions at reset: s_h = 0, s_c = s_ch(0), s_p = s_ch(0) + s_pc(0)
/// (A: s_h = 0, s_p = s_pc(0), v_h(0) = v_c(0)).
class VecWorld : public StepWorld {
 public:
  /// The pool must be non-empty; the world keeps the shared pointer.
  VecWorld(const WorldConfig& config, LeaderPoolPtr pool, const WorldOptions& options);

  int num_envs() const override { return num_envs_; }
  /// 3 (scenarios A, B) or 5 (C).
  int observation_dim() const override { return obs_dim_; }
  const WorldConfig& config() const { return config_; }
  const WorldOptions& options() const { return options_; }
  const CarFollowingModel& model() const override { return model_; }
  const EnergyModel& energy() const { return energy_; }
  const IdmModel& idm() const { return idm_; }
  const LeaderPool& pool() const { return *pool_; }

  /// Resets every env as in training (done by the constructor).
  void ResetAll();
  /// Starts a new episode of env `env` (a reset mid-episode discards it without summary).
  void ResetEnv(int env, const EnvResetOptions& options = EnvResetOptions());

  /// Writes all observations, out[e × dim + j] (SPEC §7 order, physical units).
  void Observations(double* out) const;
  void Observations(float* out) const;
  /// Writes env `env`'s observation to out[0..dim−1].
  void Observation(int env, double* out) const override;

  /// x(k) = [s_pc − h v_c − d0, v_p − v_c] that the CAV measures (A: of the HDV). With a
  /// measurement mode of world.disturbance.pv_noise, s_p and v_p carry the measurement
  /// error (as do the observation and StepInfo::x_before / x_after); State() is the truth.
  Eigen::Vector2d CarFollowingState(int env) const override;
  /// ā_p(0..N−1 | k) written to out[0..N−1] (DisturbanceConfig::predictor). Deterministic:
  /// derived from (env stream, episode serial, k), so repeated calls agree and asking for
  /// it does not change the world's own random stream.
  void PredictLeaderAcceleration(int env, int horizon, double* out) const override;
  std::vector<double> PredictLeaderAcceleration(int env, int horizon) const;

  int EpisodeStep(int env) const override { return k_[Idx(env)]; }
  std::uint64_t EpisodeSerial(int env) const { return episode_[Idx(env)]; }
  int ProfileIndex(int env) const { return profile_[Idx(env)]; }
  double TrueTimeHeadway(int env) const { return T_[Idx(env)]; }
  double EstimatedTimeHeadway(int env) const override { return est_[Idx(env)].estimate; }
  PhysicalState State(int env) const override;
  /// a_p(k) of env's profile at its current step, m/s².
  double LeaderAcceleration(int env) const;

  /// Applies u_applied[e] (m/s², CAV acceleration; ignored in A) to every env, fills
  /// `out` (resized to E), auto-resets finished envs if enabled. The world does not clip
  /// u to U (controllers do); it only applies the stop clamp. A non-finite u throws
  /// std::invalid_argument (envs before it have already stepped). Not thread-safe.
  void Step(const double* u_applied, StepBatch* out);
  /// Same, stepping only the envs with active[e] != 0 (nullptr: all). An inactive env is
  /// left untouched (no state change, no random draw): its info has only k set (done =
  /// false) and its next observation is its current one. Lets a caller hold an env for one
  /// call, e.g. the step on which gymnasium's next-step auto-reset returns the reset state.
  void Step(const double* u_applied, StepBatch* out, const std::uint8_t* active) override;

  /// All mutable state (vehicles, clocks, RNGs, estimators, accumulators), binary. Load
  /// requires a world built with the same config, pool and options; a loaded world then
  /// continues bitwise identically.
  void Save(std::ostream& out) const;
  void Load(std::istream& in);

 private:
  std::size_t Idx(int env) const;
  /// The PV as the follower measures it (the truth unless pv_noise is a measurement mode).
  VehicleState MeasuredPv(std::size_t e) const;
  void WriteObservation(std::size_t e, double* out) const;
  EpisodeSummary Summarise(std::size_t e) const;

  WorldConfig config_;
  WorldOptions options_;
  LeaderPoolPtr pool_;
  CarFollowingModel model_;
  EnergyModel energy_;
  IdmModel idm_;
  TimeHeadwayEstimator estimator_;
  int num_envs_, obs_dim_;
  WorldScenario scenario_;
  std::vector<double> T_values_;  ///< driver population

  // Per-env state (struct of arrays).
  std::vector<std::uint64_t> stream_seed_;  // constant
  std::vector<std::mt19937_64> rng_;
  std::vector<double> s_p_, v_p_, s_c_, v_c_, s_h_, v_h_, T_;
  bool noise_in_measurement_ = false;           ///< world.disturbance.pv_noise != transition
  std::vector<double> measured_ds_, measured_dv_;  ///< its current measurement error (else 0)
  std::vector<int> k_, profile_;
  std::vector<std::uint64_t> episode_;
  std::vector<TimeHeadwayEstimatorState> est_;
  std::vector<EnergyAccount> acc_c_, acc_h_;
  std::vector<double> return_, min_gap_pc_, min_gap_ch_, abs_T_err_;
  std::vector<int> collisions_, collisions_ch_;
  std::vector<std::uint8_t> ended_by_collision_;
};

}  // namespace ecodrive
