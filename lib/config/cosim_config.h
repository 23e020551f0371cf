#pragma once
/// @file Config of `ecodrive cosim`: ecodrive CAVs driven among SUMO's own traffic (issue 12).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"
#include "lib/config/controller_names.h"

namespace ecodrive {

/// cosim.human.car_follow_model: SUMO's carFollowModel of the humans (YAML words in ChoiceWords).
enum class CarFollowModel { kKrauss, kIdm, kEidm };
constexpr std::array<ChoiceWord<CarFollowModel>, 3> ChoiceWords(CarFollowModel) {
  return {{{CarFollowModel::kKrauss, "Krauss"}, {CarFollowModel::kIdm, "IDM"}, {CarFollowModel::kEidm, "EIDM"}}};
}

/// cosim.scenario: which road and traffic SUMO runs (YAML words in ChoiceWords).
enum class CosimScenario { kTraffic, kScriptedCutIn, kRing };
constexpr std::array<ChoiceWord<CosimScenario>, 3> ChoiceWords(CosimScenario) {
  return {{{CosimScenario::kTraffic, "traffic"},
           {CosimScenario::kScriptedCutIn, "scripted_cut_in"},
           {CosimScenario::kRing, "ring"}}};
}

/// cosim.predictor: the leader's acceleration over the horizon in SUMO (YAML words in ChoiceWords).
enum class CosimPredictor { kConstantSpeed, kConstantAccel };
constexpr std::array<ChoiceWord<CosimPredictor>, 2> ChoiceWords(CosimPredictor) {
  return {{{CosimPredictor::kConstantSpeed, "constant_speed"}, {CosimPredictor::kConstantAccel, "constant_accel"}}};
}

/// cosim.free_road_leader: the virtual leader of a CAV with none in sight (YAML words in ChoiceWords).
enum class FreeRoadLeader { kEquilibrium, kLookahead };
constexpr std::array<ChoiceWord<FreeRoadLeader>, 2> ChoiceWords(FreeRoadLeader) {
  return {{{FreeRoadLeader::kEquilibrium, "equilibrium"}, {FreeRoadLeader::kLookahead, "lookahead"}}};
}

/// The highway stretch the project generates (plain nodes/edges → netconvert): `main_lanes`
/// lanes in, an on-ramp joining an acceleration lane of `merge_length` that ends (a lane
/// drop), then `main_lanes` lanes out. Ramp vehicles must merge: the cut-ins.
struct CosimNetworkConfig {
  int main_lanes = 2;
  double main_length = 1000.0;   ///< m before the merge
  double ramp_length = 300.0;    ///< m
  double merge_length = 300.0;   ///< m of the acceleration lane (main_lanes + 1 lanes)
  double out_length = 1200.0;    ///< m after the lane drop
  double speed_limit = 30.0;     ///< m/s on the main road
  double ramp_speed_limit = 25.0;

  template <class V>
  void Visit(V& v) {
    v.Field("main_lanes", main_lanes, Between(1, 5));
    v.Field("main_length", main_length, AtLeast(100.0));
    v.Field("ramp_length", ramp_length, AtLeast(50.0));
    v.Field("merge_length", merge_length, AtLeast(50.0));
    v.Field("out_length", out_length, AtLeast(100.0));
    v.Field("speed_limit", speed_limit, Between(5.0, 60.0));
    v.Field("ramp_speed_limit", ramp_speed_limit, Between(5.0, 60.0));
  }
};

/// SUMO's human drivers (one vType). decel is also their emergency deceleration, so a
/// human leader never brakes harder than `decel`: the brake backup's guarantee needs
/// decel <= mpc.leader_decel_max (checked when the run starts).
struct CosimHumanConfig {
  CarFollowModel car_follow_model = CarFollowModel::kKrauss;  ///< SUMO carFollowModel
  double accel = 2.6;      ///< m/s²
  double decel = 4.5;      ///< m/s² (= emergencyDecel)
  double sigma = 0.5;      ///< driver imperfection (Krauss dawdling)
  double tau = 1.0;        ///< SUMO's desired time headway, s
  double min_gap = 2.5;    ///< m
  double length = 5.0;     ///< m
  double speed_factor = 1.0;
  double speed_dev = 0.1;  ///< spread of the desired speed (SUMO speedDev)
  double lc_assertive = 1.0;  ///< SUMO lcAssertive (> 1: smaller gaps accepted when cutting in)

