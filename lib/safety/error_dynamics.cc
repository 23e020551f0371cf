#include "lib/safety/error_dynamics.h"

namespace ecodrive {

ErrorDynamics MakeErrorDynamics(const DynamicsConfig& config) {
  ErrorDynamics d;
  const double tau = config.tau;
  const double h = config.headway;
  d.tau = tau;
  d.headway = h;
  d.A << 1.0, tau, 0.0, 1.0;
  d.B << 0.5 * tau * tau, tau;
  Eigen::Matrix2d H;
  H << -1.0, -h, 0.0, -1.0;
  d.Bc = H * d.B;
  return d;
}

}  // namespace ecodrive
