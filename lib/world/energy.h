#pragma once
/// @file Polynomial motor power and per-vehicle energy accounting (SPEC §4).

#include "lib/config/world_config.h"

namespace ecodrive {

/// P_mot(v, a) = Σ_{i=0..3} Σ_{j=0..2} p_ij vⁱ aʲ in W (v in m/s, a in m/s²); negative
/// values are regeneration. Immutable.
class EnergyModel {
 public:
  explicit EnergyModel(const EnergyConfig& config = EnergyConfig());

  /// K(v) = Σ_i p_i1 v^{i+1}/(i+1) = p01 v + p11 v²/2 + p21 v³/3 + p31 v⁴/4, J: what the
  /// terms of P_mot linear in a integrate to over a speed change from 0 to v (∫ c1(v) a dt =
  /// ∫ c1(v) dv). A window that ends at another speed than it began is kinetic-neutral
  /// with E − (K(v_end) − K(v_start)): what it would have used ending at its start speed.
  double KineticEnergy(double v) const {
    return v * (p_[0][1] + v * (p_[1][1] / 2.0 + v * (p_[2][1] / 3.0 + v * p_[3][1] / 4.0)));
  }

  /// Motor power, W.
  double Power(double v, double a) const {
    // Horner in v for each power of a.
    const double c0 = ((p_[3][0] * v + p_[2][0]) * v + p_[1][0]) * v + p_[0][0];
    const double c1 = ((p_[3][1] * v + p_[2][1]) * v + p_[1][1]) * v + p_[0][1];
    const double c2 = ((p_[3][2] * v + p_[2][2]) * v + p_[1][2]) * v + p_[0][2];
    return (c2 * a + c1) * a + c0;
  }

 private:
  double p_[4][3];  ///< p_[i][j] multiplies vⁱ aʲ
};

/// Energy and distance of one vehicle over a run: E = Σ_k P_mot(v_k, a_k)·τ (J); the
/// consumption in kJ/km equals E / distance in J/m.
struct EnergyAccount {
  double energy_J = 0.0;
  double distance_m = 0.0;

  /// Adds one step: power P (W) held for τ (s) while travelling ds (m).
  void Add(double power_W, double tau, double ds) {
    energy_J += power_W * tau;
    distance_m += ds;
  }
  /// kJ/km (= J/m); NaN when the vehicle has not moved.
  double KjPerKm() const;
};

}  // namespace ecodrive
