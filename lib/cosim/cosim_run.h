#pragma once
/// @file One SUMO co-simulation run: SUMO's traffic with every CAV driven by one ecodrive
/// controller (issue 12). Runs execute one after the other in the process (libsumo hosts one
/// simulation at a time; it restarts cleanly after a close).

#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/world/energy.h"
#include "lib/control/controller_spec.h"
#include "lib/cosim/cav_agent.h"
#include "lib/cosim/leader_recording.h"
#include "lib/cosim/ring_traffic.h"

namespace ecodrive::cosim {

/// One controller of a co-simulation, parsed from "LABEL[:FACTORY]" (no scenario).
using CosimControllerSpec = ControllerSpec;

/// Parses cosim.controllers and attaches cosim.policies then `policies` ("LABEL=path") by the
/// one controller-spec parser, then checks what SUMO adds: ConfigError naming the key for
/// malformed or duplicate entries, unknown controllers, a policy for an unknown label, a
/// controller that needs a policy without one, and SUMO's drivers braking beyond what the
/// certificate assumes (certified controllers).
std::vector<CosimControllerSpec> ParseCosimControllers(const ExperimentConfig& config,
                                                       const std::vector<std::string>& policies);

/// Traffic-level figures of one run (all vehicles).
struct TrafficStats {
  int steps = 0;
  double simulated_s = 0.0;
  int inserted = 0, arrived = 0, cavs = 0;
  int max_vehicles = 0, max_cavs = 0;  ///< largest number in the network at once
  double throughput_veh_h = 0.0;       ///< arrivals per simulated hour
  double mean_speed = 0.0;             ///< over vehicle-steps, m/s
  int collisions = 0;                  ///< distinct colliding pairs (any vehicles)
  int teleports = 0;                   ///< (teleports are off: jams never teleport)
  /// Every vehicle through the EV model (FleetEnergy), and the humans alone (issue 24 item 4).
  EnergyAccount fleet, humans;
};

/// One row of cut_in_traces.csv: a CAV step within the window around a cut-in.
struct CutInTraceRow {
  std::string run, cav;
  int event = 0;       ///< index of the cut-in in events.csv (over all runs)
  double t_rel = 0.0;  ///< s after the cut-in
  CavTraceRow row;
};

struct CosimRunResult {
  CosimControllerSpec spec;
  std::vector<CavCase> cases;       ///< in departure order
  std::vector<CavEvent> events;     ///< in time order per CAV, CAVs in departure order
  std::vector<CutInTraceRow> traces;
  TrafficStats traffic;
  double wall_s = 0.0, cpu_s = 0.0;  ///< of the whole run
  double sumo_s = 0.0;               ///< wall time inside SUMO's steps
  long decisions = 0;                ///< controller decisions (CAV-steps)
  RingMeasures ring;                 ///< scenario ring only
  std::vector<RingTrajectoryRow> ring_trajectory;  ///< scenario ring only
  std::vector<RecordedSegment> recorded_leaders;   ///< cosim.record_leaders only
};

/// Where the SUMO inputs are (written once, shared by the runs).
struct CosimInputs {
  std::string network, routes, log_dir;
};

/// Writes the network and demand of `config.cosim` into `dir`.
CosimInputs PrepareCosimInputs(const ExperimentConfig& config, const std::string& dir);

/// Runs `config.cosim.duration_s` of simulated time with every CAV driven by `spec`.
/// `event_offset` numbers this run's cut-ins after those of earlier runs.
CosimRunResult RunCosimulation(const ExperimentConfig& config, const CosimControllerSpec& spec,
                               const CosimInputs& inputs, int event_offset = 0);

}  // namespace ecodrive::cosim
