#pragma once
/// @file The keep-up guard of a learned policy's proposal (config controllers.policy_keep_up):
/// a floor on u_L beyond a time gap, so that a policy cannot buy energy by dropping back and
/// slowing the traffic behind it. A liveness rule, not a safety one: the certifier still has
/// the last word on u_s.

#include <algorithm>
#include <limits>

#include "lib/config/controllers_config.h"

namespace ecodrive {

class KeepUpGuard {
 public:
  /// @param u_max the input set's upper bound (the floor never asks for more).
  KeepUpGuard(const KeepUpGuardConfig& config, double u_max) : c_(config), u_max_(u_max) {}

  bool enabled() const { return c_.enabled; }

  /// The lowest proposal allowed at gap s (m), own speed v_c and leader speed v_p (m/s);
  /// −∞ within the band s ≤ s_max (no floor).
  double Floor(double s, double v_c, double v_p) const {
    const double s_max = c_.standstill_gap + c_.time_gap_max * std::max(v_c, 0.0);
    if (!c_.enabled || !(s > s_max)) return -kInfinity;
    const double ramp = std::min(1.0, (s - s_max) / c_.catch_up_distance);
    const double v_ref = std::max(v_p, 0.0) + c_.catch_up_speed * ramp;
    return std::min((v_ref - v_c) / c_.response_time, u_max_);
  }

  /// The guarded proposal max(u_L, Floor(s, v_c, v_p)).
  double Apply(double u_L, double s, double v_c, double v_p) const { return std::max(u_L, Floor(s, v_c, v_p)); }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  KeepUpGuardConfig c_;
  double u_max_;
};

}  // namespace ecodrive
