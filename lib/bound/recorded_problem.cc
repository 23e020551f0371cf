#include "lib/bound/recorded_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lib/world/energy.h"

namespace ecodrive::bound {

BoundProblem ProblemBehindRecorded(const CarFollowingPair& seg, const WorldConfig& world, const MpcConfig& mpc,
                                   const TimeGapBand& band) {
  const double tau = world.dynamics.tau;
  const std::size_t n = seg.t_s.size();
  if (n < 2 || seg.gap_m.size() != n || seg.v_follower.size() != n || seg.v_leader.size() != n)
    throw std::invalid_argument("bound: recorded segment " + std::to_string(seg.event_id) + " needs >= 2 complete samples");
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(seg.t_s[k] - seg.t_s[k - 1] - tau) > 1e-6)
      throw std::invalid_argument("bound: recorded segment " + std::to_string(seg.event_id) + " at t = " +
                                  std::to_string(seg.t_s[k]) + " s is not sampled at world.dynamics.tau = " +
                                  std::to_string(tau) + " s (record it with the config's tau)");
  BoundProblem p;
  p.dynamics = world.dynamics;
  p.mpc = mpc;
  p.band = band;
  p.idm = world.idm;
  p.time_headway = world.idm.time_headway;
  p.energy = world.energy;
  p.follower_weight = 0.0;
  p.terminal_speed_c = seg.v_follower.back();
  p.s_p.push_back(seg.gap_m[0]);
  for (std::size_t k = 1; k < n; ++k) p.s_p.push_back(p.s_p.back() + 0.5 * tau * (seg.v_leader[k - 1] + seg.v_leader[k]));
  p.v_p = seg.v_leader;
  const double v_c = seg.v_follower[0];
  p.start = {p.s_p[0], p.v_p[0], 0.0, v_c, -(world.idm.min_gap + world.idm.time_headway * v_c), v_c};
  return p;
}

std::vector<double> RecordedInputs(const CarFollowingPair& seg, double tau) {
  std::vector<double> u;
  for (std::size_t k = 0; k + 1 < seg.v_follower.size(); ++k) u.push_back((seg.v_follower[k + 1] - seg.v_follower[k]) / tau);
  return u;
}

double RecordedMeanTimeGap(const std::vector<CarFollowingPair>& segments) {
  double sum = 0.0;
  long count = 0;
  for (const auto& s : segments)
    for (std::size_t k = 0; k < s.v_follower.size(); ++k)
      if (s.v_follower[k] >= 1.0) {
        sum += s.gap_m[k] / s.v_follower[k];
        ++count;
      }
  return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

CavReplay ReplayCav(const BoundProblem& p, const std::vector<double>& u) {
  const int n = p.steps();
  if (static_cast<int>(u.size()) != n)
    throw std::invalid_argument("bound: " + std::to_string(u.size()) + " inputs for " + std::to_string(n) + " steps");
  const double tau = p.dynamics.tau, tol = 1e-9;
  const EnergyModel energy(p.energy);
  const MpcConfig& m = p.mpc;
  CavReplay r;
  r.s_c.push_back(p.start.s_c);
  r.v_c.push_back(p.start.v_c);
  r.max_band_excess_m = -std::numeric_limits<double>::infinity();
  double tg_sum = 0.0;
  int tg_steps = 0;
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double s = r.s_c[i], v = r.v_c[i];
    if (v >= 1.0) {
      tg_sum += (p.s_p[i] - s) / v;
      ++tg_steps;
    }
    r.energy_J += energy.Power(v, u[i]) * tau;
    r.s_c.push_back(s + tau * v + 0.5 * tau * tau * u[i]);
    r.v_c.push_back(v + tau * u[i]);
    const double gap = p.s_p[i + 1] - r.s_c[i + 1], v1 = r.v_c[i + 1];
    const double x1 = gap - p.dynamics.headway * v1 - p.dynamics.standstill_distance, x2 = p.v_p[i + 1] - v1;
    const bool in_set = u[i] >= m.u_min - tol && u[i] <= m.u_max + tol && v1 >= -tol && x1 >= m.x1_min - tol &&
                        x2 >= m.x2_min - tol && x2 <= m.x2_max + tol;
    if (!in_set) ++r.steps_outside_bound_set;
    if (k + 1 >= p.band.start_step)
      r.max_band_excess_m = std::max(r.max_band_excess_m, gap - (p.band.time_gap_max * v1 + p.band.standstill_gap));
  }
  r.min_gap_m = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) r.min_gap_m = std::min(r.min_gap_m, p.s_p[static_cast<std::size_t>(k)] - r.s_c[static_cast<std::size_t>(k)]);
  r.distance_m = r.s_c.back() - r.s_c.front();
  r.kinetic_change_J = energy.KineticEnergy(r.v_c.back()) - energy.KineticEnergy(r.v_c.front());
  r.kj_per_km = r.distance_m > 0 ? r.energy_J / r.distance_m : std::numeric_limits<double>::quiet_NaN();
  r.kj_per_km_kinetic_neutral =
      r.distance_m > 0 ? (r.energy_J - r.kinetic_change_J) / r.distance_m : std::numeric_limits<double>::quiet_NaN();
  r.mean_time_gap_s = tg_steps > 0 ? tg_sum / tg_steps : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace ecodrive::bound
