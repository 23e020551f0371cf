#include "lib/world/idm.h"

namespace ecodrive {

IdmModel::IdmModel(const IdmConfig& c)
    : a0_(c.max_accel),
      delta_(c.exponent),
      inv_vd_(1.0 / c.desired_speed),
      s0_(c.min_gap),
      inv_2sqrt_ab_(1.0 / (2.0 * std::sqrt(c.max_accel * c.comfortable_decel))),
      gap_guard_(c.gap_guard),
      exponent_is_4_(c.exponent == 4.0) {}

double IdmModel::EquilibriumGap(double T, double v) const {
  return (s0_ + T * v) / std::sqrt(1.0 - FreeRoadTerm(v));
}

}  // namespace ecodrive
