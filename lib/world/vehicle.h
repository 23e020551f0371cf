#pragma once
/// @file The longitudinal double integrator of one vehicle (SPEC §2).

namespace ecodrive {

/// Position s (m) and speed v (m/s) of one vehicle.
struct VehicleState {
  double s = 0.0;
  double v = 0.0;
};

/// The acceleration a vehicle actually realises over one step of length τ when it is
/// commanded `a` at speed `v`: max(a, −v/τ).
///
/// **This is where every speed clamp of the world happens.** A vehicle that would reverse
/// within the step instead brakes exactly to standstill at the end of the step; clamping
/// the *input* (not the speed after the step) keeps x(k+1) = A x(k) + B a_eff exact, so
/// positions, energy (evaluated with a_eff) and the car-following state stay consistent
/// with the linear model. For v ≥ 0 the result always gives v(k+1) ≥ 0.
inline double EffectiveAcceleration(double v, double a, double tau) {
  const double a_stop = -v / tau;
  return a < a_stop ? a_stop : a;
}

/// One step of x(k+1) = A x(k) + B a with A = [[1, τ], [0, 1]], B = [τ²/2, τ]ᵀ.
/// `a` must already be the effective acceleration (see EffectiveAcceleration).
inline VehicleState StepVehicle(const VehicleState& x, double a, double tau) {
  return {x.s + tau * x.v + 0.5 * tau * tau * a, x.v + tau * a};
}

}  // namespace ecodrive
