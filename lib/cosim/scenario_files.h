#pragma once
/// @file The SUMO inputs of a co-simulation, written by the project at run time: the
/// highway or ring network (plain nodes/edges/connections XML → netconvert) and the demand
/// (routes).

#include <string>

#include "lib/config/cosim_config.h"

namespace ecodrive::cosim {

/// Edge ids of the generated network (the CAVs' route is kMainRoute).
inline constexpr const char* kEdgeIn = "in";
inline constexpr const char* kEdgeRamp = "ramp";
inline constexpr const char* kEdgeMerge = "merge";
inline constexpr const char* kEdgeOut = "out";
/// The ring's two half circles (scenario `ring`): kEdgeRingA from node 0 to node 1, kEdgeRingB back.
inline constexpr const char* kEdgeRingA = "ring_a";
inline constexpr const char* kEdgeRingB = "ring_b";
/// SUMO vType ids.
inline constexpr const char* kHumanType = "human";
inline constexpr const char* kCavType = "cav";

/// The longitudinal limits the CAV's vType tells SUMO (its followers read the leader's
/// decel; insertion uses both): the certifier's U.
struct CavLimits {
  double accel = 3.0;  ///< u_max, m/s²
  double decel = 3.0;  ///< −u_min, m/s²
};

/// Writes net.nod.xml, net.edg.xml, net.con.xml in `dir` and runs netconvert into
/// `dir`/net.net.xml (its output in `dir`/netconvert.log). Lane i of `in` continues as lane
/// i+1 of `merge` and lane i of `out`; the ramp feeds lane 0 of `merge`, which ends.
/// Returns the network path; throws std::runtime_error if netconvert fails (with its log).
std::string WriteHighwayNetwork(const CosimNetworkConfig& network, const std::string& dir);

/// Writes net.nod.xml, net.edg.xml in `dir` and runs netconvert into `dir`/net.net.xml: one
/// lane closed on itself, two half circles of length L/2 each (their `length` set exactly),
/// without internal junction lanes, so that the lane length driven per lap is exactly L.
std::string WriteRingNetwork(const CosimRingConfig& ring, const std::string& dir);

/// Id of vehicle i (0 ≤ i < N) of the ring: "cav.j" for the CAVs (at i = ⌊j N / cavs⌋), "h.i" otherwise.
std::string RingVehicleId(const CosimRingConfig& ring, int i);

/// Where vehicle i's front bumper starts along the ring (from the start of kEdgeRingA), m:
/// s_i = ℓ + i L/N mod L, ℓ the longest vehicle (so that vehicle 0 starts whole on its edge).
double RingDepartPosition(const CosimConfig& config, int i);

/// Writes `dir`/routes.rou.xml for config.scenario: `traffic` = three random flows
/// (humans and CAVs on the main road, humans on the ramp; per-second Bernoulli departures,
/// so SUMO's seed fixes them); `scripted_cut_in` = the four vehicles lead (its own vType
/// capped at the scripted speed), cav.0, cutter, follow; `ring` = the N vehicles at rest, front
/// bumpers at i L/N, each on a route that laps the ring for the whole run; the CAVs' vType is
/// the humans' (they drive as humans until the switch-on). Returns the path.
std::string WriteDemand(const CosimConfig& config, const CavLimits& cav, const std::string& dir);

/// Id of the CAV of the scripted cut-in and of its intruder.
inline constexpr const char* kScriptedCav = "cav.0";
inline constexpr const char* kScriptedCutter = "cutter";

}  // namespace ecodrive::cosim
