#include "lib/world/car_following.h"

namespace ecodrive {

CarFollowingModel::CarFollowingModel(const DynamicsConfig& config)
    : tau(config.tau), headway(config.headway), standstill_distance(config.standstill_distance) {
  A << 1.0, tau, 0.0, 1.0;
  B << 0.5 * tau * tau, tau;
  H << -1.0, -headway, 0.0, -1.0;
  Bc = H * B;
}

}  // namespace ecodrive
