#include "lib/cosim/ring_outputs.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "lib/cosim/number_text.h"
#include "lib/run/atomic_file.h"

namespace ecodrive::cosim {
namespace {

// The run's controller, or that no CAV drove (cosim.ring.cavs = 0: the all-human ring).
std::string Controller(const CosimRunResult& r, const ExperimentConfig& config) {
  return config.cosim.ring.cavs == 0 ? "none (all human)" : r.spec.factory;
}

}  // namespace

void WriteRingCsv(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config, const std::string& path) {
  const CosimConfig& c = config.cosim;
  std::string o =
      "run,controller,seed,length_m,vehicles,cavs,accel_noise_m_s2,switch_on_s,window_start_s,window_steps,"
      "velocity_std_m_s,velocity_std_at_switch_on_m_s,mean_speed_m_s,throughput_veh_h,fleet_kj_per_km,"
      "human_kj_per_km,cav_kj_per_km,braking_events,cav_braking_events,min_gap_m,cav_min_gap_m,collisions,"
      "collisions_warmup\n";
  for (const auto& r : runs) {
    const RingMeasures& m = r.ring;
    o += r.spec.label + "," + Controller(r, config) + "," + std::to_string(c.seed) + "," + Num(c.ring.length_m) + "," +
         std::to_string(c.ring.vehicles) + "," + std::to_string(c.ring.cavs) + "," + Num(c.ring.accel_noise) + "," +
         Num(m.switch_on_s) + "," + Num(m.window_start_s) + "," + std::to_string(m.steps) + "," + Num(m.velocity_std) +
         "," + Num(m.velocity_std_at_switch_on) + "," + Num(m.mean_speed) + "," + Num(m.throughput_veh_h) + "," +
         Num(m.fleet_kj_per_km) + "," + Num(m.human_kj_per_km) + "," + Num(m.cav_kj_per_km) + "," +
         std::to_string(m.braking_events) + "," + std::to_string(m.cav_braking_events) + "," + Num(m.min_gap_m) +
         "," + Num(m.cav_min_gap_m) + "," + std::to_string(m.collisions) + "," + std::to_string(m.collisions_warmup) +
         "\n";
  }
  WriteFileAtomically(path, o);
}

void WriteRingTrajectoriesCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,t_s,vehicle,position_m,speed_m_s,controlled\n";
  for (const auto& r : runs)
    for (const auto& p : r.ring_trajectory)
      o += r.spec.label + "," + Num(p.t_s) + "," + p.vehicle + "," + Fixed(p.position_m, 3) + "," +
           Fixed(p.speed, 4) + "," + (p.controlled ? "1" : "0") + "\n";
  WriteFileAtomically(path, o);
}

std::string RingSummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config) {
  const CosimConfig& c = config.cosim;
  const CosimRingConfig& g = c.ring;
  std::ostringstream o;
  o << "## Ring road\n\n"
    << g.length_m << " m single-lane ring, " << g.vehicles << " vehicles of which " << g.cavs
    << " CAV(s); humans: SUMO " << c.human.car_follow_model << " (accel " << c.human.accel << ", decel "
    << c.human.decel << " m/s^2, tau " << c.human.tau << " s, minGap " << c.human.min_gap
    << " m) with Gaussian acceleration noise sigma = " << g.accel_noise << " m/s^2; the CAVs drive as humans until "
    << g.warmup_s << " s, then the controller; measures from the switch-on + " << g.measure_after_s
    << " s to the end (" << c.duration_s << " s).\n\n";
  o << "| run | controller | velocity std m/s | (at switch-on) | mean speed m/s | throughput veh/h | fleet kJ/km | "
       "humans kJ/km | CAV kJ/km | braking events | CAV braking | min gap m | CAV min gap m | collisions |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const RingMeasures& m = r.ring;
    o << "| " << r.spec.label << " | " << Controller(r, config) << " | " << Fixed(m.velocity_std, 3) << " | "
      << Fixed(m.velocity_std_at_switch_on, 3) << " | " << Fixed(m.mean_speed, 3) << " | "
      << Fixed(m.throughput_veh_h, 1) << " | " << Fixed(m.fleet_kj_per_km, 1) << " | " << Fixed(m.human_kj_per_km, 1)
      << " | " << Fixed(m.cav_kj_per_km, 1) << " | " << m.braking_events << " | " << m.cav_braking_events << " | "
      << Fixed(m.min_gap_m, 2) << " | " << Fixed(m.cav_min_gap_m, 2) << " | " << m.collisions << " |\n";
  }
  o << "\nvelocity std: at each step the standard deviation (1/N) of all N speeds, averaged over the window "
       "(`at switch-on`: over the "
    << g.measure_after_s
    << " s before it); throughput N v/L with v the mean speed over the window; energies: every vehicle through the "
       "EV model, summed energy over summed distance; a braking event: the onset of a deceleration beyond "
    << g.braking_decel << " m/s^2; min gaps and collisions since the switch-on.\n";
  return o.str();
}

}  // namespace ecodrive::cosim
