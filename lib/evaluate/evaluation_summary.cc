#include "lib/evaluate/evaluation_summary.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "lib/config/controller_names.h"
#include "lib/core/number_format.h"
#include "lib/loop/step_tally.h"
#include "lib/run/atomic_file.h"

namespace ecodrive {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The tables' numbers: fixed decimals (2 unless said), NaN as "–", ±inf as "∞" / "−∞".
constexpr NonFiniteSpelling kTable = NonFiniteSpelling::kTable;

const ControllerSummary* Find(const std::vector<ControllerSummary>& rows, const std::string& label, double d0) {
  for (const auto& r : rows)
    if (r.controller == label && r.d0 == d0) return &r;
  return nullptr;
}

}  // namespace

const std::vector<PaperReference>& PaperTableIv() {
  static const std::vector<PaperReference> t = {
      {controller_names::kRmpc, 1118.82, 1229.08, 1157.14},
      {controller_names::kRmpcRl, 1013.85, 1070.69, 1031.30},
      {controller_names::kRl, 1023.68, 1062.39, 1040.04},
  };
  return t;
}

double ImprovementPercent(double base_mean, double other_mean) {
  return 100.0 * (base_mean - other_mean) / base_mean;
}

std::vector<ControllerSummary> SummariseCases(const std::vector<CaseResult>& rows,
                                              const std::vector<ControllerSpec>& controllers,
                                              const std::vector<double>& d0s) {
  std::vector<ControllerSummary> out;
  for (const auto& spec : controllers) {
    for (double d0 : d0s) {
      ControllerSummary s;
      s.controller = spec.label;
      s.scenario = spec.scenario.value();
      s.d0 = d0;
      s.least = std::numeric_limits<double>::infinity();
      s.most = -std::numeric_limits<double>::infinity();
      s.min_gap = std::numeric_limits<double>::infinity();
      s.min_ttc = std::numeric_limits<double>::infinity();
      double sum = 0.0, sum2 = 0.0, steady = 0.0, cav = 0.0, hdv = 0.0, cert = 0.0;
      double corr = 0.0, corr_p95 = 0.0, corr_above = 0.0, corr_steps = 0.0;
      int n_steady = 0, n_corr = 0;
      for (const auto& r : rows) {
        if (r.controller != spec.label || r.d0 != d0) continue;
        ++s.cases;
        const double h = r.holistic_kj_per_km;
        s.least = std::min(s.least, h);
        s.most = std::max(s.most, h);
        sum += h;
        sum2 += h * h;
        if (std::isfinite(r.holistic_kj_per_km_steady)) {
          steady += r.holistic_kj_per_km_steady;
          ++n_steady;
        }
        cav += r.cav_kj_per_km;
        hdv += r.hdv_kj_per_km;
        s.collision_steps += r.collisions;
        s.collision_cases += r.collisions > 0 ? 1 : 0;
        s.collision_ch_steps += r.collisions_ch;
        s.constraint_violations += r.constraint_violations();
        s.violation_cases += r.constraint_violations() > 0 ? 1 : 0;
        s.fallbacks += r.fallbacks;
        s.tube_flags += r.tube_flags;
        s.min_gap = std::min(s.min_gap, r.min_gap_pc);
        s.min_ttc = std::min(s.min_ttc, r.min_ttc);
        cert += r.decision_ms_mean;
        if (std::isfinite(r.mean_abs_rl_correction)) {  // every step of such a case has an RL action
          corr += r.mean_abs_rl_correction * r.steps;
          corr_above += r.frac_rl_correction_above * r.steps;
          corr_steps += r.steps;
          corr_p95 += r.p95_abs_rl_correction;
          ++n_corr;
        }
        s.cert_ms_max = std::max(s.cert_ms_max, r.decision_ms_max);
      }
      if (s.cases == 0) continue;
      s.mean = sum / s.cases;
      s.std_dev = std::sqrt(std::max(0.0, sum2 / s.cases - s.mean * s.mean));
      s.mean_steady = n_steady > 0 ? steady / n_steady : kNaN;
      s.mean_cav = cav / s.cases;
      s.mean_hdv = hdv / s.cases;
      s.cert_ms_mean = cert / s.cases;
      s.rl_correction_mean = corr_steps > 0 ? corr / corr_steps : kNaN;
      s.rl_correction_frac_above = corr_steps > 0 ? corr_above / corr_steps : kNaN;
      s.rl_correction_p95 = n_corr > 0 ? corr_p95 / n_corr : kNaN;
      out.push_back(s);
    }
  }
  return out;
}

