#include "lib/world/disturbance.h"

namespace ecodrive {

void PredictPvAcceleration(const LeaderProfile& p, int k, int horizon, const DisturbanceConfig& c,
                           std::uint64_t key, double* out) {
  const int last = p.size() - 1;  // a(last) = 0: the leader cruises from there on
  if (c.predictor == PvPredictor::kConstantSpeed) {
    for (int i = 0; i < horizon; ++i) out[i] = 0.0;
  } else if (c.predictor == PvPredictor::kConstantAccel) {
    const double a = p.Accel(k);
    for (int i = 0; i < horizon; ++i) out[i] = k + i < last ? a : 0.0;
  } else if (c.predictor == PvPredictor::kTruth || !c.enabled) {
    for (int i = 0; i < horizon; ++i) out[i] = p.Accel(k + i);
  } else {  // noisy_truth
    SplitMix64 rng(key);
    for (int i = 0; i < horizon; ++i) {
      out[i] = k + i < last ? p.Accel(k + i) + TruncatedNormal(rng, c.prediction_sigma, c.prediction_bound)
                            : 0.0;
    }
  }
}

Eigen::Vector2d DisturbanceBound(const DisturbanceConfig& c, double tau) {
  const double np = c.enabled ? c.prediction_bound : 0.0;
  const double bs = c.enabled ? c.measurement_bound_s : 0.0;
  const double bv = c.enabled ? c.measurement_bound_v : 0.0;
  return {bs + tau * bv + 0.5 * tau * tau * np, bv + tau * np};
}

}  // namespace ecodrive
