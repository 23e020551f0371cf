#include "lib/evaluate/recorded_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ecodrive {

RecordedFollower MeasureRecordedFollower(const CarFollowingPair& pair, const EnergyModel& energy, double tau,
                                         int steps, double transient_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RecordedFollower r;
  r.gap0_m = pair.gap_m.empty() ? nan : pair.gap_m.front();
  r.speed0 = pair.v_follower.empty() ? nan : pair.v_follower.front();
  std::vector<double> v = ResampleLinear(pair.t_s, pair.v_follower, tau);
  for (double& x : v) x = std::max(0.0, x);  // the world's vehicles never reverse either
  const int n = std::min(steps, static_cast<int>(v.size()) - 1);
  const int k0 = static_cast<int>(std::ceil(transient_s / tau - 1e-9));
  EnergyAccount whole, steady;
  for (int k = 0; k < n; ++k) {
    const double a = (v[k + 1] - v[k]) / tau;
    const double p = energy.Power(v[k], a), ds = 0.5 * (v[k] + v[k + 1]) * tau;
    whole.Add(p, tau, ds);
    if (k >= k0) steady.Add(p, tau, ds);
  }
  r.kj_per_km = n > 0 ? whole.KjPerKm() : nan;
  r.kj_per_km_steady = k0 < n ? steady.KjPerKm() : nan;
  if (k0 < n && steady.distance_m > 0.0) {
    const double kinetic_change = energy.KineticEnergy(v[n]) - energy.KineticEnergy(v[k0]);
    r.kj_per_km_steady_kinetic_neutral = (steady.energy_J - kinetic_change) / steady.distance_m;
  } else {
    r.kj_per_km_steady_kinetic_neutral = nan;
  }
  return r;
}

}  // namespace ecodrive
