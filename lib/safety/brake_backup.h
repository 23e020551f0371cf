#pragma once
/// @file The brake backup of the certification layer and its guarantee condition.
///
/// Backup input: u_b = max(u_min, −v_c/τ), i.e. brake at the limit and stop exactly (the
/// stop clamp of the world never changes it). Guarantee (proof in lib/safety/README.md):
/// let the CAV apply u_b from step k until it stands, and let the leader's effective
/// acceleration satisfy a_p ≥ −b_L at every step (b_L = mpc.leader_decel_max; a stopped
/// leader stays stopped) with its speed known to ±δ_v. Then the bumper-to-bumper gap at every
/// later sample is at least BrakeBackupMinGap(gap(k), v_c(k), v_p(k) − δ_v, ...), the gap of
/// the worst case in which the leader brakes at exactly b_L to standstill. The worst case is
/// worst at every sample because the leader's position is monotone in its accelerations.

namespace ecodrive {

/// The backup acceleration for a CAV at speed v_c (m/s): max(u_min, −v_c/τ).
double BrakeBackupInput(double v_c, double u_min, double tau);

/// Smallest gap (m) at the samples k, k+1, … of the worst case: the CAV brakes with
/// BrakeBackupInput, the leader with max(−leader_decel, −v_p/τ), both until they stand;
/// gap, v_c, v_p at step k. Exact for the discrete double integrators of SPEC §2.
double BrakeBackupMinGap(double gap, double v_c, double v_p, double u_min, double leader_decel, double tau);

/// BrakeBackupMinGap one step later, after the CAV applies u (stop-clamped: max(u, −v_c/τ))
/// at step k while the leader brakes at max(−leader_decel, −v_p/τ): the worst case of the
/// leader's step-k acceleration, since its later positions are monotone in it.
double BrakeBackupMinGapAfter(double u, double gap, double v_c, double v_p, double u_min, double leader_decel,
                              double tau);

/// The brake-savability bound of the CAV's input at step k (mpc.brake_savable).
struct SavableInputBound {
  /// The largest u in [u_b, u_max] (u_b = BrakeBackupInput) with
  /// BrakeBackupMinGapAfter(u) > min_gap, to 1e-12 m/s² from below; u_b if none.
  double u_bound = 0.0;
  /// Whether the state is brake-savable: BrakeBackupMinGapAfter(u_b) > min_gap. Then every
  /// u ≤ u_bound keeps the next state brake-savable, and u_b is such a u, so applying only
  /// inputs ≤ u_bound (or u_b) keeps the gap above min_gap at every later sample for every
  /// leader braking at most at leader_decel (proof in lib/safety/README.md).
  bool savable = false;
};

/// Computes the bound by a bracketing root search (regula falsi, Illinois, with bisection
/// steps): BrakeBackupMinGapAfter is continuous and strictly decreasing in u (a larger input
/// lowers the next gap and raises the next CAV speed).
SavableInputBound BrakeSavableInputBound(double gap, double v_c, double v_p, double u_min, double u_max,
                                         double leader_decel, double tau, double min_gap);

}  // namespace ecodrive
