#include "lib/cosim/number_text.h"
#include "lib/cosim/scenario_files.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lib/run/atomic_file.h"

extern char** environ;

namespace ecodrive::cosim {
namespace {

// Runs `args` (args[0] looked up in PATH) with stdout and stderr appended to `log`;
// throws with the log's content when it cannot start or exits non-zero.
void RunTool(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error(args[0] + ": cannot start (" + std::string(std::strerror(rc)) +
                             "); is SUMO installed (scripts/setup.sh)?");
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error(args[0] + " failed (log " + log + "):\n" + text.str());
  }
}

// The humans' vType; decel = emergencyDecel: a human never brakes harder than `decel` (the
// backup's bound). `extra`: further attributes (with a leading space).
std::string HumanVType(const CosimHumanConfig& h, const char* id, double length, const std::string& extra) {
  std::ostringstream o;
  o << "  <vType id=\"" << id << "\" carFollowModel=\"" << h.car_follow_model << "\" accel=\"" << Num(h.accel)
    << "\" decel=\"" << Num(h.decel) << "\" emergencyDecel=\"" << Num(h.decel) << "\" sigma=\"" << Num(h.sigma)
    << "\" tau=\"" << Num(h.tau) << "\" minGap=\"" << Num(h.min_gap) << "\" length=\"" << Num(length)
    << "\" speedFactor=\"" << Num(h.speed_factor) << "\" speedDev=\"" << Num(h.speed_dev) << "\" lcAssertive=\""
    << Num(h.lc_assertive) << "\"" << extra << "/>\n";
  return o.str();
}

// The ring's routes file (RingVehicleId, WriteDemand).
std::string RingDemand(const CosimConfig& c) {
  const CosimRingConfig& r = c.ring;
  std::ostringstream o;
  o << "<routes>\n";
  o << HumanVType(c.human, kHumanType, c.human.length, "");
  o << HumanVType(c.human, kCavType, c.cav_length, " color=\"1,0,0\"");
  // Enough laps for the whole run even at the speed limit (and a margin for speeding).
  const long laps = static_cast<long>(std::ceil(1.5 * c.duration_s * r.speed_limit / r.length_m)) + 2;
  o << "  <route id=\"from_a\" edges=\"" << kEdgeRingA << " " << kEdgeRingB << "\" repeat=\"" << laps << "\"/>\n";
  o << "  <route id=\"from_b\" edges=\"" << kEdgeRingB << " " << kEdgeRingA << "\" repeat=\"" << laps << "\"/>\n";
  const double half = 0.5 * r.length_m;
  for (int i = 0; i < r.vehicles; ++i) {
    const double s = RingDepartPosition(c, i);
    const bool on_a = s < half;
    const std::string id = RingVehicleId(r, i);
    o << "  <vehicle id=\"" << id << "\" type=\"" << (id.rfind("cav.", 0) == 0 ? kCavType : kHumanType)
      << "\" route=\"" << (on_a ? "from_a" : "from_b") << "\" depart=\"0\" departLane=\"0\" departPos=\""
      << Num(on_a ? s : s - half) << "\" departSpeed=\"0\"/>\n";
  }
  o << "</routes>\n";
  return o.str();
}

}  // namespace

double RingDepartPosition(const CosimConfig& c, int i) {
  const double first = std::max(c.human.length, c.cav_length);
  return std::fmod(first + i * c.ring.length_m / c.ring.vehicles, c.ring.length_m);
}

std::string RingVehicleId(const CosimRingConfig& r, int i) {
  for (int j = 0; j < r.cavs; ++j)
    if (static_cast<long>(j) * r.vehicles / r.cavs == i) return "cav." + std::to_string(j);
  return "h." + std::to_string(i);
}