  template <class V>
  void Visit(V& v) {
    v.Choice("car_follow_model", car_follow_model);
    v.Field("accel", accel, Positive());
    v.Field("decel", decel, Positive());
    v.Field("sigma", sigma, Between(0.0, 1.0));
    v.Field("tau", tau, Positive());
    v.Field("min_gap", min_gap, NonNegative());
    v.Field("length", length, Positive());
    v.Field("speed_factor", speed_factor, Positive());
    v.Field("speed_dev", speed_dev, Between(0.0, 1.0));
    v.Field("lc_assertive", lc_assertive, Positive());
  }
};

/// The scripted cut-in (scenario `scripted_cut_in`): a leader, the CAV and a follower in one
/// lane, an intruder beside the CAV that is moved into the CAV's lane at `time_s`, `gap_m`
/// bumper to bumper ahead of the CAV, `speed_delta` slower than the CAV.
struct CosimScriptedCutInConfig {
  double time_s = 20.0;
  double gap_m = 8.0;
  double speed_delta = 2.0;  ///< m/s
  double speed = 20.0;       ///< every vehicle's departure speed, m/s
  double leader_gap_m = 40.0;  ///< initial leader gap, m
  double follower_gap_m = 25.0;

  template <class V>
  void Visit(V& v) {
    v.Field("time_s", time_s, Positive());
    v.Field("gap_m", gap_m, Positive());
    v.Field("speed_delta", speed_delta, Any());
    v.Field("speed", speed, Between(0.0, 40.0));
    v.Field("leader_gap_m", leader_gap_m, Positive());
    v.Field("follower_gap_m", follower_gap_m, Positive());
  }
};

/// The ring road (scenario `ring`, Sugiyama et al. 2008; Stern et al. 2018): one lane closed
/// on itself, `vehicles` vehicles evenly spaced at rest, `cavs` of them CAVs (spread evenly).
/// Every vehicle drives as a SUMO human (cosim.human, e.g. IDM) with Gaussian acceleration
/// noise until `warmup_s`, when the waves have formed; then the CAVs switch to the
/// controller. The wave measures use the steps from warmup_s + measure_after_s to the end.
struct CosimRingConfig {
  double length_m = 230.0;       ///< L, m (the ring's circumference)
  int vehicles = 22;             ///< N, CAVs included
  int cavs = 1;
  double speed_limit = 30.0;     ///< of the lane (the humans' desired speed), m/s
  /// σ of the humans' acceleration noise, m/s²: after each SUMO step a human's acceleration
  /// becomes a_SUMO + σ ξ, ξ ~ N(0, 1), clipped to [−decel, accel] of cosim.human.
  double accel_noise = 0.3;
  double warmup_s = 300.0;       ///< the CAVs drive as humans until then, s
  double measure_after_s = 60.0; ///< the measures start this long after the switch-on, s
  /// A braking event: a vehicle's deceleration goes beyond this, m/s² (counted at onset).
  double braking_decel = 1.0;
  /// Period of the rows of ring_trajectories.csv (the time-space diagram), s.
  double trajectory_period_s = 1.0;

