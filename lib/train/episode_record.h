#pragma once
/// @file One `metrics.csv` row: what the trainer reports about a finished episode.

#include <cstdint>
#include <string>
#include <vector>

namespace ecodrive {

/// Statistics of one finished training episode. Rows are written in the order episodes
/// finish (ties: env order). Energy figures come from the world's EpisodeSummary.
struct EpisodeRecord {
  std::int64_t episode = 0;       ///< 0-based index in finishing order
  int env = 0;                    ///< env slot it ran in
  std::int64_t exploration_index = 0;  ///< i of σ_i = initial · decay^i (episodes started before it)
  double exploration_std = 0.0;   ///< σ_i, m/s²
  std::int64_t env_steps = 0;     ///< transitions of the whole run when it finished
  int steps = 0;                  ///< length of the episode
  double driver_T = 0.0;          ///< HDV's true time headway, s
  double return_total = 0.0;      ///< Σ r
  double r_c = 0.0, r_h = 0.0, r_t = 0.0, r_s = 0.0;  ///< Σ of each term
  double cav_kj_per_km = 0.0, hdv_kj_per_km = 0.0, holistic_kj_per_km = 0.0;
  double min_gap_pc = 0.0;        ///< m
  int collisions = 0;             ///< steps with PV–CAV gap ≤ collision_gap
  int collisions_ch = 0;          ///< steps with CAV–HDV gap ≤ collision_gap (reported only)
  int constraint_violations = 0;  ///< steps with x(k+1) ∉ X or applied u ∉ U
  int fallbacks = 0;              ///< steps where certification fell back (rmpc_rl)
  int tube_flags = 0;             ///< steps the tube monitor flagged (w outside W etc.)
  int preview_flags = 0;          ///< steps whose newly previewed stage broke its bound (A3)
  /// |u_s − u_L| over the episode: mean and 95th percentile (m/s²), share of steps above
  /// kInterventionThreshold (lib/loop/step_tally.h)
  double mean_abs_rl_correction = 0.0, p95_abs_rl_correction = 0.0, frac_rl_correction_above = 0.0;
  double critic_loss = 0.0;       ///< mean over updates during the episode (NaN: none)
  double actor_loss = 0.0;        ///< mean over policy updates during the episode (NaN: none)
  double q_mean = 0.0;            ///< mean Q over updates during the episode (NaN: none)
  std::int64_t updates = 0;       ///< TD3 updates of the run when it finished
  double T_hat_abs_error = 0.0;   ///< mean over steps of |T̂ − T|, s
  double final_T_hat = 0.0;       ///< s
  // The last kTimingColumns columns are measured times: the only columns that differ
  // between an interrupted-and-resumed run and an uninterrupted one (or between machines).
  double cert_ms_mean = 0.0, cert_ms_max = 0.0;  ///< certification time per step, ms
  /// Training seconds of the run when the row was written (sum over sessions).
  double wall_time_s = 0.0;
  static constexpr int kTimingColumns = 3;

  /// Column names, in row order (the timing columns last).
  static const std::vector<std::string>& Columns();
  /// Values in Columns() order.
  std::vector<double> Values() const;
};

}  // namespace ecodrive
