#pragma once
/// @file The paper's Table IV from cases.csv rows: per controller (and d0) the least, most
/// and mean holistic kJ/km, safety counts, and the improvement of `rmpc_rl` over `rmpc`.

#include <string>
#include <vector>

#include "lib/evaluate/evaluation.h"

namespace ecodrive {

/// One Table IV row: one controller at one standstill distance.
struct ControllerSummary {
  std::string controller;
  WorldScenario scenario = WorldScenario::kC;
  double d0 = 0.0;
  int cases = 0;
  double least = 0.0, most = 0.0, mean = 0.0;  ///< holistic kJ/km over the cases
  double std_dev = 0.0;                        ///< population standard deviation, kJ/km
  double mean_steady = 0.0;  ///< mean holistic kJ/km without the initial transient (NaN if none)
  double mean_cav = 0.0, mean_hdv = 0.0;       ///< kJ/km (A: CAV NaN)
  int collision_steps = 0, collision_cases = 0;        ///< PV–CAV (A: PV–HDV)
  int collision_ch_steps = 0;
  int constraint_violations = 0, violation_cases = 0;
  int fallbacks = 0, tube_flags = 0;
  double min_gap = 0.0, min_ttc = 0.0;         ///< over all cases, m / s
  double cert_ms_mean = 0.0, cert_ms_max = 0.0;  ///< mean over cases of the case mean; max of maxima
  /// |u_s − u_L| (NaN: no RL action): mean over all steps, the cases' p95 averaged over
  /// cases, share of all steps above kInterventionThreshold
  double rl_correction_mean = 0.0, rl_correction_p95 = 0.0, rl_correction_frac_above = 0.0;
};

/// The paper's Table IV values (SPEC §10), for the comparison column.
struct PaperReference {
  std::string controller;
  double least, most, mean;
};
const std::vector<PaperReference>& PaperTableIv();

/// One row per (controller in `controllers` order, d0 in `d0s` order) that has cases.
std::vector<ControllerSummary> SummariseCases(const std::vector<CaseResult>& rows,
                                              const std::vector<ControllerSpec>& controllers,
                                              const std::vector<double>& d0s);

/// (mean(base) − mean(other)) / mean(base) × 100: how much lower `other` is, in percent.
double ImprovementPercent(double base_mean, double other_mean);

/// Writes summary.csv (one row per ControllerSummary).
void WriteSummaryCsv(const std::vector<ControllerSummary>& rows, const std::string& path);

/// Writes summary.md: protocol, leader, cases, Table IV, improvements, safety, timing,
/// the paper's numbers beside ours, and how the initial transient is handled.
void WriteSummaryMarkdown(const EvaluationResult& result, const std::vector<ControllerSummary>& rows,
                          const ExperimentConfig& config, const std::string& path);

/// Summarises `result` and writes OUT_DIR/summary.csv and OUT_DIR/summary.md; returns the rows.
std::vector<ControllerSummary> WriteEvaluationSummaries(const EvaluationResult& result,
                                                        const ExperimentConfig& config, const std::string& out_dir);

}  // namespace ecodrive
