#pragma once
/// @file The ring road's part of a co-simulation run (scenario `ring`, issue 25): the humans'
/// Gaussian acceleration noise on top of SUMO's car-following model, the CAVs' switch-on
/// after the warm-up, and the wave measures and time-space trajectory.

#include <random>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/cosim/ring_measures.h"
#include "lib/cosim/sumo_simulation.h"

namespace ecodrive::cosim {

/// What the ring needs beyond each key's own bounds: room for every vehicle at rest (L/N ≥
/// length + minGap of the humans and CAVs) and a measuring window within cosim.duration_s;
/// ConfigError naming the key otherwise.
void CheckRingConfig(const CosimConfig& cosim);

/// One row of ring_trajectories.csv.
struct RingTrajectoryRow {
  double t_s = 0.0;
  std::string vehicle;
  double position_m = 0.0;  ///< front bumper along the ring, in [0, L)
  double speed = 0.0;       ///< m/s
  bool controlled = false;  ///< driven by the project's controller (a CAV after the switch-on)
};

class RingTraffic {
 public:
  /// `sim` is borrowed for the run.
  RingTraffic(const ExperimentConfig& config, SumoSimulation* sim);

  /// Right after SUMO's step: the speed of every vehicle the project does not drive becomes
  /// v_k + τ clip(a_SUMO + σ ξ, −decel, accel), a_SUMO = (v_SUMO − v_k)/τ, ξ ~ N(0, 1) drawn
  /// for every vehicle in a fixed order (so each controller's run meets the same draws).
  void PerturbHumans();
  /// The CAVs to hand to the controller now: all of them at the first step at or after
  /// ring.warmup_s, none otherwise. Throws if not every vehicle is on the ring by then.
  std::vector<std::string> SwitchOn(double t);
  /// Accounts the step at time t (after PerturbHumans and the CAVs' decisions).
  void Record(double t);

  RingMeasures Measures() const;
  const std::vector<RingTrajectoryRow>& trajectory() const { return trajectory_; }

 private:
  std::vector<RingVehicleState> States() const;

  const ExperimentConfig& config_;
  SumoSimulation* sim_;
  std::vector<std::string> ids_, cavs_;  ///< vehicle i's id; the CAVs'
  std::vector<double> depart_position_;
  std::vector<double> last_speed_;       ///< after the noise; NaN before the first step
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  bool switched_on_ = false;
  double switch_on_s_ = 0.0, next_trajectory_s_ = 0.0;
  RingWaveMeasures window_, before_switch_on_;
  double min_gap_, cav_min_gap_;
  std::vector<std::pair<std::string, std::string>> collisions_, collisions_warmup_;
  std::vector<RingTrajectoryRow> trajectory_;
};

}  // namespace ecodrive::cosim
