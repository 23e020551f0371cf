// Real SUMO (libsumo, headless): the scripted cut-in in front of a certified CAV, the exact
// double integrator, determinism for a seed, the safety counts of a certified controller in
// traffic, and the recorded leaders. Each run is a few hundred steps.
#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include "lib/core/csv_line.h"
#include "lib/cosim/cosim_outputs.h"
#include "lib/cosim/cosim_run.h"
#include "lib/cosim/leader_recording.h"
#include "lib/cosim/scenario_files.h"
#include "lib/cosim/sumo_simulation.h"
#include "lib/run/atomic_file.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive::cosim {
namespace {

const std::string kConfigs = std::string(ECODRIVE_SOURCE_DIR) + "/configs/";

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "cosim_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CosimRunResult RunOne(const ExperimentConfig& config, const std::string& label, const std::string& dir) {
  const CosimInputs inputs = PrepareCosimInputs(config, dir);
  for (const auto& spec : ParseCosimControllers(config, {}))
    if (spec.label == label) return RunCosimulation(config, spec, inputs);
  ADD_FAILURE() << "no controller " << label;
  return {};
}

TEST(Cosim, ScriptedCutInInFrontOfACertifiedCav) {
  const ExperimentConfig config = LoadExperimentConfig(kConfigs + "sumo_cut_in.yaml");
  const CosimScriptedCutInConfig& s = config.cosim.scripted_cut_in;
  const CosimRunResult r = RunOne(config, "rmpc", FreshDir("cut_in"));
  ASSERT_EQ(r.cases.size(), 1u);
  const CavCase& c = r.cases[0];
  // Exactly one cut-in, by the scripted intruder, at the scripted time and gap (bumper to
  // bumper: SUMO's minGap added back; without it the gap would read 6 − 2.5).
  int cut_ins = 0;
  const CavEvent* cut = nullptr;
  for (const auto& e : r.events)
    if (e.kind == "cut_in") {
      ++cut_ins;
      cut = &e;
    }
  ASSERT_EQ(cut_ins, 1);
  EXPECT_EQ(c.cut_ins, 1);
  EXPECT_EQ(cut->new_id, kScriptedCutter);
  EXPECT_EQ(cut->old_id, "lead");
  EXPECT_NEAR(cut->t_s, s.time_s, 1e-9);
  EXPECT_NEAR(cut->new_gap, s.gap_m, 1e-6);
  // The intruder was set to v_c − speed_delta one step earlier; the CAV's speed moved since by
  // at most τ max|u|.
  EXPECT_NEAR(cut->v_new, cut->v_c - s.speed_delta, config.world.dynamics.tau * config.mpc.u_max);
  // x1 = s_pc − h v_c − d0 computed here from the event's own gap and speed.
  const auto& dyn = config.world.dynamics;
  EXPECT_NEAR(cut->x1, s.gap_m - dyn.headway * cut->v_c - dyn.standstill_distance, 1e-9);
  // x1 < x1_min: no input in U certifies the state; the brake backup is applied and labelled.
  EXPECT_FALSE(cut->in_X);
  EXPECT_EQ(cut->status, "backup_brake");
  EXPECT_DOUBLE_EQ(cut->u, config.mpc.u_min);
  EXPECT_EQ(cut->reset, "plan+warm_start");
  EXPECT_GE(c.tally.fallbacks_backup_brake, 1);
  EXPECT_EQ(c.cut_ins_backup, 1);
  // Braking at u_min saved it: no collision in SUMO and a positive gap throughout.
  EXPECT_EQ(c.collisions, 0);
  EXPECT_EQ(c.collisions_hit, 0);
  EXPECT_EQ(r.traffic.collisions, 0);
  EXPECT_GT(c.min_gap, 0.0);
  EXPECT_EQ(cut->collisions_after, 0);
  // The trace around the cut-in is recorded, starting trace_before_s earlier.
  ASSERT_FALSE(r.traces.empty());
  EXPECT_NEAR(r.traces.front().t_rel, -config.cosim.trace_before_s, 1e-9);
  // SUMO's ballistic update realised exactly the commanded accelerations.
  EXPECT_LT(c.max_accel_error, 1e-9);
  EXPECT_EQ(c.tally.input_violations, 0);
}

