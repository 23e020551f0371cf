#include "lib/train/fallback_event.h"

namespace ecodrive {

std::vector<std::string> FallbackEvent::Columns() {
  return {"exploration_index", "env", "k", "status", "qp", "plan_age", "x1", "x2", "u_rl",
          "u_safe", "x1_next", "x2_next", "violation", "tube_flag"};
}

std::vector<double> FallbackEvent::Values() const {
  const bool certified = certification.has_value();
  return {static_cast<double>(exploration_index),
          static_cast<double>(env),
          static_cast<double>(k),
          certified ? static_cast<double>(certification->status) : -1.0,
          certified ? static_cast<double>(certification->qp) : -1.0,
          certified ? static_cast<double>(certification->plan_age) : 0.0,
          x(0),
          x(1),
          u_rl,
          u_safe,
          x_next(0),
          x_next(1),
          violation ? 1.0 : 0.0,
          tube_flag ? 1.0 : 0.0};
}

}  // namespace ecodrive
