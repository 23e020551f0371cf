#include "lib/world/idm_calibration.h"

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "lib/world/vehicle.h"

namespace ecodrive {

double IdmSpacingRmse(const CarFollowingPair& p, const IdmModel& idm, double T) {
  const std::size_t n = p.t_s.size();
  if (n < 2) throw std::invalid_argument("IdmSpacingRmse: event " + std::to_string(p.event_id) + " has < 2 samples");
  double x_lead = p.gap_m[0];
  VehicleState f{0.0, p.v_follower[0]};
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = p.t_s[i + 1] - p.t_s[i];
    const double a = EffectiveAcceleration(f.v, idm.Acceleration(T, f.v, x_lead - f.s, f.v - p.v_leader[i]), dt);
    f = StepVehicle(f, a, dt);
    x_lead += 0.5 * (p.v_leader[i] + p.v_leader[i + 1]) * dt;
    const double err = (x_lead - f.s) - p.gap_m[i + 1];
    sum += err * err;
  }
  return std::sqrt(sum / static_cast<double>(n - 1));
}

IdmCalibrationResult CalibrateIdmTimeHeadway(const CarFollowingPair& p, const IdmModel& idm,
                                             const IdmCalibrationOptions& o) {
  const int m = std::max(2, o.grid_points);
  const double h = (o.t_max - o.t_min) / (m - 1);
  int best = 0;
  double best_f = INFINITY;
  for (int i = 0; i < m; ++i) {
    const double f = IdmSpacingRmse(p, idm, o.t_min + h * i);
    if (f < best_f) { best_f = f; best = i; }
  }
  double lo = std::max(o.t_min, o.t_min + h * (best - 1));
  double hi = std::min(o.t_max, o.t_min + h * (best + 1));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = IdmSpacingRmse(p, idm, x1), f2 = IdmSpacingRmse(p, idm, x2);
  while (hi - lo > o.tolerance) {
    if (f1 <= f2) {
      hi = x2; x2 = x1; f2 = f1;
      x1 = hi - g * (hi - lo); f1 = IdmSpacingRmse(p, idm, x1);
    } else {
      lo = x1; x1 = x2; f1 = f2;
      x2 = lo + g * (hi - lo); f2 = IdmSpacingRmse(p, idm, x2);
    }
  }
  double T = 0.5 * (lo + hi), f = IdmSpacingRmse(p, idm, T);
  if (best_f < f) { T = o.t_min + h * best; f = best_f; }  // keep the grid point if better
  IdmCalibrationResult r;
  r.event_id = p.event_id;
  r.time_headway = T;
  r.fit_rmse = f;
  r.n_samples = static_cast<int>(p.t_s.size()) - 1;
  r.in_range = T >= o.accept_min && T <= o.accept_max;
  r.at_search_bound = T <= o.t_min + 10 * o.tolerance || T >= o.t_max - 10 * o.tolerance;
  r.duration_s = p.t_s.back() - p.t_s.front();
  double sv = 0.0;
  for (double v : p.v_follower) sv += v;
  r.mean_follower_speed = sv / static_cast<double>(p.v_follower.size());
  return r;
}

std::vector<IdmCalibrationResult> CalibrateIdmCases(const std::vector<CarFollowingPair>& pairs,
                                                    const IdmModel& idm, const IdmCalibrationOptions& o) {
  std::vector<IdmCalibrationResult> results(pairs.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < pairs.size();) {
      try {
        results[i] = CalibrateIdmTimeHeadway(pairs[i], idm, o);
      } catch (...) {
        if (!failed.exchange(true)) error = std::current_exception();
        return;
      }
    }
  };
  const int n = std::max(1, o.threads);
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace ecodrive