TEST(Cosim, UncertifiedIdmMeetsTheSameCutIn) {
  // The same cut-in without certification: reported too, and IDM's braking leaves U.
  const ExperimentConfig config = LoadExperimentConfig(kConfigs + "sumo_cut_in.yaml");
  const CosimRunResult r = RunOne(config, "idm", FreshDir("cut_in_idm"));
  ASSERT_EQ(r.cases.size(), 1u);
  EXPECT_EQ(r.cases[0].cut_ins, 1);
  EXPECT_EQ(r.cases[0].tally.fallbacks_backup_brake, 0);
  EXPECT_GT(r.cases[0].tally.input_violations, 0);
}

ExperimentConfig ShortTraffic() {
  return LoadExperimentConfig(kConfigs + "sumo_quick.yaml",
                              {"cosim.duration_s=150", "cosim.controllers=[rmpc]"});
}

TEST(Cosim, SameSeedGivesByteIdenticalCases) {
  const ExperimentConfig config = ShortTraffic();
  const std::string a = FreshDir("det_a"), b = FreshDir("det_b");
  WriteCosimOutputs({RunOne(config, "rmpc", a)}, config, a);
  WriteCosimOutputs({RunOne(config, "rmpc", b)}, config, b);
  for (const char* f : {"cases.csv", "events.csv", "cut_in_traces.csv", "traffic.csv", "summary.md"})
    EXPECT_EQ(ReadFileBytes(a + "/" + f), ReadFileBytes(b + "/" + f)) << f;
  // Another seed is another traffic.
  ExperimentConfig other = config;
  other.cosim.seed = 2;
  const std::string d = FreshDir("det_c");
  WriteCosimOutputs({RunOne(other, "rmpc", d)}, other, d);
  EXPECT_NE(ReadFileBytes(a + "/cases.csv"), ReadFileBytes(d + "/cases.csv"));
}

TEST(Cosim, CertifiedControllerSafetyCountsInTraffic) {
  const ExperimentConfig config = ShortTraffic();
  const CosimRunResult r = RunOne(config, "rmpc", FreshDir("safety"));
  ASSERT_GE(r.cases.size(), 5u);  // 2000 veh/h × 20 % over 150 s
  EXPECT_GT(r.traffic.inserted, 30);
  for (const auto& c : r.cases) {
    EXPECT_EQ(c.collisions, 0) << c.cav;
    EXPECT_EQ(c.tally.violations_certified_in_W, 0) << c.cav;  // the tube guarantee where its assumption held
    EXPECT_EQ(c.tally.input_violations, 0) << c.cav;
    EXPECT_LT(c.max_accel_error, 1e-9) << c.cav;
    if (!std::isnan(c.min_gap)) {
      EXPECT_GT(c.min_gap, 0.0) << c.cav;  // NaN: it never met a leader
    }
    EXPECT_GT(c.steps, 0) << c.cav;
  }
  for (const auto& e : r.events) EXPECT_FALSE(e.status.empty()) << e.cav << " " << e.kind << " at " << e.t_s;
}

