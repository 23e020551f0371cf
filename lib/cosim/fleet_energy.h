#pragma once
/// @file Fleet energy: every vehicle of a SUMO run through the project's EV model (SPEC §4),
/// not only the CAVs and their followers (issues 24 and 25).

#include <map>
#include <string>

#include "lib/world/energy.h"

namespace ecodrive::cosim {

/// Per vehicle, between two consecutive records k and k+1 of it: E += P_mot(v_k, a_k)·τ with
/// a_k = (v_{k+1} − v_k)/τ, distance += odometer_{k+1} − odometer_k (the accounting of a CAV
/// in CavAgent). The fleet's kJ/km is the summed energy over the summed distance.
class FleetEnergy {
 public:
  FleetEnergy(const EnergyModel& model, double tau) : model_(model), tau_(tau) {}

  /// Vehicle `id` at this step: speed (m/s) and odometer (m). Records are one step apart; a
  /// vehicle's first record only starts its account.
  void Record(const std::string& id, double speed, double odometer);

  /// The sum over every vehicle.
  const EnergyAccount& Total() const { return total_; }
  /// One vehicle's account (empty if never recorded twice).
  EnergyAccount Of(const std::string& id) const;

 private:
  struct Vehicle {
    double speed = 0.0, odometer = 0.0;
    EnergyAccount account;
  };
  EnergyModel model_;
  double tau_;
  std::map<std::string, Vehicle> vehicles_;
  EnergyAccount total_;
};

}  // namespace ecodrive::cosim
