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

double BrakeBackupMinGapAfter(double u, double gap, double v_c, double v_p, double u_min, double leader_decel,
                              double tau) {
  v_c = std::max(0.0, v_c);
  v_p = std::max(0.0, v_p);
  const double a_c = std::max(u, -v_c / tau);
  const double a_p = std::max(-leader_decel, -v_p / tau);
  const double next_gap = gap + tau * (v_p - v_c) + 0.5 * tau * tau * (a_p - a_c);
  const double next_v_c = a_c == -v_c / tau ? 0.0 : std::max(0.0, v_c + tau * a_c);
  const double next_v_p = a_p == -v_p / tau ? 0.0 : std::max(0.0, v_p + tau * a_p);
  return BrakeBackupMinGap(next_gap, next_v_c, next_v_p, u_min, leader_decel, tau);
}

SavableInputBound BrakeSavableInputBound(double gap, double v_c, double v_p, double u_min, double u_max,
                                         double leader_decel, double tau, double min_gap) {
  // g(u) = (gap one step after u, then braking) − min_gap: continuous and strictly decreasing
  // in u (the first sample alone falls by τ²/2 per m/s²); the bound is its root.
  auto g = [&](double u) { return BrakeBackupMinGapAfter(u, gap, v_c, v_p, u_min, leader_decel, tau) - min_gap; };
  SavableInputBound out;
  double lo = BrakeBackupInput(v_c, u_min, tau);
  out.u_bound = lo;
  double g_lo = g(lo);
  out.savable = g_lo > 0.0;
  if (!out.savable) return out;
  double hi = u_max;
  double g_hi = g(hi);
  if (g_hi > 0.0) {
    out.u_bound = hi;
    return out;
  }
  // Invariant: g(lo) > 0 ≥ g(hi), so lo always saves. Regula falsi with the Illinois
  // modification (g is piecewise quadratic, so it needs far fewer evaluations than bisection's
  // ~42; the gain was measured as part of certify_benchmark's decision time), safeguarded by a
  // bisection step whenever a step leaves more than half the bracket.
  int side = 0;  // which end moved last: −1 lo, +1 hi
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double width = hi - lo;
    double u = lo + g_lo * width / (g_lo - g_hi);
    if (!(u > lo && u < hi)) u = 0.5 * (lo + hi);
    const double g_u = g(u);
    if (g_u > 0.0) {
      lo = u;
      g_lo = g_u;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = u;
      g_hi = g_u;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
    if (hi - lo > 0.5 * width) {  // slow progress: bisect once
      const double mid = 0.5 * (lo + hi);
      const double g_mid = g(mid);
      (g_mid > 0.0 ? lo : hi) = mid;
      (g_mid > 0.0 ? g_lo : g_hi) = g_mid;
      side = 0;
    }
  }
  out.u_bound = lo;
  return out;
}

}  // namespace ecodrive