std::string WriteRingNetwork(const CosimRingConfig& r, const std::string& dir) {
  const double radius = r.length_m / (2.0 * M_PI);
  constexpr int kPointsPerHalf = 24;
  // The half circle from angle a0 to a0 + π (counter-clockwise), end nodes included.
  auto arc = [&](double a0) {
    std::string shape;
    for (int i = 0; i <= kPointsPerHalf; ++i) {
      const double a = a0 + M_PI * i / kPointsPerHalf;
      shape += (i ? " " : "") + Num(radius * std::cos(a)) + "," + Num(radius * std::sin(a));
    }
    return shape;
  };
  std::ostringstream nodes;
  nodes << "<nodes>\n"
        << "  <node id=\"n0\" x=\"" << Num(radius) << "\" y=\"0\"/>\n"
        << "  <node id=\"n1\" x=\"" << Num(-radius) << "\" y=\"0\"/>\n"
        << "</nodes>\n";
  std::ostringstream edges;
  const std::string common = "numLanes=\"1\" speed=\"" + Num(r.speed_limit) + "\" length=\"" + Num(0.5 * r.length_m) + "\"";
  edges << "<edges>\n"
        << "  <edge id=\"" << kEdgeRingA << "\" from=\"n0\" to=\"n1\" " << common << " shape=\"" << arc(0.0) << "\"/>\n"
        << "  <edge id=\"" << kEdgeRingB << "\" from=\"n1\" to=\"n0\" " << common << " shape=\"" << arc(M_PI) << "\"/>\n"
        << "</edges>\n";
  WriteFileAtomically(dir + "/net.nod.xml", nodes.str());
  WriteFileAtomically(dir + "/net.edg.xml", edges.str());
  const std::string net = dir + "/net.net.xml";
  RunTool({"netconvert", "--node-files", dir + "/net.nod.xml", "--edge-files", dir + "/net.edg.xml",
           "--no-internal-links", "true", "--no-turnarounds", "true", "--output-file", net},
          dir + "/netconvert.log");
  return net;
}

std::string WriteHighwayNetwork(const CosimNetworkConfig& n, const std::string& dir) {
  const double x_b = n.main_length, x_c = x_b + n.merge_length, x_d = x_c + n.out_length;
  // The ramp meets the main road at B from below at 10°.
  const double angle = 10.0 * M_PI / 180.0;
  std::ostringstream nodes;
  nodes << "<nodes>\n"
        << "  <node id=\"A\" x=\"0\" y=\"0\"/>\n"
        << "  <node id=\"R\" x=\"" << Num(x_b - n.ramp_length * std::cos(angle)) << "\" y=\""
        << Num(-n.ramp_length * std::sin(angle)) << "\"/>\n"
        << "  <node id=\"B\" x=\"" << Num(x_b) << "\" y=\"0\"/>\n"
        << "  <node id=\"C\" x=\"" << Num(x_c) << "\" y=\"0\"/>\n"
        << "  <node id=\"D\" x=\"" << Num(x_d) << "\" y=\"0\"/>\n"
        << "</nodes>\n";
  std::ostringstream edges;
  edges << "<edges>\n"
        << "  <edge id=\"" << kEdgeIn << "\" from=\"A\" to=\"B\" numLanes=\"" << n.main_lanes << "\" speed=\""
        << Num(n.speed_limit) << "\"/>\n"
        << "  <edge id=\"" << kEdgeRamp << "\" from=\"R\" to=\"B\" numLanes=\"1\" speed=\"" << Num(n.ramp_speed_limit)
        << "\"/>\n"
        << "  <edge id=\"" << kEdgeMerge << "\" from=\"B\" to=\"C\" numLanes=\"" << n.main_lanes + 1 << "\" speed=\""
        << Num(n.speed_limit) << "\"/>\n"
        << "  <edge id=\"" << kEdgeOut << "\" from=\"C\" to=\"D\" numLanes=\"" << n.main_lanes << "\" speed=\""
        << Num(n.speed_limit) << "\"/>\n"
        << "</edges>\n";
  std::ostringstream connections;
  connections << "<connections>\n";
  connections << "  <connection from=\"" << kEdgeRamp << "\" to=\"" << kEdgeMerge << "\" fromLane=\"0\" toLane=\"0\"/>\n";
  for (int i = 0; i < n.main_lanes; ++i) {
    connections << "  <connection from=\"" << kEdgeIn << "\" to=\"" << kEdgeMerge << "\" fromLane=\"" << i
                << "\" toLane=\"" << i + 1 << "\"/>\n";
    connections << "  <connection from=\"" << kEdgeMerge << "\" to=\"" << kEdgeOut << "\" fromLane=\"" << i + 1
                << "\" toLane=\"" << i << "\"/>\n";
  }
  connections << "</connections>\n";
  WriteFileAtomically(dir + "/net.nod.xml", nodes.str());
  WriteFileAtomically(dir + "/net.edg.xml", edges.str());
  WriteFileAtomically(dir + "/net.con.xml", connections.str());
  const std::string net = dir + "/net.net.xml";
  RunTool({"netconvert", "--node-files", dir + "/net.nod.xml", "--edge-files", dir + "/net.edg.xml",
           "--connection-files", dir + "/net.con.xml", "--no-turnarounds", "true", "--output-file", net},
          dir + "/netconvert.log");
  return net;
}

