#include "lib/cosim/number_text.h"
#include "lib/cosim/cosim_outputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "lib/experiment/atomic_file.h"

namespace ecodrive::cosim {
namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return Num(v);
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

template <class T>
std::string Row(std::initializer_list<T> values) {
  std::string s;
  for (const auto& v : values) s += (s.empty() ? "" : ",") + v;
  return s + "\n";
}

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
  std::string o = "run,controller,cav,depart_s,end_s,completed,steps,distance_m,mean_speed_m_s,collisions,"
                  "collisions_hit_from_behind,cut_ins,cut_ins_backup,cut_ins_unsavable,cut_outs,follower_changes,"
                  "min_gap_m,min_ttc_s,violations,violations_certified_in_W,steps_outside_X,input_violations,fallbacks,backup_brakes,"
                  "interventions,tube_flags,cav_energy_J,cav_kj_per_km,follower_energy_J,follower_distance_m,"
                  "follower_kj_per_km,mean_T_hat_s,max_accel_error_m_s2,traffic_throughput_veh_h,"
                  "traffic_mean_speed_m_s\n";
  for (const auto& r : runs)
    for (const auto& c : r.cases)
      o += Row<std::string>({c.run, c.controller, c.cav, Num(c.depart_s), Num(c.end_s), c.completed ? "1" : "0",
                             std::to_string(c.steps), Num(c.distance_m), Num(c.mean_speed), std::to_string(c.collisions),
                             std::to_string(c.collisions_hit), std::to_string(c.cut_ins),
                             std::to_string(c.cut_ins_backup), std::to_string(c.cut_ins_unsavable),
                             std::to_string(c.cut_outs), std::to_string(c.follower_changes), Num(c.min_gap),
                             Num(c.min_ttc), std::to_string(c.violations), std::to_string(c.violations_certified_in_W),
                             std::to_string(c.steps_outside_X),
                             std::to_string(c.input_violations), std::to_string(c.fallbacks),
                             std::to_string(c.backup_brakes), std::to_string(c.interventions),
                             std::to_string(c.tube_flags), Num(c.cav_energy_J), Num(c.cav_kj_per_km),
                             Num(c.follower_energy_J), Num(c.follower_distance_m), Num(c.follower_kj_per_km),
                             Num(c.mean_T_hat), Num(c.max_accel_error), Num(r.traffic.throughput_veh_h),
                             Num(r.traffic.mean_speed)});
  WriteFileAtomically(path, o);
}

void WriteEventsCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "event,run,cav,t_s,kind,old_id,new_id,old_gap_m,new_gap_m,v_c_m_s,v_new_m_s,x1_m,x2_m,in_X,"
                  "reset,status,u_m_s2,brake_saves,min_gap_after_m,collisions_after\n";
  int i = 0;
  for (const auto& r : runs)
    for (const auto& e : r.events)
      o += Row<std::string>({std::to_string(i++), e.run, e.cav, Num(e.t_s), e.kind, e.old_id, e.new_id,
                             Num(e.old_gap), Num(e.new_gap), Num(e.v_c), Num(e.v_new), Num(e.x1), Num(e.x2),
                             e.in_X ? "1" : "0", e.reset, e.status, Num(e.u), e.brake_saves ? "1" : "0",
                             Num(e.min_gap_after), std::to_string(e.collisions_after)});
  WriteFileAtomically(path, o);
}

void WriteCutInTracesCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "event,run,cav,t_rel_s,t_s,leader,gap_m,v_c_m_s,v_p_m_s,u_m_s2,u_rl_m_s2,x1_m,x2_m,status,collision\n";
  for (const auto& r : runs)
    for (const auto& t : r.traces)
      o += Row<std::string>({std::to_string(t.event), t.run, t.cav, Num(t.t_rel), Num(t.row.t_s), t.row.leader,
                             Num(t.row.gap), Num(t.row.v_c), Num(t.row.v_p), Num(t.row.u), Num(t.row.u_rl),
                             Num(t.row.x1), Num(t.row.x2), t.row.status, t.row.collision ? "1" : "0"});
  WriteFileAtomically(path, o);
}

void WriteTrafficCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,controller,steps,inserted,arrived,cavs,max_vehicles,max_cavs,throughput_veh_h,"
                  "mean_speed_m_s,collisions,teleports\n";
  for (const auto& r : runs) {
    const TrafficStats& t = r.traffic;
    o += Row<std::string>({r.spec.label, r.spec.factory, std::to_string(t.steps), std::to_string(t.inserted),
                           std::to_string(t.arrived), std::to_string(t.cavs), std::to_string(t.max_vehicles),
                           std::to_string(t.max_cavs), Num(t.throughput_veh_h), Num(t.mean_speed),
                           std::to_string(t.collisions), std::to_string(t.teleports)});
  }
  WriteFileAtomically(path, o);
}

void WriteTimingCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,steps,decisions,wall_s,cpu_s,sumo_wall_s,simulated_s\n";
  for (const auto& r : runs)
    o += Row<std::string>({r.spec.label, std::to_string(r.traffic.steps), std::to_string(r.decisions),
                           Fixed(r.wall_s, 3), Fixed(r.cpu_s, 3), Fixed(r.sumo_s, 3),
                           Num(r.traffic.simulated_s)});
  WriteFileAtomically(path, o);
}

