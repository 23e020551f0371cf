#pragma once
// Test helper: the car-following error dynamics simulated directly (own A, B_c, B from
// SPEC §2, not the world room), behind scripted leaders, with disturbances in W.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace ecodrive::testing_sim {

/// Leader accelerations a_p(k) from phases (target acceleration, duration s), with the
/// leader's speed clamped at 0 (a vehicle never reverses).
inline std::vector<double> LeaderAccelerations(double v0, double tau, int steps,
                                               const std::vector<std::pair<double, double>>& phases,
                                               bool repeat) {
  std::vector<double> a;
  double v = v0;
  std::size_t p = 0;
  double left = phases.empty() ? 1e9 : phases[0].second;
  while (static_cast<int>(a.size()) < steps) {
    double acc = phases.empty() ? 0.0 : phases[p].first;
    if (v + tau * acc < 0) acc = -v / tau;
    a.push_back(acc);
    v += tau * acc;
    left -= tau;
    if (left <= 1e-9 && !phases.empty()) {
      p = repeat ? (p + 1) % phases.size() : std::min(p + 1, phases.size() - 1);
      left = phases[p].second;
    }
  }
  return a;
}

/// Cruise, hard braking at −3 m/s² to a stop, standstill, re-acceleration.
inline std::vector<double> HardBraking(double tau, int steps) {
  return LeaderAccelerations(15.0, tau, steps, {{0.0, 10}, {-3.0, 6}, {0.0, 10}, {2.0, 8}, {0.0, 1e9}}, false);
}
/// Repeated 0 → 8 m/s → 0 cycles.
inline std::vector<double> StopAndGo(double tau, int steps) {
  return LeaderAccelerations(6.0, tau, steps, {{-2.5, 4}, {0.0, 4}, {1.5, 5.5}, {0.0, 3}}, true);
}

enum class Disturbance { kRandom, kVertex, kWorstConstant };

inline Eigen::Vector2d DrawW(Disturbance d, double c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-c, c);
  std::bernoulli_distribution coin(0.5);
  switch (d) {
    case Disturbance::kRandom: return {U(rng), U(rng)};
    case Disturbance::kVertex: return {coin(rng) ? c : -c, coin(rng) ? c : -c};
    case Disturbance::kWorstConstant: return {-c, -c};  // always closing the gap
  }
  return Eigen::Vector2d::Zero();
}

}  // namespace ecodrive::testing_sim