std::string WriteDemand(const CosimConfig& c, const CavLimits& cav, const std::string& dir) {
  if (c.scenario == "ring") {
    const std::string path = dir + "/routes.rou.xml";
    WriteFileAtomically(path, RingDemand(c));
    return path;
  }
  const CosimHumanConfig& h = c.human;
  std::ostringstream o;
  o << "<routes>\n";
  o << HumanVType(h, kHumanType, h.length, "");
  // The CAV's SUMO model only inserts it (speed mode 0 afterwards); its decel/accel are U.
  o << "  <vType id=\"" << kCavType << "\" accel=\"" << Num(cav.accel) << "\" decel=\"" << Num(cav.decel)
    << "\" emergencyDecel=\"" << Num(cav.decel) << "\" sigma=\"0\" tau=\"1\" minGap=\"2.5\" length=\""
    << Num(c.cav_length) << "\" maxSpeed=\"60\" speedFactor=\"1\" speedDev=\"0\" color=\"1,0,0\"/>\n";
  o << "  <route id=\"main\" edges=\"" << kEdgeIn << " " << kEdgeMerge << " " << kEdgeOut << "\"/>\n";
  o << "  <route id=\"onramp\" edges=\"" << kEdgeRamp << " " << kEdgeMerge << " " << kEdgeOut << "\"/>\n";
  const std::string end = Num(c.duration_s);
  if (c.scenario == "traffic") {
    const double human_main = c.main_flow * (1.0 - c.cav_penetration), cavs = c.main_flow * c.cav_penetration;
    auto flow = [&](const char* id, const char* type, const char* route, double veh_h, const char* lane) {
      if (veh_h <= 0.0) return;
      o << "  <flow id=\"" << id << "\" type=\"" << type << "\" route=\"" << route << "\" begin=\"0\" end=\"" << end
        << "\" probability=\"" << Num(std::min(1.0, veh_h / 3600.0)) << "\" departLane=\"" << lane
        << "\" departSpeed=\"max\" departPos=\"base\"/>\n";
    };
    flow("h", kHumanType, "main", human_main, "random");
    flow(kCavType, kCavType, "main", cavs, "random");
    flow("r", kHumanType, "onramp", c.ramp_flow, "0");
  } else {
    const CosimScriptedCutInConfig& s = c.scripted_cut_in;
    // All in the leftmost lane except the intruder, which starts beside the CAV.
    const int lane = c.network.main_lanes - 1, side = lane > 0 ? lane - 1 : -1;
    if (side < 0) throw std::invalid_argument("cosim.scripted_cut_in needs cosim.network.main_lanes >= 2");
    const double s_cav = 10.0 + s.follower_gap_m + h.length;
    const double s_lead = s_cav + s.leader_gap_m + h.length;
    auto vehicle = [&](const std::string& id, const char* type, int l, double pos) {
      o << "  <vehicle id=\"" << id << "\" type=\"" << type << "\" route=\"main\" depart=\"0\" departLane=\"" << l
        << "\" departPos=\"" << Num(pos) << "\" departSpeed=\"" << Num(s.speed) << "\"/>\n";
    };
    // The leader keeps to the scripted speed (its own vType) so that the string stays together.
    o << "  <vType id=\"lead\" carFollowModel=\"" << h.car_follow_model << "\" accel=\"" << Num(h.accel)
      << "\" decel=\"" << Num(h.decel) << "\" emergencyDecel=\"" << Num(h.decel) << "\" sigma=\"" << Num(h.sigma)
      << "\" tau=\"" << Num(h.tau) << "\" minGap=\"" << Num(h.min_gap) << "\" length=\"" << Num(h.length)
      << "\" maxSpeed=\"" << Num(s.speed) << "\" speedDev=\"0\"/>\n";
    vehicle("lead", "lead", lane, s_lead);
    vehicle(kScriptedCav, kCavType, lane, s_cav);
    vehicle(kScriptedCutter, kHumanType, side, s_cav);
    vehicle("follow", kHumanType, lane, 10.0);
  }
  o << "</routes>\n";
  const std::string path = dir + "/routes.rou.xml";
  WriteFileAtomically(path, o.str());
  return path;
}

}  // namespace ecodrive::cosim
