#include "lib/cosim/scenario_files.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lib/core/child_process.h"
#include "lib/core/number_format.h"
#include "lib/run/atomic_file.h"

namespace ecodrive::cosim {
namespace {

// Runs `args` (args[0] looked up in PATH) with stdout and stderr appended to `log`;
// throws with the log's content when it cannot start or exits non-zero.
void RunTool(const std::vector<std::string>& args, const std::string& log) {
  ChildCommand command;
  command.argv = args;
  command.output_file = log;
  int status = -1;
  try {
    status = RunChild(command);
  } catch (const ChildStartError& e) {
    throw std::runtime_error(std::string(e.what()) + "; is SUMO installed (scripts/setup.sh)?");
  }
  if (!ExitedCleanly(status)) {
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
  o << "  <vType id=\"" << id << "\" carFollowModel=\"" << ChoiceText(h.car_follow_model) << "\" accel=\""
    << FormatNumber(h.accel, kDataNumber) << "\" decel=\"" << FormatNumber(h.decel, kDataNumber)
    << "\" emergencyDecel=\"" << FormatNumber(h.decel, kDataNumber) << "\" sigma=\""
    << FormatNumber(h.sigma, kDataNumber) << "\" tau=\"" << FormatNumber(h.tau, kDataNumber) << "\" minGap=\""
    << FormatNumber(h.min_gap, kDataNumber) << "\" length=\"" << FormatNumber(length, kDataNumber)
    << "\" speedFactor=\"" << FormatNumber(h.speed_factor, kDataNumber) << "\" speedDev=\""
    << FormatNumber(h.speed_dev, kDataNumber) << "\" lcAssertive=\"" << FormatNumber(h.lc_assertive, kDataNumber)
    << "\"" << extra << "/>\n";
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
    o << "  <vehicle id=\"" << id << "\" type=\"" << (id.rfind("cav.", 0) == 0 ? kCavType : kHumanType) << "\" route=\""
      << (on_a ? "from_a" : "from_b") << "\" depart=\"0\" departLane=\"0\" departPos=\""
      << FormatNumber(on_a ? s : s - half, kDataNumber) << "\" departSpeed=\"0\"/>\n";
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
      shape += (i ? " " : "") + FormatNumber(radius * std::cos(a), kDataNumber) + "," +
               FormatNumber(radius * std::sin(a), kDataNumber);
    }
    return shape;
  };
  std::ostringstream nodes;
  nodes << "<nodes>\n"
        << "  <node id=\"n0\" x=\"" << FormatNumber(radius, kDataNumber) << "\" y=\"0\"/>\n"
        << "  <node id=\"n1\" x=\"" << FormatNumber(-radius, kDataNumber) << "\" y=\"0\"/>\n"
        << "</nodes>\n";
  std::ostringstream edges;
  const std::string common = "numLanes=\"1\" speed=\"" + FormatNumber(r.speed_limit, kDataNumber) + "\" length=\"" +
                             FormatNumber(0.5 * r.length_m, kDataNumber) + "\"";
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
        << "  <node id=\"R\" x=\"" << FormatNumber(x_b - n.ramp_length * std::cos(angle), kDataNumber) << "\" y=\""
        << FormatNumber(-n.ramp_length * std::sin(angle), kDataNumber) << "\"/>\n"
        << "  <node id=\"B\" x=\"" << FormatNumber(x_b, kDataNumber) << "\" y=\"0\"/>\n"
        << "  <node id=\"C\" x=\"" << FormatNumber(x_c, kDataNumber) << "\" y=\"0\"/>\n"
        << "  <node id=\"D\" x=\"" << FormatNumber(x_d, kDataNumber) << "\" y=\"0\"/>\n"
        << "</nodes>\n";
  std::ostringstream edges;
  edges << "<edges>\n"
        << "  <edge id=\"" << kEdgeIn << "\" from=\"A\" to=\"B\" numLanes=\"" << n.main_lanes << "\" speed=\""
        << FormatNumber(n.speed_limit, kDataNumber) << "\"/>\n"
        << "  <edge id=\"" << kEdgeRamp << "\" from=\"R\" to=\"B\" numLanes=\"1\" speed=\""
        << FormatNumber(n.ramp_speed_limit, kDataNumber) << "\"/>\n"
        << "  <edge id=\"" << kEdgeMerge << "\" from=\"B\" to=\"C\" numLanes=\"" << n.main_lanes + 1 << "\" speed=\""
        << FormatNumber(n.speed_limit, kDataNumber) << "\"/>\n"
        << "  <edge id=\"" << kEdgeOut << "\" from=\"C\" to=\"D\" numLanes=\"" << n.main_lanes << "\" speed=\""
        << FormatNumber(n.speed_limit, kDataNumber) << "\"/>\n"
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
  if (c.scenario == CosimScenario::kRing) {
    const std::string path = dir + "/routes.rou.xml";
    WriteFileAtomically(path, RingDemand(c));
    return path;
  }
  const CosimHumanConfig& h = c.human;
  std::ostringstream o;
  o << "<routes>\n";
  o << HumanVType(h, kHumanType, h.length, "");
  // The CAV's SUMO model only inserts it (speed mode 0 afterwards); its decel/accel are U.
  o << "  <vType id=\"" << kCavType << "\" accel=\"" << FormatNumber(cav.accel, kDataNumber) << "\" decel=\""
    << FormatNumber(cav.decel, kDataNumber) << "\" emergencyDecel=\"" << FormatNumber(cav.decel, kDataNumber)
    << "\" sigma=\"0\" tau=\"1\" minGap=\"2.5\" length=\"" << FormatNumber(c.cav_length, kDataNumber)
    << "\" maxSpeed=\"60\" speedFactor=\"1\" speedDev=\"0\" color=\"1,0,0\"/>\n";
  o << "  <route id=\"main\" edges=\"" << kEdgeIn << " " << kEdgeMerge << " " << kEdgeOut << "\"/>\n";
  o << "  <route id=\"onramp\" edges=\"" << kEdgeRamp << " " << kEdgeMerge << " " << kEdgeOut << "\"/>\n";
  const std::string end = FormatNumber(c.duration_s, kDataNumber);
  if (c.scenario == CosimScenario::kTraffic) {
    const double human_main = c.main_flow * (1.0 - c.cav_penetration), cavs = c.main_flow * c.cav_penetration;
    auto flow = [&](const char* id, const char* type, const char* route, double veh_h, const char* lane) {
      if (veh_h <= 0.0) return;
      o << "  <flow id=\"" << id << "\" type=\"" << type << "\" route=\"" << route << "\" begin=\"0\" end=\"" << end
        << "\" probability=\"" << FormatNumber(std::min(1.0, veh_h / 3600.0), kDataNumber) << "\" departLane=\"" << lane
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
        << "\" departPos=\"" << FormatNumber(pos, kDataNumber) << "\" departSpeed=\""
        << FormatNumber(s.speed, kDataNumber) << "\"/>\n";
    };
    // The leader keeps to the scripted speed (its own vType) so that the string stays together.
    o << "  <vType id=\"lead\" carFollowModel=\"" << ChoiceText(h.car_follow_model) << "\" accel=\""
      << FormatNumber(h.accel, kDataNumber) << "\" decel=\"" << FormatNumber(h.decel, kDataNumber)
      << "\" emergencyDecel=\"" << FormatNumber(h.decel, kDataNumber) << "\" sigma=\""
      << FormatNumber(h.sigma, kDataNumber) << "\" tau=\"" << FormatNumber(h.tau, kDataNumber) << "\" minGap=\""
      << FormatNumber(h.min_gap, kDataNumber) << "\" length=\"" << FormatNumber(h.length, kDataNumber)
      << "\" maxSpeed=\"" << FormatNumber(s.speed, kDataNumber) << "\" speedDev=\"0\"/>\n";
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