// Fleet energy: every vehicle through the EV model. The CAVs' part, accounted vehicle by
// vehicle by FleetEnergy from SUMO's speeds and odometers, equals what each CAV's agent
// accounted from its own applied inputs: fleet = humans + Σ CAV cases.
TEST(Cosim, FleetEnergyIsTheHumansPlusEachCavsOwnAccount) {
  const ExperimentConfig config =
      LoadExperimentConfig(kConfigs + "sumo_quick.yaml", {"cosim.duration_s=150", "cosim.controllers=[idm]"});
  const CosimRunResult r = RunOne(config, "idm", FreshDir("fleet"));
  ASSERT_GE(r.cases.size(), 5u);
  double cav_J = 0.0, cav_m = 0.0;
  for (const auto& c : r.cases) {
    cav_J += c.cav_energy_J;
    cav_m += c.distance_m;
  }
  const EnergyAccount& fleet = r.traffic.fleet;
  const EnergyAccount& humans = r.traffic.humans;
  EXPECT_GT(humans.distance_m, cav_m);  // 20 % CAVs: the humans drive most of it
  EXPECT_NEAR(fleet.distance_m, humans.distance_m + cav_m, 1e-6 * fleet.distance_m);
  EXPECT_NEAR(fleet.energy_J, humans.energy_J + cav_J, 1e-6 * std::abs(fleet.energy_J));
  EXPECT_NEAR(fleet.KjPerKm(), fleet.energy_J / fleet.distance_m, 1e-12);
}

// The free road's phantom leader (cosim.free_road_leader): at the certifier's equilibrium gap
// d0 + h max(v_c, v_limit) by default, at the look-ahead when asked. Low demand, so that CAVs
// often see no leader; every traced step without a leader is checked.
TEST(Cosim, FreeRoadPhantomLeaderSitsWhereConfigured) {
  for (const char* where : {"equilibrium", "lookahead"}) {
    const ExperimentConfig config = LoadExperimentConfig(
        kConfigs + "sumo_quick.yaml", {"cosim.duration_s=150", "cosim.controllers=[idm]", "cosim.main_flow=400",
                                       "cosim.trace_all_events=true", std::string("cosim.free_road_leader=") + where});
    const CosimRunResult r = RunOne(config, "idm", FreshDir(std::string("free_road_") + where));
    const auto& dyn = config.world.dynamics;
    int free_steps = 0;
    for (const auto& t : r.traces) {
      if (!t.row.leader.empty()) continue;
      ++free_steps;
      if (std::string(where) == "lookahead") {
        EXPECT_DOUBLE_EQ(t.row.gap, config.cosim.lookahead_m) << t.cav << " at " << t.row.t_s;
      } else {
        // At least the CAV's own equilibrium gap (x1 = h (max(v_c, v_lim) − v_c) ≥ 0), and far
        // inside the look-ahead: d0 + h v_lim is under 25 m at any highway speed limit.
        EXPECT_GE(t.row.gap, dyn.standstill_distance + dyn.headway * t.row.v_c - 1e-9) << t.cav << " at " << t.row.t_s;
        EXPECT_LT(t.row.gap, 25.0) << t.cav << " at " << t.row.t_s;
      }
    }
    EXPECT_GT(free_steps, 0) << where;
  }
}

// cosim.cav_speed_limit: a CAV's speed limit is min(lane, cap), reported as its limit; a
// certified CAV (the certifier's speed-limit row) is above the cap only while it brakes down
// from an insertion speed up to the lane's 30 m/s, at most (30 − 20)/|u_min| + τ.
TEST(Cosim, CavSpeedLimitCapsTheLanesLimit) {
  const ExperimentConfig config = LoadExperimentConfig(
      kConfigs + "sumo_quick.yaml", {"cosim.duration_s=150", "cosim.controllers=[rmpc]", "cosim.cav_speed_limit=20"});
  const CosimRunResult r = RunOne(config, "rmpc", FreshDir("cav_speed_limit"));
  ASSERT_GE(r.cases.size(), 5u);
  for (const auto& c : r.cases) {
    EXPECT_DOUBLE_EQ(c.speed_limit, 20.0) << c.cav;  // the lanes allow more (sumo_quick: 30 m/s)
    EXPECT_LE(c.time_above_speed_limit_s, (30.0 - 20.0) / -config.mpc.u_min + config.world.dynamics.tau) << c.cav;
    EXPECT_LE(c.max_speed, 30.0 + 1e-9) << c.cav;
  }
}

