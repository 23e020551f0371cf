#include "lib/cosim/cosim_run.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "lib/config/config_error.h"
#include "lib/cosim/fleet_energy.h"
#include "lib/cosim/ring_traffic.h"
#include "lib/cosim/scenario_files.h"
#include "lib/cosim/sumo_simulation.h"
#include "lib/control/controller_registry.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/observation.h"

namespace ecodrive::cosim {
namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool IsCertified(const std::string& factory) { return FindController(factory).certified; }

// Controllers of departed CAVs are reused after their CAV arrived (ResetMemory): building a
// tube MPC or loading a policy per CAV would dominate a long run.
class ControllerPool {
 public:
  ControllerPool(const ExperimentConfig& config, const CosimControllerSpec& spec) : config_(config), spec_(spec) {}
  Controller* Acquire() {
    if (free_.empty()) {
      ControllerOptions options;
      options.policy_path = spec_.policy;
      all_.push_back(MakeController(spec_.factory, config_, options));
      return all_.back().get();
    }
    Controller* c = free_.back();
    free_.pop_back();
    return c;
  }
  void Release(Controller* c) { free_.push_back(c); }

 private:
  const ExperimentConfig& config_;
  CosimControllerSpec spec_;
  std::vector<std::unique_ptr<Controller>> all_;
  std::vector<Controller*> free_;
};

}  // namespace

std::vector<CosimControllerSpec> ParseCosimControllers(const ExperimentConfig& config,
                                                       const std::vector<std::string>& policies) {
  std::vector<std::string> all = config.cosim.policies;
  all.insert(all.end(), policies.begin(), policies.end());
  const auto specs =
      ParseControllerSpecs(config.cosim.controllers, all, {"cosim.controllers", "cosim.policies / --policy", false}, config);
  if (config.cosim.scenario == CosimScenario::kScriptedCutIn && config.cosim.network.main_lanes < 2)
    throw ConfigError("cosim.network.main_lanes: the scripted cut-in needs at least 2 lanes");
  if (config.cosim.scenario == CosimScenario::kRing) CheckRingConfig(config.cosim);
  for (const auto& s : specs)
    if (IsCertified(s.factory) && config.cosim.human.decel > config.mpc.leader_decel_max)
      throw ConfigError("cosim.human.decel: " + std::to_string(config.cosim.human.decel) +
                        " m/s^2 exceeds mpc.leader_decel_max " + std::to_string(config.mpc.leader_decel_max) +
                        ": the brake backup's guarantee would not cover SUMO's drivers");
  return specs;
}

CosimInputs PrepareCosimInputs(const ExperimentConfig& config, const std::string& dir) {
  CavLimits cav;
  cav.accel = config.mpc.u_max;
  cav.decel = -config.mpc.u_min;
  CosimInputs in;
  in.network = config.cosim.scenario == CosimScenario::kRing ? WriteRingNetwork(config.cosim.ring, dir)
                                                             : WriteHighwayNetwork(config.cosim.network, dir);
  in.routes = WriteDemand(config.cosim, cav, dir);
  in.log_dir = dir;
  return in;
}

