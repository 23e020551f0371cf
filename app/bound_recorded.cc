#include "app/bound_recorded.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lib/bound/clairvoyant_bound.h"
#include "lib/bound/recorded_problem.h"
#include "lib/config/config_loader.h"
#include "lib/core/number_format.h"
#include "lib/evaluate/evaluation.h"
#include "lib/run/atomic_file.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive::app {
namespace {

namespace fs = std::filesystem;

// Energy and distance summed over segments: kJ/km of the whole.
struct Total {
  double energy_J = 0, credit_J = 0, distance_m = 0, time_gap_sum = 0;
  int segments = 0;
  void Add(const bound::CavReplay& r) {
    energy_J += r.energy_J;
    credit_J += r.kinetic_change_J;
    distance_m += r.distance_m;
    time_gap_sum += r.mean_time_gap_s;
    ++segments;
  }
  std::string Row(const std::string& name) const {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << "| " << name << " | " << energy_J / distance_m << " | "
      << (energy_J - credit_J) / distance_m << " | " << std::setprecision(2) << time_gap_sum / segments << " |\n";
    return o.str();
  }
};

}  // namespace

void RunRecordedBound(const ExperimentConfig& config, const RecordedBoundOptions& o) {
  const fs::path out(o.out);
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw std::runtime_error("bound: --out " + o.out + " exists and is not an empty directory (choose a new one)");
  const std::vector<CarFollowingPair> segments = LoadRecordedPairs(o.recorded);
  if (segments.empty()) throw std::runtime_error("bound: " + o.recorded + " has no segment");
  const double tau = config.world.dynamics.tau;
  const double recorded_tg = bound::RecordedMeanTimeGap(segments);
  bound::TimeGapBand band;
  band.time_gap_max = o.time_gap_max > 0 ? o.time_gap_max : recorded_tg;
  if (!(band.time_gap_max > 0))
    throw std::runtime_error("bound: " + o.recorded + " has no sample at v >= 1 m/s for the mean time gap");
  band.standstill_gap = config.world.dynamics.standstill_distance + o.standstill_allowance;
  band.start_step = static_cast<int>(std::ceil(o.band_start_s / tau - 1e-9));
  fs::create_directories(out);
  WriteFileAtomically(out / "config.yaml", ToYaml(config));
  std::cerr << "bound: " << segments.size() << " recorded segments of " << o.recorded << "; CAV-only; gap <= "
            << band.time_gap_max << " s * v_c + " << band.standstill_gap << " m from t = " << o.band_start_s
            << " s (recorded CAVs' mean time gap " << recorded_tg << " s)\n";

  Total recorded_total, bound_total;
  int solved = 0;
  std::ostringstream csv;
  csv << "segment,steps,time_gap_max_s,recorded_cav_kj_per_km,recorded_cav_kj_per_km_kinetic_neutral,"
         "recorded_mean_time_gap_s,recorded_min_gap_m,recorded_steps_outside_bound_set,recorded_max_band_excess_m,"
         "recorded_max_gap_error_m,bound_cav_kj_per_km,bound_cav_kj_per_km_kinetic_neutral,nlp_cav_kj_per_km,"
         "bound_mean_time_gap_s,bound_min_gap_m,bound_steps_outside_bound_set,bound_max_band_excess_m,"
         "nlp_min_gap_ch_m,status,iterations,solve_s,recorded_energy_J,recorded_distance_m,bound_energy_J,"
         "bound_distance_m\n";
  for (const CarFollowingPair& seg : segments) {
    bound::BoundProblem problem = bound::ProblemBehindRecorded(seg, config.world, config.mpc, band);
    problem.min_gap_ch = o.min_gap_ch;
    const bound::CavReplay rec = bound::ReplayCav(problem, bound::RecordedInputs(seg, tau));
    // The leader rebuilt from its speeds and the CAV from its accelerations give the recorded gaps.
    double gap_error = 0.0;
    for (std::size_t k = 0; k < seg.gap_m.size(); ++k)
      gap_error = std::max(gap_error, std::abs(problem.s_p[k] - rec.s_c[k] - seg.gap_m[k]));
    bound::BoundSolution sol;
    try {
      sol = bound::SolveClairvoyantBound(problem);
    } catch (const std::invalid_argument& e) {  // e.g. the recorded end speed outside X
      sol.status = "invalid_problem";
      std::cerr << "bound: segment " << seg.event_id << ": " << e.what() << "\n";
    }
    csv << seg.event_id << "," << problem.steps() << "," << FormatNumber(band.time_gap_max, kDataNumber) << ","
        << FormatNumber(rec.kj_per_km, kDataNumber) << "," << FormatNumber(rec.kj_per_km_kinetic_neutral, kDataNumber)
        << "," << FormatNumber(rec.mean_time_gap_s, kDataNumber) << "," << FormatNumber(rec.min_gap_m, kDataNumber)
        << "," << rec.steps_outside_bound_set << "," << FormatNumber(rec.max_band_excess_m, kDataNumber) << ","
        << FormatNumber(gap_error, kDataNumber) << ",";
    std::string totals =
        "," + FormatNumber(rec.energy_J, kDataNumber) + "," + FormatNumber(rec.distance_m, kDataNumber) + ",";
    if (sol.solved) {
      const bound::CavReplay b = bound::ReplayCav(problem, sol.u);
      totals += FormatNumber(b.energy_J, kDataNumber) + "," + FormatNumber(b.distance_m, kDataNumber);
      const std::vector<double> x = bound::BoundNlpFunctions(problem).Simulate(sol.u);
      double min_gap_ch = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k + 6 <= x.size(); k += 6) min_gap_ch = std::min(min_gap_ch, x[k + 2] - x[k + 4]);
      csv << FormatNumber(b.kj_per_km, kDataNumber) << "," << FormatNumber(b.kj_per_km_kinetic_neutral, kDataNumber)
          << "," << FormatNumber(sol.objective_kj_per_km, kDataNumber) << ","
          << FormatNumber(b.mean_time_gap_s, kDataNumber) << "," << FormatNumber(b.min_gap_m, kDataNumber) << ","
          << b.steps_outside_bound_set << "," << FormatNumber(b.max_band_excess_m, kDataNumber) << ","
          << FormatNumber(min_gap_ch, kDataNumber);
      recorded_total.Add(rec);
      bound_total.Add(b);
      ++solved;
    } else {
      csv << ",,,,,,,";
      totals += ",";
    }
    csv << "," << sol.status << "," << sol.iterations << "," << FormatNumber(sol.seconds, kDataNumber) << totals
        << "\n";
    std::cerr << "bound: segment " << seg.event_id << " (" << problem.steps() << " steps): " << sol.status << " in "
              << sol.iterations << " iterations, " << sol.seconds << " s; recorded CAV " << rec.kj_per_km << " kJ/km\n";
    WriteFileAtomically(out / "cases.csv", csv.str());
  }

  std::ostringstream md;
  md << "# CAV-only clairvoyant bound behind " << o.recorded << "\n\n"
     << "Band: gap <= " << band.time_gap_max << " s * v_c + " << band.standstill_gap << " m from t = " << o.band_start_s
     << " s (the recorded CAVs' mean time gap: " << recorded_tg << " s). " << solved << " of " << segments.size()
     << " segments solved; the totals are over those (energy / distance summed over segments).\n\n"
     << "| CAV | kJ/km | kinetic-neutral kJ/km | mean time gap s (mean over segments) |\n|---|---|---|---|\n";
  if (solved > 0) md << recorded_total.Row("recorded") << bound_total.Row("bound");
  WriteFileAtomically(out / "summary.md", md.str());
  std::cout << md.str() << "results: " << o.out << "/cases.csv, summary.md\n";
}

}  // namespace ecodrive::app
