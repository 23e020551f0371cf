#include "lib/train/episode_record.h"

namespace ecodrive {

const std::vector<std::string>& EpisodeRecord::Columns() {
  static const std::vector<std::string> columns = {
      "episode", "env", "exploration_index", "exploration_std", "env_steps", "steps", "driver_T",
      "return", "r_c", "r_h", "r_t", "r_s", "cav_kj_per_km", "hdv_kj_per_km", "holistic_kj_per_km",
      "min_gap_pc", "collisions", "collisions_ch", "constraint_violations", "fallbacks", "tube_flags", "preview_flags",
      "mean_abs_rl_correction", "p95_abs_rl_correction", "frac_rl_correction_above_0.1", "critic_loss", "actor_loss", "q_mean", "updates", "T_hat_abs_error",
      "final_T_hat", "cert_ms_mean", "cert_ms_max", "wall_time_s"};
  return columns;
}

std::vector<double> EpisodeRecord::Values() const {
  return {static_cast<double>(episode), static_cast<double>(env), static_cast<double>(exploration_index),
          exploration_std, static_cast<double>(env_steps), static_cast<double>(steps), driver_T,
          return_total, r_c, r_h, r_t, r_s, cav_kj_per_km, hdv_kj_per_km, holistic_kj_per_km,
          min_gap_pc, static_cast<double>(collisions), static_cast<double>(collisions_ch),
          static_cast<double>(constraint_violations), static_cast<double>(fallbacks),
          static_cast<double>(tube_flags), static_cast<double>(preview_flags), mean_abs_rl_correction, p95_abs_rl_correction,
          frac_rl_correction_above, critic_loss, actor_loss, q_mean,
          static_cast<double>(updates), T_hat_abs_error, final_T_hat, cert_ms_mean, cert_ms_max, wall_time_s};
}

}  // namespace ecodrive