CosimRunResult RunCosimulation(const ExperimentConfig& config, const CosimControllerSpec& spec,
                               const CosimInputs& inputs, int event_offset) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  const CosimConfig& c = config.cosim;
  const double tau = config.world.dynamics.tau;

  CavContext ctx;
  ctx.config = &config;
  ctx.run = spec.label;
  ctx.controller = spec.factory;
  ctx.model = CarFollowingModel(config.world.dynamics);
  ctx.energy = EnergyModel(config.world.energy);
  ctx.estimator = std::make_shared<const TimeHeadwayEstimator>(config.world.estimator, config.world.idm, tau);
  if (IsCertified(spec.factory))
    ctx.sets = std::make_shared<const TubeSets>(TubeMpc(config.mpc, config.world.dynamics).sets());
  ctx.observation_dim = ObservationDim(config.world.scenario);
  ControllerPool pool(config, spec);

  CosimRunResult result;
  result.spec = spec;
  SumoStartOptions so;
  so.network = inputs.network;
  so.routes = inputs.routes;
  so.step_length = tau;
  so.seed = c.seed;
  so.log_file = inputs.log_dir + "/sumo_" + spec.label + ".log";
  so.exact_junction_gaps = c.exact_junction_gaps;
  SumoSimulation sim(so);
  // Scenario ring: the humans' noise, the CAVs' switch-on after the warm-up, the wave measures.
  std::unique_ptr<RingTraffic> ring;
  if (c.scenario == CosimScenario::kRing) ring = std::make_unique<RingTraffic>(config, &sim);

  std::map<std::string, std::unique_ptr<CavAgent>> agents;  // ordered: deterministic iteration
  std::vector<std::string> departure_order;
  std::map<std::string, CavCase> finished;
  std::map<std::string, std::vector<CavEvent>> finished_events;
  std::map<std::string, std::vector<CavTraceRow>> finished_traces;
  std::set<std::pair<std::string, std::string>> colliding_pairs;
  const bool scripted = c.scenario == CosimScenario::kScriptedCutIn;
  bool cut_in_done = false, cutter_released = false;
  double speed_sum = 0.0;
  long vehicle_steps = 0;
  FleetEnergy fleet(ctx.energy, tau), humans(ctx.energy, tau);
  TrafficStats& tr = result.traffic;
  LeaderRecorder recorder(tau, c.record_leaders_min_s);

  auto finish = [&](const std::string& id, bool completed) {
    auto it = agents.find(id);
    if (it == agents.end()) return;
    CavAgent& a = *it->second;
    finished[id] = a.Finish(sim.Time(), completed);
    finished_events[id] = std::move(a.events());
    finished_traces[id] = a.trace();
    pool.Release(a.controller());
    agents.erase(it);
    recorder.Finish(id);
  };

  const int total_steps = static_cast<int>(std::llround(c.duration_s / tau));
  for (int k = 0; k < total_steps; ++k) {
    const auto s0 = std::chrono::steady_clock::now();
    sim.Step();
    result.sumo_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    ++tr.steps;
    const double t = sim.Time();
    for (const auto& id : sim.Departed()) {
      ++tr.inserted;
      if (sim.Type(id) == kCavType && !ring) {
        sim.TakeControl(id);
        agents[id] = std::make_unique<CavAgent>(id, &ctx, pool.Acquire(), t);
        departure_order.push_back(id);
        ++tr.cavs;
      } else if (scripted) {
        sim.DisableLaneChanges(id);  // the scripted string stays in its lanes; only the cut-in moves
      }
    }
    for (const auto& col : sim.Collisions()) {
      colliding_pairs.insert({col.collider, col.victim});
      if (auto it = agents.find(col.collider); it != agents.end()) it->second->RecordCollision(col.victim, true);
      if (auto it = agents.find(col.victim); it != agents.end()) it->second->RecordCollision(col.collider, false);
    }
    for (const auto& id : sim.Arrived()) {
      ++tr.arrived;
      finish(id, true);
    }
    tr.teleports += sim.Teleports();
    if (ring) {
      ring->PerturbHumans();
      for (const auto& id : ring->SwitchOn(t)) {
        sim.TakeControl(id);
        agents[id] = std::make_unique<CavAgent>(id, &ctx, pool.Acquire(), t);
        departure_order.push_back(id);
        ++tr.cavs;
      }
    }

    if (scripted) {
      if (cut_in_done && !cutter_released) {
        sim.CommandSpeed(kScriptedCutter, -1.0);  // SUMO drives it again
        cutter_released = true;
      }
      // One step ahead the intruder (beside the CAV) is set to its cut-in speed.
      if (!cut_in_done && t + tau + 1e-9 >= c.scripted_cut_in.time_s && agents.count(kScriptedCav))
        sim.CommandSpeed(kScriptedCutter, std::max(0.0, sim.Speed(kScriptedCav) - c.scripted_cut_in.speed_delta));
      if (!cut_in_done && t + 1e-9 >= c.scripted_cut_in.time_s) {
        if (!agents.count(kScriptedCav))
          throw std::runtime_error("scripted cut-in: the CAV is not in the network at t = " + std::to_string(t));
        const std::string lane = sim.Lane(kScriptedCav);
        const double pos = sim.LanePosition(kScriptedCav) + c.scripted_cut_in.gap_m + sim.Length(kScriptedCutter);
        if (lane.empty() || lane[0] == ':' || pos > sim.LaneLength(lane))
          throw std::runtime_error("scripted cut-in at t = " + std::to_string(t) + " s: the CAV is on '" + lane +
                                   "' with too little lane ahead; choose an earlier cosim.scripted_cut_in.time_s");
        sim.MoveTo(kScriptedCutter, lane, pos);
        cut_in_done = true;
      }
    }

    for (auto& [id, agent] : agents) {
      CavObservation o;
      o.t_s = t;
      o.v_c = sim.Speed(id);
      o.odometer = sim.Odometer(id);
      o.leader = sim.Leader(id, c.lookahead_m);
      if (!o.leader.id.empty()) {
        o.v_p = sim.Speed(o.leader.id);
        o.a_p = sim.Acceleration(o.leader.id);
      }
      o.follower = sim.Follower(id, c.lookahead_m);
      if (!o.follower.id.empty()) o.v_h = sim.Speed(o.follower.id);
      const double lane_limit = sim.LaneSpeedLimit(id);
      o.speed_limit = c.cav_speed_limit > 0.0 ? std::min(lane_limit, c.cav_speed_limit) : lane_limit;
      if (c.record_leaders) recorder.Observe(id, t, o.leader.id, o.leader.gap, o.v_c, o.v_p);
      sim.CommandSpeed(id, agent->Step(o));
      ++result.decisions;
    }

    const auto vehicles = sim.Vehicles();
    tr.max_vehicles = std::max(tr.max_vehicles, static_cast<int>(vehicles.size()));
    tr.max_cavs = std::max(tr.max_cavs, static_cast<int>(agents.size()));
    for (const auto& id : vehicles) {
      const double v = sim.Speed(id), odometer = sim.Odometer(id);
      speed_sum += v;
      fleet.Record(id, v, odometer);
      if (!agents.count(id)) humans.Record(id, v, odometer);
    }
    vehicle_steps += static_cast<long>(vehicles.size());
    if (ring) ring->Record(t);
  }
  if (ring) {
    result.ring = ring->Measures();
    result.ring_trajectory = ring->trajectory();
  }
  std::vector<std::string> still;
  for (const auto& [id, a] : agents) still.push_back(id);
  for (const auto& id : still) finish(id, false);
  result.recorded_leaders = recorder.TakeSegments();

  tr.simulated_s = tr.steps * tau;
  tr.throughput_veh_h = tr.arrived / (tr.simulated_s / 3600.0);
  tr.mean_speed = vehicle_steps > 0 ? speed_sum / static_cast<double>(vehicle_steps) : 0.0;
  tr.collisions = static_cast<int>(colliding_pairs.size());
  tr.fleet = fleet.Total();
  tr.humans = humans.Total();

  int event_index = event_offset;
  for (const auto& id : departure_order) {
    result.cases.push_back(finished[id]);
    const auto& trace = finished_traces[id];
    for (auto& e : finished_events[id]) {
      if (e.kind == "cut_in" || c.trace_all_events) {
        for (const auto& r : trace) {
          if (r.t_s < e.t_s - c.trace_before_s || r.t_s > e.t_s + c.trace_after_s) continue;
          result.traces.push_back({spec.label, id, event_index, r.t_s - e.t_s, r});
        }
      }
      ++event_index;
      result.events.push_back(std::move(e));
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.cpu_s = CpuSeconds() - cpu0;
  return result;
}

}  // namespace ecodrive::cosim
