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

}  // namespace ecodrive
