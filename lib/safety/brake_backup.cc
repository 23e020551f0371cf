#include "lib/safety/brake_backup.h"

#include <algorithm>

namespace ecodrive {

double BrakeBackupInput(double v_c, double u_min, double tau) { return std::max(u_min, -std::max(0.0, v_c) / tau); }

double BrakeBackupMinGap(double gap, double v_c, double v_p, double u_min, double leader_decel, double tau) {
  v_c = std::max(0.0, v_c);
  v_p = std::max(0.0, v_p);
  double min_gap = gap;
  // Both stop within max(v/|a|)/τ + 1 steps; the loop ends when both stand.
  while (v_c > 0.0 || v_p > 0.0) {
    const double a_c = BrakeBackupInput(v_c, u_min, tau);
    const double a_p = std::max(-leader_decel, -v_p / tau);
    gap += tau * (v_p - v_c) + 0.5 * tau * tau * (a_p - a_c);
    // A vehicle braking at −v/τ stands after this step (rounding may leave ~1e-17).
    v_c = a_c == -v_c / tau ? 0.0 : std::max(0.0, v_c + tau * a_c);
    v_p = a_p == -v_p / tau ? 0.0 : std::max(0.0, v_p + tau * a_p);
    min_gap = std::min(min_gap, gap);
  }
  return min_gap;
}

}  // namespace ecodrive