std::string SummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config) {
  const CosimConfig& c = config.cosim;
  std::ostringstream o;
  o << "# SUMO co-simulation: " << config.name << "\n\n";
  o << "Scenario `" << c.scenario << "`, " << c.duration_s << " s simulated at tau = " << config.world.dynamics.tau
    << " s (ballistic), SUMO seed " << c.seed << "; main flow " << c.main_flow << " veh/h (CAV penetration "
    << c.cav_penetration << "), ramp flow " << c.ramp_flow << " veh/h; humans: SUMO " << c.human.car_follow_model
    << " (sigma " << c.human.sigma << ", tau " << c.human.tau << " s, decel = emergency decel "
    << c.human.decel << " m/s^2) with SUMO's lane-change model; predictor without preview: `" << c.predictor
    << "`; d0 = " << config.world.dynamics.standstill_distance << " m, h = " << config.world.dynamics.headway
    << " s.\n\n";
  o << "| controller | CAVs | completed | collisions | hit from behind | cut-ins | cut-ins -> backup | cut-ins "
       "unsavable | min gap m | min TTC s | violations (certified, w in W) | steps outside X | fallbacks | backup brakes | "
       "interventions | tube flags | CAV kJ/km | follower kJ/km | throughput veh/h | mean speed m/s |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    int viol_w = 0;
    int completed = 0, col = 0, hit = 0, cut = 0, cut_b = 0, cut_u = 0, viol = 0, outside = 0, fb = 0, bb = 0, iv = 0,
        tf = 0;
    double min_gap = std::numeric_limits<double>::infinity(), min_ttc = min_gap;
    std::vector<double> cav_e, fol_e;
    for (const auto& k : r.cases) {
      completed += k.completed;
      col += k.collisions;
      hit += k.collisions_hit;
      cut += k.cut_ins;
      cut_b += k.cut_ins_backup;
      cut_u += k.cut_ins_unsavable;
      viol += k.violations;
      viol_w += k.violations_certified_in_W;
      outside += k.steps_outside_X;
      fb += k.fallbacks;
      bb += k.backup_brakes;
      iv += k.interventions;
      tf += k.tube_flags;
      if (std::isfinite(k.min_gap)) min_gap = std::min(min_gap, k.min_gap);
      min_ttc = std::min(min_ttc, k.min_ttc);
      // Mean over completed trips (same road for every CAV); partial trips differ in length.
      if (k.completed) {
        cav_e.push_back(k.cav_kj_per_km);
        fol_e.push_back(k.follower_kj_per_km);
      }
    }
    o << "| " << r.spec.label << " | " << r.cases.size() << " | " << completed << " | " << col << " | " << hit
      << " | " << cut << " | " << cut_b << " | " << cut_u << " | " << Fixed(min_gap, 2) << " | " << Fixed(min_ttc, 2)
      << " | " << viol << " (" << viol_w << ") | " << outside << " | " << fb << " | " << bb << " | " << iv << " | " << tf << " | "
      << Fixed(Mean(cav_e), 1) << " | " << Fixed(Mean(fol_e), 1) << " | " << Fixed(r.traffic.throughput_veh_h, 0)
      << " | " << Fixed(r.traffic.mean_speed, 2) << " |\n";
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
    << c.lookahead_m
    << " m: a phantom leader driving at the speed limit at the equilibrium gap d0 + h max(v_c, v_limit) "
       "(the controllers then settle at the speed limit).\n"
       "- The CAV's acceleration is applied exactly: speed mode 0, setSpeed(max(0, v + u tau)) each step, "
       "ballistic update, so SUMO moves it as the double integrator (max_accel_error in cases.csv).\n"
       "- `violations` counts transitions x in X -> x not in X behind the same leader (the controller's doing); "
       "In brackets: those from a certified step whose realised w was in W, which the tube guarantee excludes; "
       "`steps outside X` includes the states a cut-in leaves. A cut-in resets the plan and the warm start; a new "
       "follower resets T_hat. `cut-ins -> backup`: the cut-in's step applied the brake backup; `unsavable`: "
       "braking at u_min could not keep the gap > 0 even under the leader bound (BrakeBackupMinGap).\n"
       "- What the certificate guarantees here: SUMO gives no preview, so the certifier plans with ā_p = "
    << (c.predictor == "constant_accel" ? "the leader's last realised acceleration" : "0 (constant speed)")
    << ". The tube guarantee (x in X) holds for the steps whose realised w is in W (`tube flags` counts those "
       "that were not); the brake backup's guarantee (gap > 0) holds whenever the leader brakes no harder than "
       "mpc.leader_decel_max = "
    << config.mpc.leader_decel_max
    << " m/s^2, which SUMO's drivers respect (decel = emergency decel). Neither covers a vehicle that cuts in "
       "closer than braking can save (`unsavable`). RL actions are never applied uncertified in rmpc_rl.\n";
  return o.str();
}

void WriteCosimOutputs(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config, const std::string& dir) {
  std::filesystem::create_directories(dir);
  WriteCasesCsv(runs, dir + "/cases.csv");
  WriteEventsCsv(runs, dir + "/events.csv");
  WriteCutInTracesCsv(runs, dir + "/cut_in_traces.csv");
  WriteTrafficCsv(runs, dir + "/traffic.csv");
  WriteTimingCsv(runs, dir + "/timing.csv");
  WriteFileAtomically(dir + "/summary.md", SummaryMarkdown(runs, config));
}

}  // namespace ecodrive::cosim
