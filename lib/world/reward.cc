#include "lib/world/reward.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ecodrive {

double EnergyReward(double alpha, double power_W, double tau, double clip) {
  const double r = -alpha * power_W * tau;
  return r < -clip ? -clip : (r > clip ? clip : r);
}

double EfficiencyReward(const RewardConfig& c, double gap_pc, double v_c) {
  if (c.efficiency == EfficiencyTerm::kHinge) {
    const double beyond = gap_pc - (c.hinge_standstill_gap + c.time_gap_threshold * std::max(v_c, 0.0));
    return beyond > 0.0 ? -(c.alpha_t + c.alpha_t2 * beyond) * beyond : 0.0;
  }
  const bool large_gap = v_c > 0.0 ? gap_pc / v_c >= c.time_gap_threshold : gap_pc > 0.0;
  return large_gap ? -c.alpha_t * gap_pc : 0.0;
}

double TimeToCollision(const RewardConfig& c, double gap_pc, double v_p, double v_c) {
  if (!(v_p < v_c)) {
    // Not closing; a gap already ≤ 0 is still a collision, i.e. TTC at the floor.
    return gap_pc > 0.0 ? std::numeric_limits<double>::infinity() : c.ttc_floor;
  }
  const double ttc = -gap_pc / (v_p - v_c);
  return ttc < c.ttc_floor ? c.ttc_floor : ttc;
}

double SafetyReward(const RewardConfig& c, double gap_pc, double v_p, double v_c) {
  const double ttc = TimeToCollision(c, gap_pc, v_p, v_c);
  return ttc <= c.ttc_threshold ? std::log(ttc / c.ttc_threshold) : 0.0;
}

}  // namespace ecodrive
