#pragma once
/// @file Watches the assumption behind the tube guarantee: the realised disturbance
/// w(k) = x(k+1) − A x(k) − B_c u(k) − B ā_p(0|k) must lie in W.

#include <Eigen/Dense>

#include "lib/safety/error_dynamics.h"
#include "lib/safety/tube_sets.h"

namespace ecodrive {

/// One monitored step.
struct TubeMonitorStep {
  Eigen::Vector2d w = Eigen::Vector2d::Zero();  ///< realised disturbance [m, m/s]
  bool inside = true;                           ///< w ∈ W (with 1e-9 tolerance)
  double excess = 0.0;                          ///< ‖w‖∞ − c_w (> 0: outside)
};

/// Per-env monitor (cheap value type): records every step and keeps counts.
class TubeMonitor {
 public:
  explicit TubeMonitor(const TubeSets& sets);

  /// Records the step x → x_next under applied u and predicted ā_p(0|k).
  TubeMonitorStep Record(const Eigen::Vector2d& x, double u, double ap_predicted,
                         const Eigen::Vector2d& x_next);
  void Reset();
  long steps() const { return steps_; }
  long violations() const { return violations_; }
  double max_excess() const { return max_excess_; }
  const Eigen::Vector2d& max_abs_w() const { return max_abs_w_; }

 private:
  ErrorDynamics dyn_;
  double bound_ = 0.0;
  long steps_ = 0, violations_ = 0;
  double max_excess_ = -1e300;
  Eigen::Vector2d max_abs_w_ = Eigen::Vector2d::Zero();
};

}  // namespace ecodrive