void WriteSummaryCsv(const std::vector<ControllerSummary>& rows, const std::string& path) {
  std::ostringstream o;
  o << "controller,scenario,d0_m,cases,least_kj_per_km,most_kj_per_km,mean_kj_per_km,std_kj_per_km,"
       "mean_steady_kj_per_km,mean_cav_kj_per_km,mean_hdv_kj_per_km,collision_steps,collision_cases,"
       "collision_ch_steps,constraint_violations,violation_cases,fallbacks,tube_flags,min_gap_m,min_ttc_s,"
       "mean_abs_rl_correction,p95_abs_rl_correction,frac_rl_correction_above_0.1\n";
  for (const auto& r : rows)
    o << r.controller << "," << r.scenario << "," << FormatNumber(r.d0, kDataNumber) << "," << r.cases << ","
      << FormatNumber(r.least, kDataNumber) << "," << FormatNumber(r.most, kDataNumber) << ","
      << FormatNumber(r.mean, kDataNumber) << "," << FormatNumber(r.std_dev, kDataNumber) << ","
      << FormatNumber(r.mean_steady, kDataNumber) << "," << FormatNumber(r.mean_cav, kDataNumber) << ","
      << FormatNumber(r.mean_hdv, kDataNumber) << "," << r.collision_steps << "," << r.collision_cases << ","
      << r.collision_ch_steps << "," << r.constraint_violations << "," << r.violation_cases << "," << r.fallbacks << ","
      << r.tube_flags << "," << FormatNumber(r.min_gap, kDataNumber) << "," << FormatNumber(r.min_ttc, kDataNumber)
      << "," << FormatNumber(r.rl_correction_mean, kDataNumber) << "," << FormatNumber(r.rl_correction_p95, kDataNumber)
      << "," << FormatNumber(r.rl_correction_frac_above, kDataNumber) << "\n";
  WriteFileAtomically(path, o.str());
}

