#include "lib/cosim/ring_outputs.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "lib/core/number_format.h"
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
    o += r.spec.label + "," + Controller(r, config) + "," + std::to_string(c.seed) + "," +
         FormatNumber(c.ring.length_m, kDataNumber) + "," + std::to_string(c.ring.vehicles) + "," +
         std::to_string(c.ring.cavs) + "," + FormatNumber(c.ring.accel_noise, kDataNumber) + "," +
         FormatNumber(m.switch_on_s, kDataNumber) + "," + FormatNumber(m.window_start_s, kDataNumber) + "," +
         std::to_string(m.steps) + "," + FormatNumber(m.velocity_std, kDataNumber) + "," +
         FormatNumber(m.velocity_std_at_switch_on, kDataNumber) + "," + FormatNumber(m.mean_speed, kDataNumber) + "," +
         FormatNumber(m.throughput_veh_h, kDataNumber) + "," + FormatNumber(m.fleet_kj_per_km, kDataNumber) + "," +
         FormatNumber(m.human_kj_per_km, kDataNumber) + "," + FormatNumber(m.cav_kj_per_km, kDataNumber) + "," +
         std::to_string(m.braking_events) + "," + std::to_string(m.cav_braking_events) + "," +
         FormatNumber(m.min_gap_m, kDataNumber) + "," + FormatNumber(m.cav_min_gap_m, kDataNumber) + "," +
         std::to_string(m.collisions) + "," + std::to_string(m.collisions_warmup) + "\n";
  }
  WriteFileAtomically(path, o);
}

void WriteRingTrajectoriesCsv(const std::vector<CosimRunResult>& runs, const std::string& path) {
  std::string o = "run,t_s,vehicle,position_m,speed_m_s,controlled\n";
  for (const auto& r : runs)
    for (const auto& p : r.ring_trajectory)
      o += r.spec.label + "," + FormatNumber(p.t_s, kDataNumber) + "," + p.vehicle + "," +
           FormatNumber(p.position_m, Decimals(3)) + "," + FormatNumber(p.speed, Decimals(4)) + "," +
           (p.controlled ? "1" : "0") + "\n";
  WriteFileAtomically(path, o);
}

std::string RingSummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config) {
  const CosimConfig& c = config.cosim;
  const CosimRingConfig& g = c.ring;
  std::ostringstream o;
  o << "## Ring road\n\n"
    << g.length_m << " m single-lane ring, " << g.vehicles << " vehicles of which " << g.cavs
    << " CAV(s); humans: SUMO " << ChoiceText(c.human.car_follow_model) << " (accel " << c.human.accel << ", decel "
    << c.human.decel << " m/s^2, tau " << c.human.tau << " s, minGap " << c.human.min_gap
    << " m) with Gaussian acceleration noise sigma = " << g.accel_noise << " m/s^2; the CAVs drive as humans until "
    << g.warmup_s << " s, then the controller; measures from the switch-on + " << g.measure_after_s << " s to the end ("
    << c.duration_s << " s).\n\n";
  o << "| run | controller | velocity std m/s | (at switch-on) | mean speed m/s | throughput veh/h | fleet kJ/km | "
       "humans kJ/km | CAV kJ/km | braking events | CAV braking | min gap m | CAV min gap m | collisions |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const RingMeasures& m = r.ring;
    o << "| " << r.spec.label << " | " << Controller(r, config) << " | " << FormatNumber(m.velocity_std, Decimals(3))
      << " | " << FormatNumber(m.velocity_std_at_switch_on, Decimals(3)) << " | "
      << FormatNumber(m.mean_speed, Decimals(3)) << " | " << FormatNumber(m.throughput_veh_h, Decimals(1)) << " | "
      << FormatNumber(m.fleet_kj_per_km, Decimals(1)) << " | " << FormatNumber(m.human_kj_per_km, Decimals(1)) << " | "
      << FormatNumber(m.cav_kj_per_km, Decimals(1)) << " | " << m.braking_events << " | " << m.cav_braking_events
      << " | " << FormatNumber(m.min_gap_m, Decimals(2)) << " | " << FormatNumber(m.cav_min_gap_m, Decimals(2)) << " | "
      << m.collisions << " |\n";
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
