#include "lib/cosim/fleet_energy.h"

namespace ecodrive::cosim {

void FleetEnergy::Record(const std::string& id, double speed, double odometer) {
  auto [it, first] = vehicles_.try_emplace(id);
  Vehicle& v = it->second;
  if (!first) {
    const double power = model_.Power(v.speed, (speed - v.speed) / tau_);
    const double ds = odometer - v.odometer;
    v.account.Add(power, tau_, ds);
    total_.Add(power, tau_, ds);
  }
  v.speed = speed;
  v.odometer = odometer;
}

EnergyAccount FleetEnergy::Of(const std::string& id) const {
  const auto it = vehicles_.find(id);
  return it == vehicles_.end() ? EnergyAccount() : it->second.account;
}

}  // namespace ecodrive::cosim
