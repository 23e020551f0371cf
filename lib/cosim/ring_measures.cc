#include "lib/cosim/ring_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ecodrive::cosim {

RingWaveMeasures::RingWaveMeasures(const EnergyModel& energy, double tau, double ring_length_m, double braking_decel,
                                   std::vector<std::string> cavs)
    : tau_(tau),
      length_(ring_length_m),
      braking_decel_(braking_decel),
      cavs_(std::move(cavs)),
      humans_(energy, tau),
      cav_energy_(energy, tau) {}

bool RingWaveMeasures::IsCav(const std::string& id) const {
  return std::find(cavs_.begin(), cavs_.end(), id) != cavs_.end();
}

void RingWaveMeasures::AddStep(const std::vector<RingVehicleState>& vehicles) {
  if (vehicles.empty()) throw std::invalid_argument("RingWaveMeasures: a step without vehicles");
  if (steps_ > 0 && vehicles.size() != vehicles_)
    throw std::invalid_argument("RingWaveMeasures: the number of vehicles changed on the ring");
  vehicles_ = vehicles.size();
  const double n = static_cast<double>(vehicles.size());
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& v : vehicles) sum += v.speed;
  const double mean = sum / n;
  for (const auto& v : vehicles) sum_sq += (v.speed - mean) * (v.speed - mean);
  std_sum_ += std::sqrt(sum_sq / n);
  mean_sum_ += mean;
  ++steps_;
  for (const auto& v : vehicles) {
    const bool cav = IsCav(v.id);
    (cav ? cav_energy_ : humans_).Record(v.id, v.speed, v.odometer);
    const auto last = last_speed_.find(v.id);
    if (last != last_speed_.end()) {
      const bool braking = (v.speed - last->second) / tau_ < -braking_decel_;
      bool& was = braking_[v.id];
      if (braking && !was) {
        ++braking_events_;
        if (cav) ++cav_braking_events_;
      }
      was = braking;
    }
    last_speed_[v.id] = v.speed;
  }
}

RingMeasures RingWaveMeasures::Result() const {
  RingMeasures m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.steps = steps_;
  m.velocity_std = steps_ > 0 ? std_sum_ / steps_ : nan;
  m.mean_speed = steps_ > 0 ? mean_sum_ / steps_ : nan;
  m.throughput_veh_h = static_cast<double>(vehicles_) * m.mean_speed / length_ * 3600.0;
  EnergyAccount fleet = humans_.Total();
  fleet.energy_J += cav_energy_.Total().energy_J;
  fleet.distance_m += cav_energy_.Total().distance_m;
  m.fleet_kj_per_km = fleet.KjPerKm();
  m.human_kj_per_km = humans_.Total().KjPerKm();
  m.cav_kj_per_km = cav_energy_.Total().KjPerKm();
  m.braking_events = braking_events_;
  m.cav_braking_events = cav_braking_events_;
  return m;
}

}  // namespace ecodrive::cosim