  template <class V>
  void Visit(V& v) {
    v.Field("length_m", length_m, Between(20.0, 100000.0));
    v.Field("vehicles", vehicles, Between(2, 10000));
    v.Field("cavs", cavs, Between(0, 10000));
    v.Check(cavs <= vehicles, "cavs", "at most `vehicles` CAVs");
    v.Field("speed_limit", speed_limit, Between(1.0, 60.0));
    v.Field("accel_noise", accel_noise, NonNegative());
    v.Field("warmup_s", warmup_s, NonNegative());
    v.Field("measure_after_s", measure_after_s, NonNegative());
    v.Field("braking_decel", braking_decel, Positive());
    v.Field("trajectory_period_s", trajectory_period_s, Positive());
  }
};

struct CosimConfig {
  /// `traffic`: flows on the generated highway; `scripted_cut_in`: CosimScriptedCutInConfig;
  /// `ring`: CosimRingConfig.
  CosimScenario scenario = CosimScenario::kTraffic;
  /// Controllers of the CAVs, one SUMO run each, "LABEL" or "LABEL:FACTORY" (as eval.controllers).
  std::vector<std::string> controllers = {controller_names::kIdm, controller_names::kRmpc};
  std::vector<std::string> policies;  ///< "LABEL=path/policy.pt" (`--policy` adds to these)
  double duration_s = 600.0;          ///< simulated time, s
  std::int64_t seed = 1;              ///< SUMO's --seed (flows, departures, dawdling)
  CosimNetworkConfig network;
  double main_flow = 1800.0;          ///< veh/h entering the main road (CAVs included)
  double ramp_flow = 400.0;           ///< veh/h of (human) ramp traffic
  double cav_penetration = 0.1;       ///< share of the main flow that is a CAV
  CosimHumanConfig human;
  double cav_length = 5.0;            ///< m
  /// ā_p over the horizon without preview: "constant_speed" (0) or "constant_accel" (the
  /// leader's last realised acceleration, held).
  CosimPredictor predictor = CosimPredictor::kConstantSpeed;
  /// Leaders farther than this count as none (free road: a phantom leader driving at the
  /// speed limit, see free_road_leader); also the follower look-back, m.
  double lookahead_m = 150.0;
  /// Where the free road's phantom leader is: "equilibrium", at the certifier's equilibrium
  /// gap d0 + h max(v_c, v_limit), so that the MPC settles at the speed limit; "lookahead", at
  /// lookahead_m, what the sensor can say (nothing within its range). A policy trained to keep a
  /// human's time gap (configs/traffic_rmpc_rl.yaml: 3 m + 1.2 s v_c) reads the equilibrium gap
  /// of 0.5 s as too close and slows the free road to the speed where that gap is its own.
  FreeRoadLeader free_road_leader = FreeRoadLeader::kEquilibrium;
  /// The CAVs' own top speed, m/s: a CAV takes min(its lane's limit, this) as its speed limit
  /// (the certifier's speed-limit row, the free-road phantom, cases.csv). 0: the lane's limit.
  /// The idm CAV slot cruises at world.idm.desired_speed (25 m/s) below the 30 m/s lane limit;
  /// comparing a CAV at 30 with it compares speeds, not drivers.
  double cav_speed_limit = 0.0;
  /// A new leader closer than the old one's gap (or lookahead_m) minus this is a cut-in; a
  /// new leader (or none) farther than the old gap plus this is a cut-out, m.
  double event_margin_m = 1.0;
  /// A leader on a junction-internal lane closer than the CAV's minGap: libsumo's getLeader
  /// clamps its distance at 0, so the CAV reads a gap of minGap (2.5 m) while it closes in
  /// (results/traffic/collisions/README.md). true: that gap is measured
  /// along the lanes instead. false (default, the behaviour of every run before): libsumo's.
  bool exact_junction_gaps = false;
  /// Seconds before / after each cut-in written to cut_in_traces.csv.
  double trace_before_s = 5.0;
  double trace_after_s = 20.0;
  /// Also trace the windows around cut-outs and follower changes (cut_in_traces.csv).
  bool trace_all_events = false;
  /// Write recorded_leaders_LABEL.csv per run: each CAV's leader speeds over every stretch
  /// of at least record_leaders_min_s behind the same leader (a pool file, world.leader).
  bool record_leaders = false;
  double record_leaders_min_s = 60.0;
  CosimScriptedCutInConfig scripted_cut_in;
  CosimRingConfig ring;

  template <class V>
  void Visit(V& v) {
    v.Choice("scenario", scenario);
    v.Field("controllers", controllers);
    v.Field("policies", policies);
    v.Field("duration_s", duration_s, Positive());
    v.Field("seed", seed, NonNegative());
    v.Field("network", network);
    v.Field("main_flow", main_flow, Between(0.0, 10000.0));
    v.Field("ramp_flow", ramp_flow, Between(0.0, 5000.0));
    v.Field("cav_penetration", cav_penetration, Between(0.0, 1.0));
    v.Field("human", human);
    v.Field("cav_length", cav_length, Positive());
    v.Choice("predictor", predictor);
    v.Field("lookahead_m", lookahead_m, Between(10.0, 1000.0));
    v.Choice("free_road_leader", free_road_leader);
    v.Field("cav_speed_limit", cav_speed_limit, NonNegative());
    v.Field("event_margin_m", event_margin_m, NonNegative());
    v.Field("exact_junction_gaps", exact_junction_gaps);
    v.Field("trace_before_s", trace_before_s, NonNegative());
    v.Field("trace_after_s", trace_after_s, NonNegative());
    v.Field("trace_all_events", trace_all_events);
    v.Field("record_leaders", record_leaders);
    v.Field("record_leaders_min_s", record_leaders_min_s, Positive());
    v.Field("scripted_cut_in", scripted_cut_in);
    v.Field("ring", ring);
    v.Check(!controllers.empty(), "controllers", "at least one controller");
  }
};

}  // namespace ecodrive
