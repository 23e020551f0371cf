#include "lib/cosim/sumo_simulation.h"

#include <libsumo/libsumo.h>

#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "lib/core/number_format.h"

namespace ecodrive::cosim {

bool SumoSimulation::alive_ = false;

SumoSimulation::SumoSimulation(const SumoStartOptions& o) : exact_junction_gaps_(o.exact_junction_gaps) {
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

namespace {

// Shortest distance from `pos` on `lane` to the start of `target` along the lanes' links (a
// link goes through its junction-internal lane if it has one), at most `max_dist`; < 0: none.
double DistanceToLaneStart(const std::string& lane, double pos, const std::string& target, double max_dist) {
  std::multimap<double, std::string> open = {{libsumo::Lane::getLength(lane) - pos, lane}};  // by distance to its end
  std::set<std::string> done;
  while (!open.empty()) {
    const auto [to_end, from] = *open.begin();
    open.erase(open.begin());
    if (!done.insert(from).second) continue;
    for (const auto& link : libsumo::Lane::getLinks(from)) {
      const std::string& next = link.approachedInternal.empty() ? link.approachedLane : link.approachedInternal;
      if (next == target) return to_end;  // the nearest lane end first, so the first hit is the shortest
      const double next_end = to_end + libsumo::Lane::getLength(next);
      if (next_end <= max_dist) open.emplace(next_end, next);
    }
  }
  return -1.0;
}

}  // namespace

Neighbour SumoSimulation::Leader(const std::string& id, double lookahead) const {
  const auto r = libsumo::Vehicle::getLeader(id, lookahead);
  if (r.first.empty() || r.second > lookahead) return {};
  const double min_gap = libsumo::Vehicle::getMinGap(id);
  if (!exact_junction_gaps_ || r.second > 0.0) return {r.first, r.second + min_gap};
  // libsumo's getLeader returns max(0, distance) for a leader on a junction-internal lane
  // while the ego is not on that lane (libsumo Vehicle::getLeader: "avoid internal gap values
  // which may be negative"): a bumper gap below the ego's minGap reads as minGap while the
  // CAV closes in. Then the gap is measured along the lanes from the two lane positions.
  const std::string leader_lane = libsumo::Vehicle::getLaneID(r.first), own_lane = libsumo::Vehicle::getLaneID(id);
  if (leader_lane.empty() || leader_lane[0] != ':' || leader_lane == own_lane) return {r.first, r.second + min_gap};
  const double to_lane = DistanceToLaneStart(own_lane, libsumo::Vehicle::getLanePosition(id), leader_lane,
                                             lookahead + min_gap);
  if (to_lane < 0.0)
    throw std::runtime_error("SUMO: the leader '" + r.first + "' of '" + id + "' is on the internal lane '" +
                             leader_lane + "', which the links from '" + own_lane +
                             "' do not reach: its gap is unknown (libsumo reports it clamped at 0)");
  return {r.first, to_lane + libsumo::Vehicle::getLanePosition(r.first) - libsumo::Vehicle::getLength(r.first)};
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
