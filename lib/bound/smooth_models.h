#pragma once
/// @file The world's motor power and IDM follower as twice-differentiable functions for the
/// bound's NLP. The power polynomial (SPEC §4) is smooth already and is the same function
/// as EnergyModel::Power. The IDM (SPEC §5) has two kinks that the NLP smooths with
/// softplus: max(0, T v + v Δv/(2√(a0 b0))) in s* (smoothing ε_s, m) and the world's stop
/// clamp max(a, −v/τ) of the HDV (smoothing ε_a, m/s²). Each smoothed max is above the true
/// one by at most ε ln 2. The gap guard max(s, gap_guard) is not smoothed: the NLP keeps the
/// CAV–HDV gap above the guard by a constraint, where the guard is inactive.

#include "lib/bound/second_order_dual.h"
#include "lib/config/world_config.h"

namespace ecodrive::bound {

/// P_mot(v, a), W, as a Dual2 (v, a may depend on any inputs).
template <int n>
Dual2<n> MotorPower(const EnergyConfig& c, const Dual2<n>& v, const Dual2<n>& a) {
  const double p[4][3] = {{c.p00, c.p01, c.p02}, {c.p10, c.p11, c.p12}, {c.p20, c.p21, c.p22}, {c.p30, c.p31, c.p32}};
  Dual2<n> total = Dual2<n>::Constant(0.0);
  Dual2<n> v_pow = Dual2<n>::Constant(1.0);
  for (int i = 0; i < 4; ++i) {
    Dual2<n> term = v_pow;
    for (int j = 0; j < 3; ++j) {
      total = total + p[i][j] * term;
      term = term * a;
    }
    v_pow = v_pow * v;
  }
  return total;
}

/// Smoothing widths of the IDM's kinks.
struct IdmSmoothing {
  double eps_s = 0.01;  ///< of max(0, dynamic term) in s*, m
  double eps_a = 0.01;  ///< of the stop clamp max(a, −v/τ), m/s²
};

/// The HDV's realised acceleration behind its leader (the CAV), smoothed: gap = s_lead − s,
/// closing speed v − v_lead, noise-free (Δa_h = 0). Requires gap > 0 and δ0 ≥ 2.
template <int n>
Dual2<n> SmoothFollowerAcceleration(const IdmConfig& c, double T, double tau, const IdmSmoothing& sm,
                                    const Dual2<n>& s_lead, const Dual2<n>& v_lead, const Dual2<n>& s,
                                    const Dual2<n>& v) {
  const double inv_2sqrt_ab = 1.0 / (2.0 * std::sqrt(c.max_accel * c.comfortable_decel));
  const Dual2<n> gap = s_lead - s;
  const Dual2<n> dyn = T * v + inv_2sqrt_ab * (v * (v - v_lead));
  const Dual2<n> s_star = Softplus(dyn, sm.eps_s) + c.min_gap;
  const Dual2<n> ratio = s_star * Reciprocal(gap);
  const Dual2<n> free_road = PowAbs((1.0 / c.desired_speed) * v, c.exponent);
  const Dual2<n> idm = c.max_accel * (Dual2<n>::Constant(1.0) - free_road - ratio * ratio);
  // max(idm, −v/τ) = −v/τ + max(0, idm + v/τ)
  const Dual2<n> stop = (-1.0 / tau) * v;
  return stop + Softplus(idm - stop, sm.eps_a);
}

}  // namespace ecodrive::bound
