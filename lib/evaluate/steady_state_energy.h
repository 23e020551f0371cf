#pragma once
/// @file The steady state of an episode: everything after its first `transient_s` seconds
/// (the start from s_pc(0) is not an equilibrium). One definition for the evaluation's
/// *_kj_per_km_steady columns and for training's validation metric.

namespace ecodrive {

/// First step of the steady state, k0 = ⌈transient_s / τ⌉ (transitions k ≥ k0 count).
int FirstSteadyStep(double transient_s, double tau);

/// Steady-state energy and gap of one episode, fed transition by transition: energy of the
/// transitions k ≥ k0 over the distance driven from the position at k0 to the end, per
/// vehicle (J/m = kJ/km), and the mean PV–CAV gap after those transitions.
class SteadyStateTally {
 public:
  SteadyStateTally(int first_step, double tau) : k0_(first_step), tau_(tau) {}

  /// Transition k from CAV/HDV positions s_c, s_h (before it) with powers P_c, P_h (W),
  /// leaving the gap gap_pc; then `End` with the positions after the episode's last one.
  void Add(int k, double s_c, double s_h, double power_c_W, double power_h_W, double gap_pc_after);
  void End(double s_c, double s_h);

  /// NaN when the episode has no transition k ≥ k0, or no distance after k0.
  double cav_kj_per_km() const;
  double hdv_kj_per_km() const;
  double holistic_kj_per_km() const { return cav_kj_per_km() + hdv_kj_per_km(); }
  double mean_gap_pc() const;

 private:
  int k0_;
  double tau_;
  int steps_ = 0;
  double s_c0_ = 0.0, s_h0_ = 0.0, s_c_end_ = 0.0, s_h_end_ = 0.0;
  double energy_c_J_ = 0.0, energy_h_J_ = 0.0, gap_sum_ = 0.0;
};

}  // namespace ecodrive
