#pragma once
/// @file Config of `ecodrive evaluate`: which cases (protocol), which controllers, what is
/// recorded (issue 5, SPEC §10).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"
#include "lib/config/controller_names.h"
#include "lib/config/world_config.h"

namespace ecodrive {

/// eval.protocol: which cases an evaluation runs (YAML words in ChoiceWords).
enum class EvalProtocol { kPaper, kPerEvent, kLeaders };
constexpr std::array<ChoiceWord<EvalProtocol>, 3> ChoiceWords(EvalProtocol) {
  return {
      {{EvalProtocol::kPaper, "paper"}, {EvalProtocol::kPerEvent, "per_event"}, {EvalProtocol::kLeaders, "leaders"}}};
}

/// eval.start: where the CAV starts (YAML words in ChoiceWords).
enum class EvalStart { kGapPc, kRecordedFollower };
constexpr std::array<ChoiceWord<EvalStart>, 2> ChoiceWords(EvalStart) {
  return {{{EvalStart::kGapPc, "gap_pc"}, {EvalStart::kRecordedFollower, "recorded_follower"}}};
}

/// How the evaluation cases are built.
///
/// - `paper`: one fixed leader profile (`leader`, optionally stitched from several
///   recordings) and one case per calibrated driver: the IDM T fitted to every
///   leader/follower pair of `calibration_file`, keeping T ∈ [time_headway_min,
///   time_headway_max] (the paper's 1626 "driving preferences", SPEC §10).
/// - `per_event`: each pair of `calibration_file` with its own recorded leader and its
///   own calibrated T (the leader behaviour varies too).
/// - `leaders`: every profile of every file in `leader_files` (drive cycles, NGSIM
///   platoon leaders, NGSIM events) × every T in `leader_time_headways`.
struct EvalConfig {
  static LeaderConfig DefaultPaperLeader() {
    LeaderConfig c;
    c.source = LeaderSource::kNgsimEvents;
    c.ids = {156, 370, 66, 293};
    c.window_start = 0.0;
    c.window_length = 150.0;
    c.stitch = true;
    c.stitch_blend = 5.0;
    return c;
  }

  EvalProtocol protocol = EvalProtocol::kPaper;
  /// Controllers to run, each "LABEL" or "LABEL:FACTORY" or "LABEL:FACTORY:SCENARIO".
  /// The factory name defaults to the label; the scenario defaults to "A" for `idm`
  /// (no CAV, the HDV follows the PV) and to world.scenario otherwise. Labels are unique.
  std::vector<std::string> controllers = {controller_names::kIdm, controller_names::kRmpc};
  /// Policies of learning controllers, "LABEL=path/policy.pt" (`--policy` adds to these).
  std::vector<std::string> policies;

  /// Leader/follower pairs the drivers are calibrated from (relative to data_dir).
  std::string calibration_file = "ngsim_i80_events/events.csv";
  /// per_event: only the events this split keeps (e.g. the held-out test events).
  IdSplit event_split;
  double time_headway_min = 0.5;  ///< accepted calibrated T, s
  double time_headway_max = 3.0;
  /// Use at most this many cases (0: all), an evenly spaced subset in case order.
  int max_cases = 0;

  /// The paper protocol's fixed leader; `window_*` select the part used. Default: the four
  /// longest NGSIM I-80 events' leaders (ids 156, 370, 66, 293; 194 s) stitched, first 150 s.
  LeaderConfig leader = DefaultPaperLeader();
  int leader_id = -1;           ///< profile id of the pool to use (−1: the first)

  /// `leaders` protocol: files relative to data_dir (the source follows from the path:
  /// drive_cycles/…, ngsim_i80_platoons/…, ngsim_i80_events/…).
  std::vector<std::string> leader_files;
  std::vector<double> leader_time_headways = {1.2};
  double leader_window_start = 0.0;   ///< s into each profile
  double leader_window_length = 0.0;  ///< s (0: to the end)

  /// Steps per case; 0: the leader profile's own length. per_event / leaders cases never
  /// run beyond their recorded leader.
  int episode_steps = 300;
  double gap_pc = 15.0;  ///< s_pc(0), m (SPEC §7: evaluation starts at 15 m)
  /// Initial CAV state: "gap_pc" (s_pc(0) = gap_pc, v_c(0) from world.initial) or, per_event
  /// only, "recorded_follower" (the recorded follower's gap and speed at the event's start).
  EvalStart start = EvalStart::kGapPc;
  /// Run every case at each of these standstill distances d0 (m); empty: world's d0.
  /// E.g. [0, 3]: the paper's formulation beside the safe one (SPEC §2).
  std::vector<double> standstill_distances;
  /// kJ/km is also reported without the first `transient_s` seconds (the start from
  /// s_pc = 15 m is not an equilibrium; on short events it dominates the figure).
  double transient_s = 10.0;
  std::int64_t seed = 1000;  ///< case i (of the full list, before max_cases) uses world seed `seed + i`
  int threads = 2;           ///< worker threads over cases
  /// Trajectories are written for the case whose T is closest to each of these (s).
  std::vector<double> trajectory_time_headways = {1.2};

  template <class V>
  void Visit(V& v) {
    v.Choice("protocol", protocol);
    v.Field("controllers", controllers);
    v.Field("policies", policies);
    v.Field("calibration_file", calibration_file);
    v.Field("event_split", event_split);
    v.Field("time_headway_min", time_headway_min, Positive());
    v.Field("time_headway_max", time_headway_max, Positive());
    v.Field("max_cases", max_cases, NonNegative());
    v.Field("leader", leader);
    v.Field("leader_id", leader_id, AtLeast(-1));
    v.Field("leader_files", leader_files);
    v.Field("leader_time_headways", leader_time_headways, Positive());
    v.Field("leader_window_start", leader_window_start, NonNegative());
    v.Field("leader_window_length", leader_window_length, NonNegative());
    v.Field("episode_steps", episode_steps, NonNegative());
    v.Field("gap_pc", gap_pc, Positive());
    v.Choice("start", start);
    v.Check(start != EvalStart::kRecordedFollower || protocol == EvalProtocol::kPerEvent, "start",
            "protocol per_event for start 'recorded_follower'");
    v.Field("standstill_distances", standstill_distances, NonNegative());
    v.Field("transient_s", transient_s, NonNegative());
    v.Field("seed", seed, NonNegative());
    v.Field("threads", threads, AtLeast(1));
    v.Field("trajectory_time_headways", trajectory_time_headways, Positive());
    v.Check(time_headway_min <= time_headway_max, "time_headway_max", "time_headway_max >= time_headway_min");
    v.Check(!controllers.empty(), "controllers", "at least one controller");
    v.Check(protocol != EvalProtocol::kLeaders || !leader_files.empty(), "leader_files",
            "at least one file for protocol 'leaders'");
  }
};

}  // namespace ecodrive