// mpc.brake_savable in SUMO's traffic: behind the same leader a certified CAV never goes
// from a brake-savable state to one that is not (the agent checks it on SUMO's own gaps and
// speeds, independently of the certifier), and collides only after a cut-in that left a state
// braking could not save. Without the row the same traffic loses savable states.
TEST(Cosim, TheBrakeSavableRowKeepsCertifiedCavsSavableInTraffic) {
  auto totals = [](const CosimRunResult& r) {
    int lost = 0, collisions = 0, unsavable_cut_ins = 0;
    for (const auto& c : r.cases) {
      lost += c.savable_lost;
      if (c.cut_ins_unsavable == 0) collisions += c.collisions;
      unsavable_cut_ins += c.cut_ins_unsavable;
    }
    return std::array<int, 3>{lost, collisions, unsavable_cut_ins};
  };
  ExperimentConfig config = ShortTraffic();
  config.mpc.brake_savable = true;
  const CosimRunResult with_row = RunOne(config, "rmpc", FreshDir("savable_on"));
  ASSERT_GE(with_row.cases.size(), 5u);
  const auto on = totals(with_row);
  EXPECT_EQ(on[0], 0);
  EXPECT_EQ(on[1], 0);
  for (const auto& c : with_row.cases) EXPECT_EQ(c.tally.input_violations, 0) << c.cav;
  config.mpc.brake_savable = false;
  const auto off = totals(RunOne(config, "rmpc", FreshDir("savable_off")));
  EXPECT_GT(off[0], 0);
}

struct TraceStep {
  std::string leader;
  double v_p = 0.0;
};

// cosim.record_leaders: the recorded file loads as a leader pool, and its segments are exactly
// the stretches of one leader found independently in the run's own per-step output
// (cut_in_traces.csv with every event traced over the whole run).
TEST(Cosim, RecordedLeadersAreTheRunsOwnLeaderStretches) {
  const double min_s = 20.0;
  const ExperimentConfig config = LoadExperimentConfig(
      kConfigs + "sumo_quick.yaml",
      {"cosim.duration_s=150", "cosim.controllers=[idm]", "cosim.record_leaders=true",
       "cosim.record_leaders_min_s=" + std::to_string(min_s), "cosim.trace_all_events=true",
       "cosim.trace_before_s=1000", "cosim.trace_after_s=1000"});
  const double tau = config.world.dynamics.tau;
  const std::string dir = FreshDir("record_leaders");
  const CosimRunResult run = RunOne(config, "idm", dir);
  WriteCosimOutputs({run}, config, dir);
  const std::string file = dir + "/recorded_leaders_idm.csv";
  ASSERT_TRUE(std::filesystem::exists(file));

  // Every step of every CAV with an event, from the traces (one copy per event: deduplicated).
  std::map<std::string, std::map<double, TraceStep>> steps;
  std::ifstream traces(dir + "/cut_in_traces.csv");
  std::string line;
  std::getline(traces, line);
  ASSERT_EQ(line.rfind("event,run,cav,t_rel_s,t_s,leader,gap_m,v_c_m_s,v_p_m_s", 0), 0u) << line;
  while (std::getline(traces, line)) {
    const auto f = SplitCsvLine(line);
    ASSERT_GE(f.size(), 9u) << line;
    steps[f[2]][std::stod(f[4])] = {f[5], std::stod(f[8])};
  }
  ASSERT_FALSE(steps.empty());
  // Their stretches of one real leader lasting at least min_s.
  std::map<std::string, std::vector<std::pair<std::string, std::vector<double>>>> expected;
  for (const auto& [cav, by_t] : steps) {
    std::string leader;
    std::vector<double> t, v;
    auto close = [&] {
      if (!leader.empty() && t.size() >= 2 && t.back() - t.front() >= min_s - 1e-9) expected[cav].push_back({leader, v});
      t.clear();
      v.clear();
    };
    for (const auto& [ts, s] : by_t) {
      if (s.leader != leader || (!t.empty() && ts - t.back() > 1.5 * tau)) close();
      leader = s.leader;
      t.push_back(ts);
      v.push_back(s.v_p);
    }
    close();
  }

  // The file as the world reads it (its segment i is run.recorded_leaders[i]).
  const auto profiles = LoadRecordedLeaders(file, tau);
  ASSERT_EQ(profiles.size(), run.recorded_leaders.size());
  ASSERT_GE(profiles.size(), 2u) << "too few segments of " << min_s << " s to test";
  std::map<std::string, std::vector<std::size_t>> recorded_of;
  for (std::size_t i = 0; i < run.recorded_leaders.size(); ++i) recorded_of[run.recorded_leaders[i].cav].push_back(i);
  int compared = 0;
  for (const auto& [cav, _] : steps) {
    const auto& exp = expected[cav];
    const auto& got = recorded_of[cav];
    ASSERT_EQ(got.size(), exp.size()) << cav;
    for (std::size_t j = 0; j < exp.size(); ++j) {
      const RecordedSegment& seg = run.recorded_leaders[got[j]];
      EXPECT_EQ(seg.leader, exp[j].first) << cav;
      const LeaderProfile& p = profiles[got[j]];
      ASSERT_EQ(p.speed.size(), exp[j].second.size()) << cav;
      for (std::size_t k = 0; k < p.speed.size(); ++k) EXPECT_NEAR(p.speed[k], exp[j].second[k], 1e-9) << cav << " " << k;
      ++compared;
    }
  }
  EXPECT_GE(compared, 1);
  for (const auto& seg : run.recorded_leaders) EXPECT_GE(seg.duration_s(), min_s - 1e-9) << seg.cav;

  LeaderConfig pool;
  pool.source = LeaderSource::kPool;
  pool.pool_files = {file};
  pool.window_length = min_s;
  EXPECT_GE(LoadLeaderPool(pool, "/nonexistent", tau, 1).size(), static_cast<int>(profiles.size()));
}

