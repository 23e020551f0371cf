#pragma once
/// @file One fallbacks.csv row: a training step whose certification fell back or whose
/// transition left X or U (TRAINING.md, "Run directory").

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lib/loop/certification_stage.h"

namespace ecodrive {

struct FallbackEvent {
  std::int64_t exploration_index = 0;  ///< i of the episode's σ_i (EpisodeRecord)
  int env = 0;
  int k = 0;                           ///< episode step of the transition
  /// What certification did (status, QP outcome, plan age); none when the run does not
  /// certify (rl).
  std::optional<CertifiedAction> certification;
  Eigen::Vector2d x{0.0, 0.0};       ///< x(k)
  double u_rl = 0.0;                 ///< u_L
  double u_safe = 0.0;               ///< u_s, the applied input
  Eigen::Vector2d x_next{0.0, 0.0};  ///< x(k+1)
  bool violation = false;            ///< the transition left X or U
  bool tube_flag = false;            ///< w(k) ∉ W

  /// The columns of fallbacks.csv, and this row's values in their order: status and qp as
  /// the CertificationStatus / QpOutcome enum indices and plan_age, or −1, −1, 0 when not
  /// certified; the flags as 0 / 1.
  static std::vector<std::string> Columns();
  std::vector<double> Values() const;
};

}  // namespace ecodrive
