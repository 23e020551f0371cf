#include "lib/falsify/start_state.h"

#include <algorithm>
#include <stdexcept>

#include "lib/safety/brake_backup.h"

namespace ecodrive {

bool SavableForEveryMeasurement(const ExperimentConfig& c, double gap, double v_c, double v_p) {
  const DisturbanceConfig& d = c.world.disturbance;
  const double b_s = d.enabled ? d.measurement_bound_s : 0.0;
  const double b_v = d.enabled ? d.measurement_bound_v : 0.0;
  const double lower = c.mpc.disturbance_bound;
  const double min_gap = c.world.dynamics.collision_gap + c.mpc.brake_savable_margin;
  // The bound looks from k + 1 on; the start gap itself must clear the margin too.
  return gap - b_s - lower > min_gap &&
         BrakeSavableInputBound(gap - b_s - lower, v_c, v_p - b_v - lower, c.mpc.u_min, c.mpc.u_max,
                                c.mpc.leader_decel_max, c.world.dynamics.tau, min_gap)
             .savable;
}

double SmallestSavableGap(const ExperimentConfig& c, double v_c, double v_p) {
  const DisturbanceConfig& d = c.world.disturbance;
  // Below this the start gap itself is within the margin (never savable).
  double lo = c.world.dynamics.collision_gap + c.mpc.brake_savable_margin + c.mpc.disturbance_bound +
              (d.enabled ? d.measurement_bound_s : 0.0);
  double hi = lo + 1.0;
  while (!SavableForEveryMeasurement(c, hi, v_c, v_p)) {
    hi = lo + 2.0 * (hi - lo);
    if (hi > 1e6) throw std::invalid_argument("SmallestSavableGap: no savable gap below 1e6 m");
  }
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (SavableForEveryMeasurement(c, mid, v_c, v_p) ? hi : lo) = mid;
  }
  return hi;
}

StartState DrawSavableStart(const ExperimentConfig& c, double theta_gap, double theta_vc, double v_p) {
  theta_gap = std::clamp(theta_gap, 0.0, 1.0);
  StartState s;
  s.v_p = v_p;
  s.v_c = c.falsify.speed_max * std::clamp(theta_vc, 0.0, 1.0);
  s.gap = SmallestSavableGap(c, s.v_c, s.v_p) + 1e-6 + c.falsify.start_gap_range * theta_gap * theta_gap;
  return s;
}

}  // namespace ecodrive
