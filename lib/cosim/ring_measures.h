#pragma once
/// @file The stop-and-go wave measures of the ring road (issue 25; Stern et al. 2018): fleet
/// velocity standard deviation, mean speed, throughput, fleet and CAV energy, braking events,
/// from the vehicles' speeds and odometers at each step of the measuring window.

#include <map>
#include <string>
#include <vector>

#include "lib/cosim/fleet_energy.h"

namespace ecodrive::cosim {

/// One vehicle at one step.
struct RingVehicleState {
  std::string id;
  double speed = 0.0;     ///< m/s
  double odometer = 0.0;  ///< distance driven, m
};

/// The measures of one run (all over the measuring window unless said otherwise).
struct RingMeasures {
  double switch_on_s = 0.0;     ///< the CAVs drive from here
  double window_start_s = 0.0;  ///< switch-on + measure_after_s
  int steps = 0;                ///< steps in the window
  /// Mean over the steps of the standard deviation (population, 1/N) of all N speeds, m/s.
  double velocity_std = 0.0;
  double mean_speed = 0.0;      ///< v̄: mean over the steps of the mean speed, m/s
  double throughput_veh_h = 0.0;  ///< N v̄ / L · 3600
  double fleet_kj_per_km = 0.0;   ///< every vehicle's energy over every vehicle's distance
  double human_kj_per_km = 0.0;   ///< the same over the humans only
  double cav_kj_per_km = 0.0;     ///< over the CAVs only (NaN without CAVs)
  /// Onsets of a deceleration beyond braking_decel (a_k = (v_{k+1} − v_k)/τ), all vehicles.
  int braking_events = 0;
  int cav_braking_events = 0;
  // Since the switch-on (filled by the run, not by RingWaveMeasures):
  double min_gap_m = 0.0;       ///< smallest bumper-to-bumper gap of any vehicle, m
  double cav_min_gap_m = 0.0;   ///< of the CAVs, m (NaN without CAVs)
  int collisions = 0;           ///< distinct colliding pairs
  int collisions_warmup = 0;    ///< before the switch-on
  /// velocity_std over the measure_after_s before the switch-on: the waves the CAVs meet.
  double velocity_std_at_switch_on = 0.0;
};

/// Accumulates the window's steps. Vehicles are identified by id; `cavs` lists the CAVs.
class RingWaveMeasures {
 public:
  RingWaveMeasures(const EnergyModel& energy, double tau, double ring_length_m, double braking_decel,
                   std::vector<std::string> cavs);
  /// One step: every vehicle of the ring, one step after the previous call.
  void AddStep(const std::vector<RingVehicleState>& vehicles);
  /// velocity_std, mean_speed, throughput, energies and braking events; the other fields 0.
  RingMeasures Result() const;

 private:
  bool IsCav(const std::string& id) const;

  double tau_, length_, braking_decel_;
  std::vector<std::string> cavs_;
  FleetEnergy humans_, cav_energy_;
  std::map<std::string, double> last_speed_;
  std::map<std::string, bool> braking_;
  int steps_ = 0;
  std::size_t vehicles_ = 0;
  double std_sum_ = 0.0, mean_sum_ = 0.0;
  int braking_events_ = 0, cav_braking_events_ = 0;
};

}  // namespace ecodrive::cosim
