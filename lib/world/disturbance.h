#pragma once
/// @file The disturbance models of SPEC §3: PV acceleration prediction noise, PV
/// measurement noise entering the PV transition, HDV multiplicative noise.

#include <cstdint>

#include <Eigen/Dense>

#include "lib/config/world_config.h"
#include "lib/world/leader_profile.h"
#include "lib/world/random.h"
#include "lib/world/vehicle.h"

namespace ecodrive {

/// Δ_p = [Δs, Δv] of the PV transition x_p(k+1) = A (x_p(k) + Δ_p(k)) + B a_p(k).
struct PvNoise {
  double ds = 0.0;  ///< m, U[−b_s, b_s]
  double dv = 0.0;  ///< m/s, U[−b_v, b_v]
};

/// Draws Δs then Δv (zero without drawing when disturbances are disabled).
template <class Rng>
PvNoise SamplePvNoise(Rng& rng, const DisturbanceConfig& c) {
  if (!c.enabled) return {};
  PvNoise n;
  n.ds = UniformReal(rng, -c.measurement_bound_s, c.measurement_bound_s);
  n.dv = UniformReal(rng, -c.measurement_bound_v, c.measurement_bound_v);
  return n;
}

/// Whether world.disturbance.pv_noise puts Δ_p into the CAV's measurement (not the PV's motion).
inline bool PvNoiseInMeasurement(const DisturbanceConfig& c) { return c.pv_noise != PvNoiseMode::kTransition; }

/// The measurement error of a measurement mode from the step's draw n (SamplePvNoise):
/// "measurement" n itself, "measurement_vertices" each component at ±its bound with the sign
/// of n, "measurement_optimistic" (+b_s, +b_v). Zero when disturbances are disabled.
inline PvNoise MeasurementError(const PvNoise& n, const DisturbanceConfig& c) {
  if (!c.enabled) return {};
  if (c.pv_noise == PvNoiseMode::kMeasurementVertices)
    return {n.ds >= 0.0 ? c.measurement_bound_s : -c.measurement_bound_s,
            n.dv >= 0.0 ? c.measurement_bound_v : -c.measurement_bound_v};
  if (c.pv_noise == PvNoiseMode::kMeasurementOptimistic) return {c.measurement_bound_s, c.measurement_bound_v};
  return n;
}

/// The factor (1 + Δa_h), Δa_h ~ N(0, σ_h²) truncated to [−n_h, n_h], that multiplies the
/// HDV's IDM acceleration (1 without drawing when disturbances are disabled).
template <class Rng>
double SampleHdvNoiseFactor(Rng& rng, const DisturbanceConfig& c) {
  if (!c.enabled) return 1.0;
  return 1.0 + TruncatedNormal(rng, c.hdv_sigma, c.hdv_bound);
}

/// PV transition exactly as the paper writes it, x_p(k+1) = A (x_p(k) + Δ_p) + B a_p(k).
/// Stop clamp: the perturbed speed v + Δv is floored at 0 and a_p is replaced by
/// EffectiveAcceleration(v + Δv, a_p, τ), so the PV never reverses. Where this clamp acts
/// (only at standstill) the realised w may leave the bound of DisturbanceBound.
inline VehicleState StepPv(const VehicleState& x, double a_p, const PvNoise& n, double tau) {
  VehicleState perturbed{x.s + n.ds, x.v + n.dv};
  if (perturbed.v < 0.0) perturbed.v = 0.0;
  return StepVehicle(perturbed, EffectiveAcceleration(perturbed.v, a_p, tau), tau);
}

/// The prediction ā_p(i|k), i = 0…N−1, of the PV acceleration made at step k of a profile
/// (SPEC §3), written to out[0..N−1]:
///  - "noisy_truth": a_p(k+i) + Δa_p, Δa_p ~ N(0, σ²) truncated to [−n_p, n_p], drawn
///    independently per i from a SplitMix64 stream seeded with `key`, so the same key
///    gives the same prediction (the world derives key from env, episode and k);
///  - "truth": a_p(k+i);  "constant_speed": 0;  "constant_accel": a_p(k).
/// Beyond the profile's end ā_p = 0 (the leader cruises). Disabled disturbances make
/// "noisy_truth" noise-free.
void PredictPvAcceleration(const LeaderProfile& profile, int k, int horizon,
                           const DisturbanceConfig& config, std::uint64_t key, double* out);

/// Componentwise bound on w = A Δ_p + B (a_p − ā_p) for the noisy_truth predictor:
/// [b_s + τ b_v + τ²/2 n_p,  b_v + τ n_p].
Eigen::Vector2d DisturbanceBound(const DisturbanceConfig& config, double tau);

}  // namespace ecodrive
