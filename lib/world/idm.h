#pragma once
/// @file The intelligent driver model (SPEC §5, paper Eq. 12).

#include <cmath>

#include "lib/config/world_config.h"

namespace ecodrive {

/// a = a0 (1 − (v/v_d)^δ0 − (s*/s)²),  s* = s0 + max(0, T v + v Δv / (2 √(a0 b0))),
/// Δv = v − v_leader (closing speed positive). The gap is guarded: the model is
/// evaluated at max(s, gap_guard) so that s ≤ 0 (a collision) gives a strong, finite
/// deceleration instead of a division by zero. Immutable; T is an argument because it
/// characterises the driver.
class IdmModel {
 public:
  explicit IdmModel(const IdmConfig& config = IdmConfig());

  /// Acceleration, m/s², of a driver with time headway T (s) at speed v (m/s), gap s (m)
  /// and closing speed dv = v − v_leader (m/s).
  double Acceleration(double T, double v, double gap, double dv) const {
    const double s = gap > gap_guard_ ? gap : gap_guard_;
    const double dyn = T * v + v * dv * inv_2sqrt_ab_;
    const double s_star = s0_ + (dyn > 0.0 ? dyn : 0.0);
    const double r = s_star / s;
    return a0_ * (1.0 - FreeRoadTerm(v) - r * r);
  }

  /// (v/v_d)^δ0, with a fast path for the default integer exponent 4.
  double FreeRoadTerm(double v) const {
    const double x = v * inv_vd_;
    if (exponent_is_4_) {
      const double x2 = x * x;
      return x2 * x2;
    }
    return std::pow(std::abs(x), delta_);
  }

  /// The equilibrium gap at speed v (Δv = 0, a = 0): s_e = (s0 + T v) / √(1 − (v/v_d)^δ0).
  double EquilibriumGap(double T, double v) const;

  double max_accel() const { return a0_; }
  double min_gap() const { return s0_; }
  double gap_guard() const { return gap_guard_; }
  /// 1 / (2 √(a0 b0)) in s²/m: the factor of v·Δv in s*.
  double inv_2sqrt_ab() const { return inv_2sqrt_ab_; }

 private:
  double a0_, delta_, inv_vd_, s0_, inv_2sqrt_ab_, gap_guard_;
  bool exponent_is_4_;
};

}  // namespace ecodrive
