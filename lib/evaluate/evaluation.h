#pragma once
/// @file `ecodrive evaluate`: every case × every controller (× every d0), on a thread pool,
/// with per-case metrics (cases.csv), trajectories of named cases and the tube sets.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lib/config/experiment_config.h"
#include "lib/control/controller_spec.h"
#include "lib/evaluate/case_result.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/evaluate/evaluation_cases.h"

namespace ecodrive {

struct TubeSets;
namespace distributed {
class Communicator;
}

/// Parses eval.controllers with `policies` (config eval.policies first, then these; later ones
/// win) by the one controller-spec parser (ConfigError for any bad spec).
std::vector<ControllerSpec> ParseControllerSpecs(const ExperimentConfig& config,
                                                 const std::vector<std::string>& policies = {});

/// What the metrics of one episode need besides the trace.
struct CaseMetricContext {
  const ExperimentConfig* config = nullptr;  ///< the run's config (scenario, d0, X, U, τ)
  const TubeSets* sets = nullptr;            ///< for the tube monitor (nullptr: no check)
  double transient_s = 0.0;
};

/// Metrics of a finished episode: `trace` from RunEpisode, `x_final` = x(N) and `final_state`
/// (the world's state after the last step), `ap0[k]` = ā_p(0|k) (may be empty: a_p(k)).
/// Gaps, collisions and TTC are computed here from the positions (k = 0..N), not taken from
/// the world's summary; energies are the summary's.
CaseResult ComputeCaseMetrics(const EpisodeTrace& trace, const Eigen::Vector2d& x_final,
                              const PhysicalState& final_state, const std::vector<double>& ap0,
                              const CaseMetricContext& context);

struct EvaluationOptions {
  std::string out_dir;                 ///< created if needed; cases.csv etc. go here
  std::vector<std::string> policies;   ///< "LABEL=path", added to eval.policies
  std::ostream* log = nullptr;         ///< notes (calibration, cases, timing)
  std::ostream* progress = nullptr;    ///< progress bar (nullptr: none)
  bool live_progress = false;
  bool write_trajectories = true;      ///< for the cases nearest eval.trajectory_time_headways
  /// The ranks sharing this evaluation (nullptr: this process alone). Rank 0 hands the jobs
  /// out on demand, longest first (LongestJobsFirst); the rows are gathered on every rank;
  /// rank 0 writes the files.
  distributed::Communicator* communicator = nullptr;
};

struct EvaluationResult {
  EvaluationCaseSet cases;
  std::vector<ControllerSpec> controllers;
  std::vector<double> standstill_distances;  ///< the d0 values run
  /// Rows in (case, controller, d0) order — the order of cases.csv.
  std::vector<CaseResult> rows;
  double wall_time_s = 0.0;  ///< running the cases (without calibration)
  double calibration_time_s = 0.0;
  int threads = 1;           ///< per rank
  int ranks = 1;
  std::vector<int> row_ranks;  ///< the rank that ran each row
  std::vector<double> rank_work_s;  ///< each rank's wall time until it ran out of jobs, s
  std::vector<double> rank_cpu_s;   ///< each rank's CPU time for its share (all threads), s
  std::vector<double> rank_busy_s;  ///< each rank's wall time inside its jobs (summed over threads), s
  std::vector<std::size_t> rank_jobs;  ///< how many jobs each rank ran
  std::int64_t steps = 0;    ///< simulated steps in total
};

/// The order in which the jobs are handed out: by episode length (`job_steps`), longest
/// first, ties in job order (case-major), so the last jobs to finish are short.
std::vector<std::size_t> LongestJobsFirst(const std::vector<int>& job_steps);

/// Runs the evaluation `config.eval` describes and writes OUT/cases.csv, OUT/timing.csv,
/// OUT/trajectories/*.csv, OUT/tube_sets.json (the safety room's format), OUT/calibration.csv (cache) and
/// OUT/config.yaml. Each (case, controller, d0) job builds its own single-env world seeded
/// with the case seed, so results do not depend on the thread count.
EvaluationResult RunEvaluation(const ExperimentConfig& config, const EvaluationOptions& options);

/// Writes rows as CSV (CaseResult::Columns()).
void WriteCasesCsv(const std::vector<CaseResult>& rows, const std::string& path);

/// Writes the wall-time columns: case, controller, d0_m, rank, cert_ms_mean, cert_ms_max
/// (one row per cases.csv row, same order). They differ between any two runs.
void WriteTimingCsv(const EvaluationResult& result, const std::string& path);

}  // namespace ecodrive
