#include "lib/cosim/sumo_simulation.h"

#include <libsumo/libsumo.h>

#include <stdexcept>

#include "lib/core/number_format.h"

namespace ecodrive::cosim {

bool SumoSimulation::alive_ = false;

SumoSimulation::SumoSimulation(const SumoStartOptions& o) {
  if (alive_) throw std::runtime_error("libsumo hosts one simulation per process: close the running one first");
  std::vector<std::string> args = {"sumo",
                                   "--net-file",
                                   o.network,
                                   "--route-files",
                                   o.routes,
                                   "--step-length",
                                   FormatNumber(o.step_length, kDataNumber),
                                   "--step-method.ballistic",
                                   "true",
                                   "--seed",
                                   std::to_string(o.seed),
                                   "--time-to-teleport",
                                   "-1",  // never teleport jammed vehicles
                                   "--collision.action",
                                   "warn",  // report and keep the vehicles
                                   "--collision.check-junctions",
                                   "true",
                                   "--collision.mingap-factor",
                                   "0",  // a collision is a gap < 0, not < minGap
                                   "--no-step-log",
                                   "true",
                                   "--duration-log.disable",
                                   "true"};
  if (o.end_time_s > 0.0) {
    args.push_back("--end");
    args.push_back(FormatNumber(o.end_time_s, kDataNumber));
  }
  if (!o.log_file.empty()) {
    args.push_back("--log");
    args.push_back(o.log_file);
  }
  try {
    libsumo::Simulation::start(args);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("SUMO did not start: ") + e.what() +
                             (o.log_file.empty() ? "" : " (see " + o.log_file + ")"));
  }
  alive_ = true;
}

SumoSimulation::~SumoSimulation() {
  try {
    libsumo::Simulation::close();
  } catch (...) {
  }
  alive_ = false;
}

void SumoSimulation::Step() { libsumo::Simulation::step(); }
double SumoSimulation::Time() const { return libsumo::Simulation::getTime(); }
std::vector<std::string> SumoSimulation::Departed() const { return libsumo::Simulation::getDepartedIDList(); }
std::vector<std::string> SumoSimulation::Arrived() const { return libsumo::Simulation::getArrivedIDList(); }

std::vector<SumoCollision> SumoSimulation::Collisions() const {
  std::vector<SumoCollision> out;
  for (const auto& c : libsumo::Simulation::getCollisions()) out.push_back({c.collider, c.victim});
  return out;
}

std::vector<std::string> SumoSimulation::Vehicles() const { return libsumo::Vehicle::getIDList(); }
int SumoSimulation::Expected() const { return libsumo::Simulation::getMinExpectedNumber(); }
int SumoSimulation::Teleports() const { return libsumo::Simulation::getStartingTeleportNumber(); }
std::string SumoSimulation::Type(const std::string& id) const { return libsumo::Vehicle::getTypeID(id); }
double SumoSimulation::Speed(const std::string& id) const { return libsumo::Vehicle::getSpeed(id); }
double SumoSimulation::Acceleration(const std::string& id) const { return libsumo::Vehicle::getAcceleration(id); }
double SumoSimulation::Odometer(const std::string& id) const { return libsumo::Vehicle::getDistance(id); }
double SumoSimulation::Length(const std::string& id) const { return libsumo::Vehicle::getLength(id); }
std::string SumoSimulation::Lane(const std::string& id) const { return libsumo::Vehicle::getLaneID(id); }
double SumoSimulation::LanePosition(const std::string& id) const { return libsumo::Vehicle::getLanePosition(id); }
double SumoSimulation::LaneSpeedLimit(const std::string& id) const {
  return libsumo::Lane::getMaxSpeed(libsumo::Vehicle::getLaneID(id));
}
double SumoSimulation::LaneLength(const std::string& lane) const { return libsumo::Lane::getLength(lane); }

Neighbour SumoSimulation::Leader(const std::string& id, double lookahead) const {
  const auto r = libsumo::Vehicle::getLeader(id, lookahead);
  if (r.first.empty() || r.second > lookahead) return {};
  return {r.first, r.second + libsumo::Vehicle::getMinGap(id)};
}

Neighbour SumoSimulation::Follower(const std::string& id, double lookback) const {
  const auto r = libsumo::Vehicle::getFollower(id, lookback);
  if (r.first.empty()) return {};
  const double gap = r.second + libsumo::Vehicle::getMinGap(r.first);
  if (gap > lookback) return {};
  return {r.first, gap};
}

void SumoSimulation::TakeControl(const std::string& id) {
  libsumo::Vehicle::setSpeedMode(id, 0);
  libsumo::Vehicle::setLaneChangeMode(id, 0);
}
void SumoSimulation::DisableLaneChanges(const std::string& id) { libsumo::Vehicle::setLaneChangeMode(id, 0); }
void SumoSimulation::CommandSpeed(const std::string& id, double speed) { libsumo::Vehicle::setSpeed(id, speed); }
void SumoSimulation::OverwriteSpeed(const std::string& id, double speed, double acceleration) {
  libsumo::Vehicle::setPreviousSpeed(id, speed, acceleration);
}
void SumoSimulation::MoveTo(const std::string& id, const std::string& lane, double position) {
  libsumo::Vehicle::moveTo(id, lane, position);
}

}  // namespace ecodrive::cosim