TEST(Cosim, OneLibsumoSimulationAtATime) {
  const ExperimentConfig config = LoadExperimentConfig(kConfigs + "sumo_cut_in.yaml");
  const CosimInputs in = PrepareCosimInputs(config, FreshDir("one"));
  SumoStartOptions o;
  o.network = in.network;
  o.routes = in.routes;
  {
    SumoSimulation first(o);
    EXPECT_THROW(SumoSimulation second(o), std::runtime_error);
  }
  SumoSimulation again(o);  // after a close, libsumo starts again
  again.Step();
  EXPECT_NEAR(again.Time(), o.step_length, 1e-12);
}

// A leader crossing a junction (its front on the junction's internal lane, the ego still on
// the lane before it): libsumo's getLeader clamps that distance at 0, so a bumper gap below
// minGap reads as minGap (2.5 m) while the ego closes in. The reference gap is the two
// vehicles' lane positions while both are on one lane, then each one's odometer (distance
// driven), independent of any leader query. Returns, per step with the leader on the internal
// lane, the ego not, and the true gap below minGap: {Leader().gap, true gap}.
std::vector<std::pair<double, double>> LeaderGapsAcrossAJunction(bool exact_junction_gaps, double min_gap) {
  const ExperimentConfig config = LoadExperimentConfig(kConfigs + "sumo_quick.yaml");
  const std::string dir = FreshDir("junction_gap");
  SumoStartOptions o;
  o.network = WriteHighwayNetwork(config.cosim.network, dir);
  o.routes = dir + "/two.rou.xml";
  o.exact_junction_gaps = exact_junction_gaps;
  const double length = 5.0;
  {
    std::ofstream r(o.routes);
    r << "<routes>\n  <vType id=\"t\" length=\"" << length << "\" minGap=\"" << min_gap
      << "\" accel=\"3\" decel=\"3\" sigma=\"0\"/>\n  <route id=\"m\" edges=\"" << kEdgeMerge << " " << kEdgeOut
      << "\"/>\n  <vehicle id=\"lead\" type=\"t\" route=\"m\" depart=\"0\" departLane=\"1\" departPos=\"20\" departSpeed=\"0\"/>"
         "\n  <vehicle id=\"ego\" type=\"t\" route=\"m\" depart=\"0\" departLane=\"1\" departPos=\"10\" departSpeed=\"0\"/>"
         "\n</routes>\n";
  }
  SumoSimulation sim(o);
  sim.Step();
  EXPECT_EQ(sim.Vehicles().size(), 2u);
  const std::string lane = std::string(kEdgeMerge) + "_1";
  const double end = sim.LaneLength(lane), gap0 = 2.9;  // the leader's front 0.5 m before the junction
  sim.TakeControl("lead");
  sim.TakeControl("ego");
  sim.MoveTo("lead", lane, end - 0.5);
  sim.MoveTo("ego", lane, end - 0.5 - length - gap0);
  EXPECT_NEAR(sim.LanePosition("lead") - length - sim.LanePosition("ego"), gap0, 1e-9);
  const double odo_lead0 = sim.Odometer("lead"), odo_ego0 = sim.Odometer("ego");
  std::vector<std::pair<double, double>> clamped_case;
  for (int k = 0; k < 11; ++k) {  // closing at 0.4 m/s, the ego reaches the junction after ~12 steps, gap > 0
    sim.CommandSpeed("lead", 1.0);
    sim.CommandSpeed("ego", 1.4);
    sim.Step();
    const double gap = gap0 + (sim.Odometer("lead") - odo_lead0) - (sim.Odometer("ego") - odo_ego0);
    const Neighbour leader = sim.Leader("ego", 150.0);
    EXPECT_EQ(leader.id, "lead") << "step " << k;
    if (sim.Lane("lead")[0] == ':' && sim.Lane("ego") == lane && gap < min_gap)
      clamped_case.push_back({leader.gap, gap});
    else  // elsewhere libsumo's own distance is the true one
      EXPECT_NEAR(leader.gap, gap, 1e-6) << "step " << k << ": lead on " << sim.Lane("lead") << ", ego on " << sim.Lane("ego");
  }
  return clamped_case;
}

