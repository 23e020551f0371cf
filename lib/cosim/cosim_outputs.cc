#include "lib/cosim/cosim_outputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>

#include "lib/core/number_format.h"
#include "lib/cosim/leader_recording.h"
#include "lib/cosim/ring_outputs.h"
#include "lib/run/atomic_file.h"

namespace ecodrive::cosim {
namespace {

template <class T>
std::string Row(std::initializer_list<T> values) {
  std::string s;
  for (const auto& v : values) s += (s.empty() ? "" : ",") + v;
  return s + "\n";
}

// One cases.csv cell.
std::string CaseText(const std::string& v) { return v; }
std::string CaseText(double v) { return FormatNumber(v, kDataNumber); }
std::string CaseText(int v) { return std::to_string(v); }
std::string CaseText(bool v) { return v ? "1" : "0"; }

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n > 0 ? s / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void WriteCasesCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o;
  const CavCase header_case;
  CavCase::ForEachField(header_case, [&](const char* name, const auto&) { o += std::string(name) + ","; });
  o += "traffic_throughput_veh_h,traffic_mean_speed_m_s\n";
  for (const auto& r : runs)
    for (const auto& c : r.cases) {
      CavCase::ForEachField(c, [&](const char*, const auto& value) { o += CaseText(value) + ","; });
      o += FormatNumber(r.traffic.throughput_veh_h, kDataNumber) + "," +
           FormatNumber(r.traffic.mean_speed, kDataNumber) + "\n";
    }
  WriteFileAtomically(path, o);
}

void WriteEventsCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "event,run,cav,t_s,kind,old_id,new_id,old_gap_m,new_gap_m,v_c_m_s,v_new_m_s,x1_m,x2_m,in_X,"
                  "reset,status,u_m_s2,brake_saves,min_gap_after_m,collisions_after\n";
  int i = 0;
  for (const auto& r : runs)
    for (const auto& e : r.events)
      o += Row<std::string>({std::to_string(i++),
                             e.run,
                             e.cav,
                             FormatNumber(e.t_s, kDataNumber),
                             e.kind,
                             e.old_id,
                             e.new_id,
                             FormatNumber(e.old_gap, kDataNumber),
                             FormatNumber(e.new_gap, kDataNumber),
                             FormatNumber(e.v_c, kDataNumber),
                             FormatNumber(e.v_new, kDataNumber),
                             FormatNumber(e.x1, kDataNumber),
                             FormatNumber(e.x2, kDataNumber),
                             e.in_X ? "1" : "0",
                             e.reset,
                             e.status,
                             FormatNumber(e.u, kDataNumber),
                             e.brake_saves ? "1" : "0",
                             FormatNumber(e.min_gap_after, kDataNumber),
                             std::to_string(e.collisions_after)});
  WriteFileAtomically(path, o);
}

void WriteCutInTracesCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "event,run,cav,t_rel_s,t_s,leader,gap_m,v_c_m_s,v_p_m_s,u_m_s2,u_rl_m_s2,x1_m,x2_m,status,collision\n";
  for (const auto& r : runs)
    for (const auto& t : r.traces)
      o += Row<std::string>({std::to_string(t.event), t.run, t.cav, FormatNumber(t.t_rel, kDataNumber),
                             FormatNumber(t.row.t_s, kDataNumber), t.row.leader, FormatNumber(t.row.gap, kDataNumber),
                             FormatNumber(t.row.v_c, kDataNumber), FormatNumber(t.row.v_p, kDataNumber),
                             FormatNumber(t.row.u, kDataNumber), FormatNumber(t.row.u_rl, kDataNumber),
                             FormatNumber(t.row.x1, kDataNumber), FormatNumber(t.row.x2, kDataNumber), t.row.status,
                             t.row.collision ? "1" : "0"});
  WriteFileAtomically(path, o);
}

void WriteTrafficCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,controller,steps,inserted,arrived,cavs,max_vehicles,max_cavs,throughput_veh_h,"
                  "mean_speed_m_s,collisions,teleports,fleet_kj_per_km,human_kj_per_km\n";
  for (const auto& r : runs) {
    const TrafficStats& t = r.traffic;
    o += Row<std::string>({r.spec.label, r.spec.factory, std::to_string(t.steps), std::to_string(t.inserted),
                           std::to_string(t.arrived), std::to_string(t.cavs), std::to_string(t.max_vehicles),
                           std::to_string(t.max_cavs), FormatNumber(t.throughput_veh_h, kDataNumber),
                           FormatNumber(t.mean_speed, kDataNumber), std::to_string(t.collisions),
                           std::to_string(t.teleports), FormatNumber(t.fleet.KjPerKm(), kDataNumber),
                           FormatNumber(t.humans.KjPerKm(), kDataNumber)});
  }
  WriteFileAtomically(path, o);
}

void WriteTimingCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,steps,decisions,wall_s,cpu_s,sumo_wall_s,simulated_s\n";
  for (const auto& r : runs)
    o += Row<std::string>({r.spec.label, std::to_string(r.traffic.steps), std::to_string(r.decisions),
                           FormatNumber(r.wall_s, Decimals(3)), FormatNumber(r.cpu_s, Decimals(3)),
                           FormatNumber(r.sumo_s, Decimals(3)), FormatNumber(r.traffic.simulated_s, kDataNumber)});
  WriteFileAtomically(path, o);
}

std::string SummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config) {
  const CosimConfig& c = config.cosim;
  std::ostringstream o;
  o << "# SUMO co-simulation: " << config.name << "\n\n";
  o << "Scenario `" << c.scenario << "`, " << c.duration_s << " s simulated at tau = " << config.world.dynamics.tau
    << " s (ballistic), SUMO seed " << c.seed << "; main flow " << c.main_flow << " veh/h (CAV penetration "
    << c.cav_penetration << "), ramp flow " << c.ramp_flow << " veh/h; humans: SUMO "
    << ChoiceText(c.human.car_follow_model) << " (sigma " << c.human.sigma << ", tau " << c.human.tau
    << " s, decel = emergency decel " << c.human.decel
    << " m/s^2) with SUMO's lane-change model; predictor without preview: `" << c.predictor
    << "`; d0 = " << config.world.dynamics.standstill_distance << " m, h = " << config.world.dynamics.headway
    << " s.\n\n";
  o << "| controller | CAVs | completed | collisions | hit from behind | cut-ins | cut-ins -> backup | cut-ins "
       "unsavable | savable lost | min gap m | min TTC s | violations (certified, w in W) | steps outside X | fallbacks | backup brakes | "
       "interventions | tube flags | CAV kJ/km | follower kJ/km | throughput veh/h | mean speed m/s | fleet kJ/km |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    // Totals of the integer and boolean columns of cases.csv, by column name.
    std::map<std::string, int> total;
    double min_gap = std::numeric_limits<double>::infinity(), min_ttc = min_gap;
    std::vector<double> cav_e, fol_e;
    for (const auto& k : r.cases) {
      CavCase::ForEachField(k, [&](const char* name, const auto& value) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, int> || std::is_same_v<T, bool>) total[name] += value;
      });
      if (std::isfinite(k.min_gap)) min_gap = std::min(min_gap, k.min_gap);
      min_ttc = std::min(min_ttc, k.min_ttc);
      // Mean over completed trips (same road for every CAV); partial trips differ in length.
      if (k.completed) {
        cav_e.push_back(k.cav_kj_per_km);
        fol_e.push_back(k.follower_kj_per_km);
      }
    }
    o << "| " << r.spec.label << " | " << r.cases.size();
    for (const char* name : {"completed", "collisions", "collisions_hit_from_behind", "cut_ins", "cut_ins_backup",
                             "cut_ins_unsavable", "savable_lost"})
      o << " | " << total[name];
    o << " | " << FormatNumber(min_gap, Decimals(2)) << " | " << FormatNumber(min_ttc, Decimals(2)) << " | "
      << total["violations"] << " (" << total["violations_certified_in_W"] << ")";
    for (const char* name : {"steps_outside_X", "fallbacks", "backup_brakes", "interventions", "tube_flags"})
      o << " | " << total[name];
    o << " | " << FormatNumber(Mean(cav_e), Decimals(1)) << " | " << FormatNumber(Mean(fol_e), Decimals(1)) << " | "
      << FormatNumber(r.traffic.throughput_veh_h, Decimals(0)) << " | "
      << FormatNumber(r.traffic.mean_speed, Decimals(2)) << " | "
      << FormatNumber(r.traffic.fleet.KjPerKm(), Decimals(1)) << " |\n";
  }
  o << "\nTraffic per run (traffic.csv): vehicles inserted, arrived, largest number at once:";
  for (const auto& r : runs)
    o << " " << r.spec.label << " " << r.traffic.inserted << "/" << r.traffic.arrived << "/" << r.traffic.max_vehicles
      << " (CAVs " << r.traffic.cavs << ", at once " << r.traffic.max_cavs << ", all collisions "
      << r.traffic.collisions << ");";
  o << "\n\n";
  o << "How to read it:\n\n"
       "- Gaps are bumper to bumper: s_pc = getLeader distance + the CAV's minGap, s_ch = getFollower distance + "
       "the follower's minGap. No leader within "
    << c.lookahead_m << " m: a phantom leader driving at the speed limit "
    << (c.free_road_leader == FreeRoadLeader::kLookahead
            ? "at the lookahead distance (cosim.free_road_leader: lookahead).\n"
            : "at the equilibrium gap d0 + h max(v_c, v_limit) "
              "(the controllers then settle at the speed limit).\n")
    << (c.exact_junction_gaps ? "- A leader on a junction's internal lane that getLeader reports at distance 0 "
                                "(libsumo clamps it there) is measured along the lanes instead "
                                "(cosim.exact_junction_gaps).\n"
                              : "- libsumo's getLeader reports a leader on a junction's internal lane at a distance of at "
                                "least 0: a gap below minGap there reads as minGap (cosim.exact_junction_gaps: false).\n")
    << (c.cav_speed_limit > 0.0 ? "- A CAV's speed limit is min(its lane's, cosim.cav_speed_limit = " +
                                      FormatNumber(c.cav_speed_limit, Decimals(1)) + " m/s).\n"
                                : std::string())
    << "- The CAV's acceleration is applied exactly: speed mode 0, setSpeed(max(0, v + u tau)) each step, "
       "ballistic update, so SUMO moves it as the double integrator (max_accel_error in cases.csv).\n"
       "- `violations` counts transitions x in X -> x not in X behind the same leader (the controller's doing); "
       "In brackets: those from a certified step whose realised w was in W, which the tube guarantee excludes; "
       "`steps outside X` includes the states a cut-in leaves. A cut-in resets the plan and the warm start; a new "
       "follower resets T_hat. `cut-ins -> backup`: the cut-in's step applied the brake backup; `unsavable`: "
       "braking at u_min could not keep the gap > 0 even under the leader bound (BrakeBackupMinGap).\n"
       "- What the certificate guarantees here: SUMO gives no preview, so the certifier plans with ā_p = "
    << (c.predictor == CosimPredictor::kConstantAccel ? "the leader's last realised acceleration"
                                                      : "0 (constant speed)")
    << ". The tube guarantee (x in X) holds for the steps whose realised w is in W (`tube flags` counts those "
       "that were not); the brake backup's guarantee (gap > 0) holds whenever the leader brakes no harder than "
       "mpc.leader_decel_max = "
    << config.mpc.leader_decel_max
    << " m/s^2, which SUMO's drivers respect (decel = emergency decel), from a state that braking can save. "
       "`savable lost`: transitions behind the same leader from a brake-savable state to one that is not. "
    << (config.mpc.brake_savable
            ? "mpc.brake_savable is on: the certified input keeps the next state brake-savable (with the gap and "
              "leader speed lowered by c_w and a margin), the fallback uses the shifted plan only within that bound "
              "and brakes otherwise, so a certified controller loses no savable state and does not collide "
              "behind a leader it kept savable. "
            : "mpc.brake_savable is off: nothing keeps the state brake-savable. ")
    << "None of this covers a vehicle that cuts in closer than braking can save (`unsavable`). RL actions are "
       "never applied uncertified in rmpc_rl.\n";
  if (c.scenario == CosimScenario::kRing) o << "\n" << RingSummaryMarkdown(runs, config);
  return o.str();
}

void WriteCosimOutputs(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config, const std::string& dir) {
  std::filesystem::create_directories(dir);
  WriteCasesCsv(runs, dir + "/cases.csv");
  WriteEventsCsv(runs, dir + "/events.csv");
  WriteCutInTracesCsv(runs, dir + "/cut_in_traces.csv");
  WriteTrafficCsv(runs, dir + "/traffic.csv");
  WriteTimingCsv(runs, dir + "/timing.csv");
  if (config.cosim.record_leaders)
    for (const auto& r : runs)
      WriteFileAtomically(dir + "/" + RecordedLeadersFileName(r.spec.label),
                          RecordedLeadersCsv(r.spec.label, r.recorded_leaders));
  if (config.cosim.scenario == CosimScenario::kRing) {
    WriteRingCsv(runs, config, dir + "/ring.csv");
    WriteRingTrajectoriesCsv(runs, dir + "/ring_trajectories.csv");
  }
  WriteFileAtomically(dir + "/summary.md", SummaryMarkdown(runs, config));
}

}  // namespace ecodrive::cosim
