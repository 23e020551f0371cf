#include "lib/safety/tube_monitor.h"

#include <algorithm>

namespace ecodrive {

TubeMonitor::TubeMonitor(const TubeSets& sets)
    : dyn_(sets.dynamics), bound_(sets.W.Support({1, 0})) {}

TubeMonitorStep TubeMonitor::Record(const Eigen::Vector2d& x, double u, double ap_predicted,
                                    const Eigen::Vector2d& x_next) {
  TubeMonitorStep s;
  s.w = x_next - dyn_.A * x - dyn_.Bc * u - dyn_.B * ap_predicted;
  s.excess = s.w.cwiseAbs().maxCoeff() - bound_;
  s.inside = s.excess <= 1e-9;
  ++steps_;
  if (!s.inside) ++violations_;
  max_excess_ = std::max(max_excess_, s.excess);
  max_abs_w_ = max_abs_w_.cwiseMax(s.w.cwiseAbs());
  return s;
}

void TubeMonitor::Reset() {
  steps_ = 0;
  violations_ = 0;
  max_excess_ = -1e300;
  max_abs_w_.setZero();
}

}  // namespace ecodrive