TEST(Cosim, ExactJunctionGapsMeasureALeaderOnTheJunctionAlongTheLanes) {
  const double min_gap = 2.5;
  const auto exact = LeaderGapsAcrossAJunction(true, min_gap);
  EXPECT_GE(exact.size(), 5u);
  for (const auto& [reported, truth] : exact) EXPECT_NEAR(reported, truth, 1e-6);
  // Off (the default, as every run before): libsumo's clamped distance, the gap reads as minGap.
  const auto clamped = LeaderGapsAcrossAJunction(false, min_gap);
  EXPECT_EQ(clamped.size(), exact.size());
  for (const auto& [reported, truth] : clamped) EXPECT_NEAR(reported, min_gap, 1e-9) << "true gap " << truth;
}

TEST(Cosim, BadControllersAreConfigErrors) {
  ExperimentConfig config = LoadExperimentConfig(kConfigs + "sumo_cut_in.yaml");
  config.cosim.controllers = {"rmpc_rl"};
  EXPECT_THROW(ParseCosimControllers(config, {}), ConfigError);  // no policy
  config.cosim.controllers = {"a:nope"};
  EXPECT_THROW(ParseCosimControllers(config, {}), ConfigError);
  config.cosim.controllers = {"rmpc", "rmpc"};
  EXPECT_THROW(ParseCosimControllers(config, {}), ConfigError);
  config.cosim.controllers = {"rmpc"};
  config.cosim.human.decel = config.mpc.leader_decel_max + 1.0;  // beyond the backup's bound
  EXPECT_THROW(ParseCosimControllers(config, {}), ConfigError);
}

}  // namespace
}  // namespace ecodrive::cosim