void WriteSummaryMarkdown(const EvaluationResult& result, const std::vector<ControllerSummary>& rows,
                          const ExperimentConfig& config, const std::string& path) {
  const EvalConfig& e = config.eval;
  const auto& cs = result.cases;
  std::ostringstream o;
  o << "# Evaluation `" << config.name << "` (protocol `" << cs.protocol << "`)\n\n";
  o << "- Leader: " << cs.leader_description << "\n";
  o << "- Cases: " << cs.cases.size();
  if (!cs.calibration.empty())
    o << " drivers (IDM T calibrated to " << cs.calibration.size() << " NGSIM pairs of `" << e.calibration_file
      << "`; " << cs.calibrated_in_range << " with T in [" << e.time_headway_min << ", " << e.time_headway_max
      << "] s" << (e.max_cases > 0 ? ", evenly spaced subset" : "") << ")";
  o << "; "
    << (e.start == EvalStart::kRecordedFollower ? std::string("CAV starts from the recorded follower's gap and speed")
                                                : "s_pc(0) = " + FormatNumber(e.gap_pc, Decimals(1, kTable)) + " m")
    << "; HDV and PV noise " << (config.world.disturbance.enabled ? "on" : "off") << "; case i uses seed " << e.seed
    << " + i for every controller (paired comparison)\n";
  o << "- Episode length: "
    << (e.episode_steps > 0 ? std::to_string(e.episode_steps) + " steps" : std::string("each leader's length"))
    << (cs.protocol == EvalProtocol::kPaper ? "" : " (never beyond the recorded leader)")
    << ", tau = " << config.world.dynamics.tau << " s, MPC horizon N = " << config.mpc.horizon
    << ", certification objective `" << ChoiceText(config.mpc.objective) << "`\n";
  if (std::any_of(result.controllers.begin(), result.controllers.end(), [](const ControllerSpec& c) { return !c.policy.empty(); })) {
    o << "- Policies:";
    for (const auto& c : result.controllers)
      if (!c.policy.empty()) o << " `" << c.label << "` = `" << c.policy << "`";
    o << "\n";
  }
  o << "- Run: " << result.rows.size() << " episodes, " << result.steps << " steps on " << result.ranks << " rank(s) x "
    << result.threads << " threads in " << FormatNumber(result.wall_time_s, Decimals(1, kTable))
    << " s (calibration / case construction " << FormatNumber(result.calibration_time_s, Decimals(1, kTable)) << " s)";
  if (result.rank_work_s.size() > 1) {
    o << "; each rank's share:";
    for (std::size_t n : result.rank_jobs) o << " " << n;
    o << " jobs in";
    for (double t : result.rank_work_s) o << " " << FormatNumber(t, Decimals(1, kTable));
    o << " s (busy";
    for (double t : result.rank_busy_s) o << " " << FormatNumber(t, Decimals(1, kTable));
    o << " s, CPU";
    for (double t : result.rank_cpu_s) o << " " << FormatNumber(t, Decimals(1, kTable));
    o << " s)";
  }
  o << "\n\n";

  o << "## Holistic energy consumption (paper Table IV layout), kJ/km\n\n";
  o << "| controller | scenario | d0 (m) | cases | least | most | mean | std | mean after " << e.transient_s
    << " s | mean CAV | mean HDV | paper least / most / mean |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::string paper = "";
    for (const auto& p : PaperTableIv())
      if (p.controller == r.controller)
        paper = FormatNumber(p.least, Decimals(2, kTable)) + " / " + FormatNumber(p.most, Decimals(2, kTable)) + " / " +
                FormatNumber(p.mean, Decimals(2, kTable));
    o << "| " << r.controller << " | " << r.scenario << " | " << FormatNumber(r.d0, Decimals(1, kTable)) << " | "
      << r.cases << " | " << FormatNumber(r.least, Decimals(2, kTable)) << " | "
      << FormatNumber(r.most, Decimals(2, kTable)) << " | " << FormatNumber(r.mean, Decimals(2, kTable)) << " | "
      << FormatNumber(r.std_dev, Decimals(2, kTable)) << " | " << FormatNumber(r.mean_steady, Decimals(2, kTable))
      << " | " << FormatNumber(r.mean_cav, Decimals(2, kTable)) << " | "
      << FormatNumber(r.mean_hdv, Decimals(2, kTable)) << " | " << paper << " |\n";
  }
  o << "\n";

  // Improvements over rmpc (the paper: rmpc_rl 10.88 % below rmpc) and over a human in the
  // CAV slot (idm_c), whole episode and steady state side by side.
  bool header = false;
  for (double d0 : result.standstill_distances) {
    const ControllerSummary* base = Find(rows, controller_names::kRmpc, d0);
    const ControllerSummary* human = Find(rows, "idm_c", d0);
    if (!base && !human) continue;
    for (const auto& r : rows) {
      if (r.d0 != d0 || r.scenario == WorldScenario::kA) continue;  // A: HDV only
      if (!header) {
        o << "## Mean holistic consumption relative to `rmpc` and `idm_c` (whole episode / after " << e.transient_s
          << " s)\n\n| controller | d0 (m) | below rmpc (%) | below rmpc after " << e.transient_s
          << " s (%) | below idm_c (%) | below idm_c after " << e.transient_s << " s (%) |\n|---|---|---|---|---|---|\n";
        header = true;
      }
      auto below = [&](const ControllerSummary* b, bool steady) {
        if (!b || b == &r) return std::string("–");
        return FormatNumber(
            steady ? ImprovementPercent(b->mean_steady, r.mean_steady) : ImprovementPercent(b->mean, r.mean),
            Decimals(2, kTable));
      };
      o << "| " << r.controller << " | " << FormatNumber(d0, Decimals(1, kTable)) << " | " << below(base, false)
        << (r.controller == controller_names::kRmpcRl && base ? " (paper: 10.88)" : "") << " | " << below(base, true)
        << " | " << below(human, false) << " | " << below(human, true) << " |\n";
    }
  }
  if (header) o << "\n";
  // The recorded human follower of each event (per_event): the CAV's own consumption against
  // the follower's through the same EV model (A: the simulated HDV in that slot).
  if (std::any_of(result.rows.begin(), result.rows.end(),
                  [](const CaseResult& r) { return std::isfinite(r.recorded_follower_kj_per_km); })) {
    o << "## Against the recorded human follower, kJ/km of the vehicle in the follower (CAV) slot\n\n"
      << "The recorded follower's speeds are resampled to tau = " << config.world.dynamics.tau
      << " s by linear interpolation (as the leaders) and differentiated as forward differences over tau, the same "
         "integration as every simulated vehicle; cases without a record are left out. Scenario A: the simulated "
         "IDM driver in that slot.\n\n| controller | d0 (m) | cases | mean | recorded follower | below it (%) | mean after "
      << e.transient_s << " s | recorded after " << e.transient_s << " s | below it (%) |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& spec : result.controllers)
      for (double d0 : result.standstill_distances) {
        double own = 0.0, rec = 0.0, own_s = 0.0, rec_s = 0.0;
        int n = 0, n_s = 0;
        for (const auto& r : result.rows) {
          if (r.controller != spec.label || r.d0 != d0 || !std::isfinite(r.recorded_follower_kj_per_km)) continue;
          const bool a = r.scenario == WorldScenario::kA;
          own += a ? r.hdv_kj_per_km : r.cav_kj_per_km;
          rec += r.recorded_follower_kj_per_km;
          ++n;
          const double steady = a ? r.hdv_kj_per_km_steady : r.cav_kj_per_km_steady;
          if (std::isfinite(steady) && std::isfinite(r.recorded_follower_kj_per_km_steady)) {
            own_s += steady;
            rec_s += r.recorded_follower_kj_per_km_steady;
            ++n_s;
          }
        }
        if (n == 0) continue;
        o << "| " << spec.label << " | " << FormatNumber(d0, Decimals(1, kTable)) << " | " << n << " | "
          << FormatNumber(own / n, Decimals(2, kTable)) << " | " << FormatNumber(rec / n, Decimals(2, kTable)) << " | "
          << FormatNumber(ImprovementPercent(rec / n, own / n), Decimals(2, kTable)) << " | "
          << (n_s > 0 ? FormatNumber(own_s / n_s, Decimals(2, kTable)) + " | " +
                            FormatNumber(rec_s / n_s, Decimals(2, kTable)) + " | " +
                            FormatNumber(ImprovementPercent(rec_s / n_s, own_s / n_s), Decimals(2, kTable))
                      : std::string("– | – | –"))
          << " |\n";
      }
    o << "\n";
  }
  for (double d0 : result.standstill_distances) {
    const ControllerSummary* a = Find(rows, controller_names::kRmpcRl, d0);
    const ControllerSummary* b = Find(rows, controller_names::kRl, d0);
    if (a && b)
      o << "`rmpc_rl` vs `rl` (d0 = " << FormatNumber(d0, Decimals(1, kTable)) << " m): mean holistic differs by "
        << FormatNumber(100.0 * (a->mean - b->mean) / b->mean, Decimals(2, kTable)) << " % (after " << e.transient_s
        << " s: " << FormatNumber(100.0 * (a->mean_steady - b->mean_steady) / b->mean_steady, Decimals(2, kTable))
        << " %; paper: −0.84 %; the issue asks |·| ≤ 2 %)\n\n";
  }

  if (std::any_of(rows.begin(), rows.end(), [](const ControllerSummary& r) { return std::isfinite(r.rl_correction_mean); })) {
    o << "## Intervention: |u_s − u_L| (certified input vs the RL action), objective `"
      << ChoiceText(config.mpc.objective)
      << "`\n\n| controller | d0 (m) | mean (m/s²) | p95 (m/s², mean over cases) | steps above "
      << kInterventionThreshold << " m/s² |\n|---|---|---|---|---|\n";
    for (const auto& r : rows)
      if (std::isfinite(r.rl_correction_mean))
        o << "| " << r.controller << " | " << FormatNumber(r.d0, Decimals(1, kTable)) << " | "
          << FormatNumber(r.rl_correction_mean, Decimals(3, kTable)) << " | "
          << FormatNumber(r.rl_correction_p95, Decimals(3, kTable)) << " | "
          << FormatNumber(100.0 * r.rl_correction_frac_above, Decimals(1, kTable)) << " % |\n";
    o << "\n";
  }

  o << "## Safety\n\n";
  o << "| controller | d0 (m) | collision steps (cases) | CAV–HDV collision steps | constraint violations (cases) | "
       "fallbacks | tube-monitor flags | min gap (m) | min TTC (s) | decision ms mean / max |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    o << "| " << r.controller << " | " << FormatNumber(r.d0, Decimals(1, kTable)) << " | " << r.collision_steps << " ("
      << r.collision_cases << ") | " << r.collision_ch_steps << " | " << r.constraint_violations << " ("
      << r.violation_cases << ") | " << r.fallbacks << " | " << r.tube_flags << " | "
      << FormatNumber(r.min_gap, Decimals(2, kTable)) << " | " << FormatNumber(r.min_ttc, Decimals(2, kTable)) << " | "
      << FormatNumber(r.cert_ms_mean, Decimals(3, kTable)) << " / " << FormatNumber(r.cert_ms_max, Decimals(3, kTable))
      << " |\n";
  o << "\n";
  if (std::any_of(rows.begin(), rows.end(), [](const ControllerSummary& r) { return r.scenario == WorldScenario::kA; }))
    o << "Scenario A has no CAV: its gaps, collisions and \"violations\" are those of the human HDV behind the PV "
         "(x = PV–HDV state checked against X, for reference only; a human is not bound by X or U), and its "
         "holistic figure is the HDV's consumption alone — compare it with the other rows' HDV column.\n\n";
  if (result.standstill_distances.size() > 1) {
    o << "Collisions side by side (PV–CAV gap ≤ " << config.world.dynamics.collision_gap
      << " m; d0 = 0 is the paper's spacing policy, whose constraint x1 ≥ " << config.mpc.x1_min
      << " allows a negative gap below " << -config.mpc.x1_min / std::max(1e-9, config.world.dynamics.headway)
      << " m/s):\n\n| controller |";
    for (double d0 : result.standstill_distances) o << " d0 = " << FormatNumber(d0, Decimals(1, kTable)) << " m |";
    o << "\n|---|";
    for (std::size_t i = 0; i < result.standstill_distances.size(); ++i) o << "---|";
    o << "\n";
    for (const auto& spec : result.controllers) {
      o << "| " << spec.label << " |";
      for (double d0 : result.standstill_distances) {
        const ControllerSummary* r = Find(rows, spec.label, d0);
        o << " " << (r ? std::to_string(r->collision_steps) + " steps in " + std::to_string(r->collision_cases) +
                             " cases, " + std::to_string(r->constraint_violations) + " violations"
                       : std::string("–"))
          << " |";
      }
      o << "\n";
    }
    o << "\n";
  }
  // Per leader (drive cycles, platoons): collisions and violations at each d0, side by side.
  if (cs.protocol == EvalProtocol::kLeaders) {
    std::vector<std::string> leaders;
    for (const auto& r : result.rows)
      if (std::find(leaders.begin(), leaders.end(), r.leader) == leaders.end()) leaders.push_back(r.leader);
    o << "Per leader: collision steps / constraint violations / min gap (m) over its cases, each d0:\n\n"
      << "| leader | controller |";
    for (double d0 : result.standstill_distances) o << " d0 = " << FormatNumber(d0, Decimals(1, kTable)) << " m |";
    o << " mean holistic kJ/km (d0 = " << FormatNumber(result.standstill_distances.back(), Decimals(1, kTable))
      << " m) | after " << e.transient_s << " s |\n|---|---|";
    for (std::size_t i = 0; i <= result.standstill_distances.size() + 1; ++i) o << "---|";
    o << "\n";
    for (const auto& leader : leaders) {
      for (const auto& spec : result.controllers) {
        o << "| " << leader << " | " << spec.label << " |";
        double mean = 0.0, mean_steady = 0.0;
        for (double d0 : result.standstill_distances) {
          int coll = 0, viol = 0, n = 0, n_steady = 0;
          double gap = std::numeric_limits<double>::infinity(), sum = 0.0, sum_steady = 0.0;
          for (const auto& r : result.rows) {
            if (r.leader != leader || r.controller != spec.label || r.d0 != d0) continue;
            coll += r.collisions;
            viol += r.constraint_violations();
            gap = std::min(gap, r.min_gap_pc);
            sum += r.holistic_kj_per_km;
            ++n;
            if (std::isfinite(r.holistic_kj_per_km_steady)) {
              sum_steady += r.holistic_kj_per_km_steady;
              ++n_steady;
            }
          }
          mean = n > 0 ? sum / n : kNaN;
          mean_steady = n_steady > 0 ? sum_steady / n_steady : kNaN;
          o << " " << coll << " / " << viol << " / " << FormatNumber(gap, Decimals(2, kTable)) << " |";
        }
        o << " " << FormatNumber(mean, Decimals(2, kTable)) << " | " << FormatNumber(mean_steady, Decimals(2, kTable))
          << " |\n";
      }
    }
    o << "\n";
  }
  o << "## Initial transient (steady state)\n\n";
  if (e.start == EvalStart::kRecordedFollower)
    o << "Every case starts from the recorded follower's gap and speed at the event's start (eval.start = "
         "recorded_follower); the rest of the transient is the controller's own.";
  else
    o << "Every case starts at s_pc(0) = " << e.gap_pc << " m with v_c(0) = v_p(0) − "
      << config.world.initial.speed_diff_pc
      << " m/s, which is not the controllers' equilibrium spacing; the first seconds are spent closing or opening the "
         "gap.";
  o << " The main columns integrate the whole episode (as the paper does); the column \"mean after "
    << e.transient_s
    << " s\" drops the first " << e.transient_s
    << " s (energy and distance both from that point), so that short events (per-event protocol: 15–50 s) are not "
       "dominated by the start. Cases not longer than that have no such value.\n";
  WriteFileAtomically(path, o.str());
}

std::vector<ControllerSummary> WriteEvaluationSummaries(const EvaluationResult& result,
                                                        const ExperimentConfig& config, const std::string& out_dir) {
  const auto summary = SummariseCases(result.rows, result.controllers, result.standstill_distances);
  WriteSummaryCsv(summary, out_dir + "/summary.csv");
  WriteSummaryMarkdown(result, summary, config, out_dir + "/summary.md");
  return summary;
}

}  // namespace ecodrive
