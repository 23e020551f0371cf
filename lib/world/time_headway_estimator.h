#pragma once
/// @file Online least-squares estimate T̂ of the HDV's IDM time headway (SPEC §6).

#include <iosfwd>
#include <vector>

#include "lib/config/world_config.h"
#include "lib/world/idm.h"

namespace ecodrive {

/// Mutable state of one estimator (one per env): running sums and, for a finite window,
/// the ring of per-sample coefficients. Serialisable bitwise with Save/Load.
struct TimeHeadwayEstimatorState {
  double q[5] = {0, 0, 0, 0, 0};  ///< Σ r(T)² = q0 + q1 T + q2 T² + q3 T³ + q4 T⁴
  int count = 0;                  ///< samples in the sums
  int head = 0;                   ///< next ring slot (finite window)
  std::vector<double> ring;       ///< 3·window coefficients (α, β, γ) per sample
  double estimate = 1.0;          ///< current T̂, s

  void Save(std::ostream& out) const;
  void Load(std::istream& in);
};

/// Least squares of the IDM acceleration error
///   T̂ = argmin_{T ∈ [T_min, T_max]} Σ_k (a_obs(k) − f_IDM(T, v_h(k), s_ch(k), Δv(k)))²
/// with a_obs(k) = (v_h(k+1) − v_h(k)) / τ and Δv = v_h − v_c, updated in O(1) per sample.
///
/// Why O(1): with the guarded gap s̃ = max(s_ch, guard), g = a0 / s̃² and
/// c = s0 + v Δv / (2√(a0 b0)), the residual on the branch where the max(0, ·) of s* is
/// inactive is r(T) = e + g (c + v T)², e = a_obs − a0 (1 − (v/v_d)^δ0): a quadratic
/// α + β T + γ T². Its square is a quartic in T whose 5 coefficients are running sums;
/// the minimum over [T_min, T_max] is at an end point or a real root of the cubic
/// derivative (closed form, Newton-polished).
///
/// Clipped samples (approximation): the max is active for T < T_c = −Δv / (2√(a0 b0))
/// (the leader pulls away by more than ≈ 4.5 m/s). If T_c ≤ T_min the sample is exact on
/// the unclipped branch; if T_c ≥ T_max it is exactly constant in T (no information). If
/// T_c lies inside the bounds the branch is chosen at the T̂ current when the sample
/// arrives, which is exact whenever the final T̂ stays on the same side of T_c.
/// Samples with v_h(k+1) ≤ 0 are skipped: the speed clamp (a vehicle stopping within
/// the step) makes a_obs differ from the IDM output there.
/// Window w > 0 keeps only the last w samples by subtracting the oldest coefficients.
/// Immutable; the state lives in TimeHeadwayEstimatorState.
class TimeHeadwayEstimator {
 public:
  TimeHeadwayEstimator(const EstimatorConfig& estimator, const IdmConfig& idm, double tau);

  /// Empties `state` (sized for the window) and sets T̂ = T̂0.
  void Reset(TimeHeadwayEstimatorState* state) const;

  /// Adds the transition v_h → v_h_next observed at gap s_ch behind a leader driving
  /// at v_leader, then refits T̂ (state->estimate).
  void Update(TimeHeadwayEstimatorState* state, double v_h, double gap_ch, double v_leader,
              double v_h_next) const;

  /// argmin over [T_min, T_max] of q1 T + q2 T² + q3 T³ + q4 T⁴ (the constant q0 does
  /// not move the minimiser); `fallback` when the sums carry no information on T.
  double Minimise(const double q[5], double fallback) const;

  double initial() const { return initial_; }

 private:
  IdmModel idm_;
  double tau_, initial_, t_min_, t_max_;
  int window_, min_samples_;
};

/// Real roots of a x³ + b x² + c x + d (degenerates to a quadratic/linear equation when
/// the leading coefficients are negligible relative to the others); returns their
/// number and writes them to `roots`.
int RealCubicRoots(double a, double b, double c, double d, double roots[3]);

}  // namespace ecodrive
