#pragma once
/// @file One cases.csv row: the metrics of one case run by one controller. Its columns and
/// text are written by the evaluation (evaluation.cc); case_result_bytes.h carries it
/// between ranks.

#include <cstdint>
#include <string>
#include <vector>

#include "lib/config/world_config.h"

namespace ecodrive {

/// Metrics of one case run by one controller (one cases.csv row). kJ/km = J/m (SPEC §4).
struct CaseResult {
  int case_index = 0;
  std::string case_name;
  std::string leader;      ///< EvaluationCase::leader
  std::string controller;  ///< ControllerSpec::label
  WorldScenario scenario = WorldScenario::kC;
  double d0 = 0.0;         ///< standstill distance of this run, m
  int event_id = -1;
  double time_headway = 0.0;  ///< HDV's T, s
  int steps = 0;              ///< steps actually run
  std::uint64_t seed = 0;
  double cav_kj_per_km = 0.0, hdv_kj_per_km = 0.0, holistic_kj_per_km = 0.0;  ///< whole episode (A: CAV NaN)
  /// The same without the first transient_s seconds (NaN if the case is not longer).
  double cav_kj_per_km_steady = 0.0, hdv_kj_per_km_steady = 0.0, holistic_kj_per_km_steady = 0.0;
  /// The steady part kinetic-neutral: each vehicle's energy minus K(v_end) − K(v at k0)
  /// (EnergyModel::KineticEnergy), what it would have used ending at the speed it entered with.
  double cav_kj_per_km_steady_kinetic_neutral = 0.0, hdv_kj_per_km_steady_kinetic_neutral = 0.0,
         holistic_kj_per_km_steady_kinetic_neutral = 0.0;
  double min_gap_pc = 0.0;   ///< min PV–CAV gap (A: PV–HDV), m, over k = 0..N
  double min_gap_ch = 0.0;   ///< min CAV–HDV gap (A: NaN), m
  double min_ttc = 0.0;      ///< min over k of gap/closing speed behind the PV (inf: never closing), s
  int state_violations = 0;  ///< steps k = 1..N with x(k) ∉ X
  int input_violations = 0;  ///< steps with the applied u_c ∉ U (A: not checked)
  int collisions = 0;        ///< steps with the PV–CAV gap ≤ collision_gap (A: PV–HDV)
  int collisions_ch = 0;     ///< steps with the CAV–HDV gap ≤ collision_gap
  int fallbacks = 0;         ///< steps whose status is neither "certified" nor "ok" (uncertified)
  /// fallbacks by status: shifted plan, brake backup, linear feedback or infeasible (the
  /// paper's backup), invalid input
  int fallbacks_shifted_plan = 0, fallbacks_backup_brake = 0, fallbacks_linear_feedback = 0,
      fallbacks_invalid_input = 0;
  int tube_flags = 0;        ///< steps with w(k) ∉ W (B/C; realised u, ā_p(0|k) as predicted)
  double max_w_excess = 0.0; ///< max ‖w‖∞ − c_w, m or m/s (NaN for A)
  /// certified steps with w(k) ∈ W whose x(k+1) ∉ X: what the tube's guarantee forbids
  int violations_certified_in_W = 0;
  /// (A3) steps whose newly previewed stage was below −mpc.terminal_leader_decel
  int preview_flags = 0;
  /// (A2) steps whose ā_p(0|k) missed the leader's a_p(k) by more than the stated
  /// world.disturbance.prediction_bound (the tube's assumption on the prediction)
  int prediction_error_flags = 0;
  /// mean of gap_pc(k)/v_c(k) over the steps with v_c ≥ 1 m/s (the reward's time gap), s
  double mean_time_gap_s = 0.0;
  double max_speed_c = 0.0;  ///< the CAV's highest speed (A: the HDV's), m/s
  /// time at a speed above mpc.speed_limit (0 when it is 0: no limit), s
  double time_above_speed_limit_s = 0.0;
  /// Controller time per step (certification), ms: wall time, in timing.csv, not cases.csv.
  double decision_ms_mean = 0.0, decision_ms_max = 0.0;
  /// |u_s − u_RL| over steps with an RL action (NaN: none): mean, 95th percentile (m/s²) and
  /// share of steps above kInterventionThreshold (lib/loop/step_tally.h)
  double mean_abs_rl_correction = 0.0, p95_abs_rl_correction = 0.0, frac_rl_correction_above = 0.0;
  double mean_abs_T_error = 0.0;        ///< mean |T̂ − T|, s
  double final_T_hat = 0.0;             ///< s
  /// per_event: the recorded human follower's own kJ/km over the same steps, whole, steady
  /// and steady kinetic-neutral (EvaluationCase; the same for every controller of the case);
  /// NaN otherwise
  double recorded_follower_kj_per_km = 0.0, recorded_follower_kj_per_km_steady = 0.0,
         recorded_follower_kj_per_km_steady_kinetic_neutral = 0.0;

  int constraint_violations() const { return state_violations + input_violations; }
  /// Column names of cases.csv, and one row's values as text (same order): every
  /// deterministic field (the wall times are in timing.csv).
  static std::vector<std::string> Columns();
  std::vector<std::string> Values() const;
};

}  // namespace ecodrive
