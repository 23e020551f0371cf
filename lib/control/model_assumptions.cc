#include "lib/control/model_assumptions.h"

#include <sstream>

#include "lib/config/config_error.h"
#include "lib/world/disturbance.h"

namespace ecodrive {

void RequireDisturbanceWithinMpcBound(const ExperimentConfig& config) {
  const DisturbanceConfig& d = config.world.disturbance;
  if (d.beyond_mpc_bound) return;
  // Only noisy_truth's prediction error is bounded by configuration (n_p); "truth" has none.
  DisturbanceConfig configured = d;
  if (d.predictor != PvPredictor::kNoisyTruth) configured.prediction_bound = 0.0;
  const Eigen::Vector2d w = DisturbanceBound(configured, config.world.dynamics.tau);
  const double c_w = config.mpc.disturbance_bound;
  // A relative margin of 1e-12: the paper's own numbers meet the bound with equality (w2 = 0.3).
  if (w(0) <= c_w * (1.0 + 1e-12) && w(1) <= c_w * (1.0 + 1e-12)) return;
  std::ostringstream m;
  m << "key 'mpc.disturbance_bound': the world's noise exceeds the MPC's W = {|w|inf <= " << c_w
    << "}: |w1| <= b_s + tau b_v + tau^2/2 n_p = " << w(0) << ", |w2| <= b_v + tau n_p = " << w(1)
    << " (world.disturbance.measurement_bound_s = " << d.measurement_bound_s
    << ", measurement_bound_v = " << d.measurement_bound_v << ", prediction_bound = " << configured.prediction_bound
    << ", world.dynamics.tau = " << config.world.dynamics.tau
    << "), so the certificate would not hold. Raise mpc.disturbance_bound, lower the noise, or set "
       "world.disturbance.beyond_mpc_bound: true for a stress test";
  throw ConfigError(m.str());
}

}  // namespace ecodrive
