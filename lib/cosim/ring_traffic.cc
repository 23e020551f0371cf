#include "lib/cosim/ring_traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lib/config/config_error.h"
#include "lib/core/number_format.h"
#include "lib/cosim/scenario_files.h"

namespace ecodrive::cosim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Seeds the humans' noise apart from SUMO's own stream (cosim.seed seeds both).
constexpr std::uint64_t kNoiseStream = 0x52494e47;  // "RING"

std::vector<std::string> CavIds(const CosimRingConfig& r) {
  std::vector<std::string> ids;
  for (int j = 0; j < r.cavs; ++j) ids.push_back("cav." + std::to_string(j));
  return ids;
}

}  // namespace

void CheckRingConfig(const CosimConfig& c) {
  const CosimRingConfig& r = c.ring;
  const double spacing = r.length_m / r.vehicles;
  const double needed = std::max(c.human.length, c.cav_length) + c.human.min_gap;
  if (spacing < needed)
    throw ConfigError(
        "cosim.ring.length_m: " + FormatNumber(r.length_m, kDataNumber) + " m for " + std::to_string(r.vehicles) +
        " vehicles (cosim.ring.vehicles) leaves " + FormatNumber(spacing, kDataNumber) +
        " m per vehicle, below the longest vehicle + cosim.human.min_gap = " + FormatNumber(needed, kDataNumber) +
        " m");
  if (c.duration_s <= r.warmup_s + r.measure_after_s)
    throw ConfigError("cosim.duration_s: " + FormatNumber(c.duration_s, kDataNumber) +
                      " s leaves no measuring window after cosim.ring.warmup_s + cosim.ring.measure_after_s = " +
                      FormatNumber(r.warmup_s + r.measure_after_s, kDataNumber) + " s");
}

RingTraffic::RingTraffic(const ExperimentConfig& config, SumoSimulation* sim)
    : config_(config),
      sim_(sim),
      cavs_(CavIds(config.cosim.ring)),
      rng_(static_cast<std::uint64_t>(config.cosim.seed) ^ (kNoiseStream << 20)),
      window_(EnergyModel(config.world.energy), config.world.dynamics.tau, config.cosim.ring.length_m,
              config.cosim.ring.braking_decel, cavs_),
      before_switch_on_(EnergyModel(config.world.energy), config.world.dynamics.tau, config.cosim.ring.length_m,
                        config.cosim.ring.braking_decel, cavs_),
      min_gap_(std::numeric_limits<double>::infinity()),
      cav_min_gap_(std::numeric_limits<double>::infinity()) {
  const CosimRingConfig& r = config.cosim.ring;
  for (int i = 0; i < r.vehicles; ++i) {
    ids_.push_back(RingVehicleId(r, i));
    depart_position_.push_back(RingDepartPosition(config.cosim, i));
  }
  last_speed_.assign(ids_.size(), kNaN);
}

void RingTraffic::PerturbHumans() {
  const CosimHumanConfig& h = config_.cosim.human;
  const double tau = config_.world.dynamics.tau, sigma = config_.cosim.ring.accel_noise;
  const auto present = sim_->Vehicles();
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const double xi = normal_(rng_);  // drawn for every vehicle, driven or not
    const std::string& id = ids_[i];
    if (std::find(present.begin(), present.end(), id) == present.end()) continue;
    const bool driven = switched_on_ && std::find(cavs_.begin(), cavs_.end(), id) != cavs_.end();
    double v = sim_->Speed(id);
    if (!driven && !std::isnan(last_speed_[i]) && sigma > 0.0) {
      const double a = std::clamp((v - last_speed_[i]) / tau + sigma * xi, -h.decel, h.accel);
      v = std::max(0.0, last_speed_[i] + a * tau);
      sim_->OverwriteSpeed(id, v, (v - last_speed_[i]) / tau);
    }
    last_speed_[i] = v;
  }
}

std::vector<std::string> RingTraffic::SwitchOn(double t) {
  if (switched_on_ || t + 1e-9 < config_.cosim.ring.warmup_s) return {};
  const int present = static_cast<int>(sim_->Vehicles().size());
  if (present != config_.cosim.ring.vehicles)
    throw std::runtime_error("ring: " + std::to_string(present) + " of " + std::to_string(config_.cosim.ring.vehicles) +
                             " vehicles on the ring at the switch-on (t = " + std::to_string(t) +
                             " s): SUMO could not insert them all; lower cosim.ring.vehicles or raise cosim.ring.length_m");
  switched_on_ = true;
  switch_on_s_ = t;
  return cavs_;
}

std::vector<RingVehicleState> RingTraffic::States() const {
  std::vector<RingVehicleState> out;
  for (const auto& id : ids_) out.push_back({id, sim_->Speed(id), sim_->Odometer(id)});
  return out;
}

void RingTraffic::Record(double t) {
  const CosimRingConfig& r = config_.cosim.ring;
  const auto present = sim_->Vehicles();
  for (const auto& c : sim_->Collisions()) {
    auto& list = switched_on_ ? collisions_ : collisions_warmup_;
    const std::pair<std::string, std::string> pair(c.collider, c.victim);
    if (std::find(list.begin(), list.end(), pair) == list.end()) list.push_back(pair);
  }
  if (static_cast<int>(present.size()) != r.vehicles) return;  // still inserting
  if (t + 1e-9 >= next_trajectory_s_) {
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      const bool driven = switched_on_ && std::find(cavs_.begin(), cavs_.end(), ids_[i]) != cavs_.end();
      const double s = std::fmod(depart_position_[i] + sim_->Odometer(ids_[i]), r.length_m);
      trajectory_.push_back({t, ids_[i], s, sim_->Speed(ids_[i]), driven});
    }
    next_trajectory_s_ += r.trajectory_period_s;
  }
  if (!switched_on_) {
    if (t + 1e-9 >= r.warmup_s - r.measure_after_s) before_switch_on_.AddStep(States());
    return;
  }
  for (const auto& id : ids_) {
    const Neighbour leader = sim_->Leader(id, r.length_m);
    if (leader.id.empty()) continue;
    min_gap_ = std::min(min_gap_, leader.gap);
    if (std::find(cavs_.begin(), cavs_.end(), id) != cavs_.end()) cav_min_gap_ = std::min(cav_min_gap_, leader.gap);
  }
  if (t + 1e-9 >= switch_on_s_ + r.measure_after_s) window_.AddStep(States());
}

RingMeasures RingTraffic::Measures() const {
  RingMeasures m = window_.Result();
  m.switch_on_s = switch_on_s_;
  m.window_start_s = switch_on_s_ + config_.cosim.ring.measure_after_s;
  m.min_gap_m = min_gap_;
  m.cav_min_gap_m = cavs_.empty() ? kNaN : cav_min_gap_;
  m.collisions = static_cast<int>(collisions_.size());
  m.collisions_warmup = static_cast<int>(collisions_warmup_.size());
  m.velocity_std_at_switch_on = before_switch_on_.Result().velocity_std;
  return m;
}

}  // namespace ecodrive::cosim
