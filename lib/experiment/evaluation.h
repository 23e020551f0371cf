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
#include "lib/experiment/episode_runner.h"
#include "lib/experiment/evaluation_cases.h"

namespace ecodrive {

struct TubeSets;
namespace distributed {
class Communicator;
}

/// Parses eval.controllers with `policies` (config eval.policies first, then these; later ones
/// win) by the one controller-spec parser (ConfigError for any bad spec).
std::vector<ControllerSpec> ParseControllerSpecs(const ExperimentConfig& config,
                                                 const std::vector<std::string>& policies = {});

/// Metrics of one case run by one controller (one cases.csv row). kJ/km = J/m (SPEC §4).
struct CaseResult {
  int case_index = 0;
  std::string case_name;
  std::string leader;      ///< EvaluationCase::leader
  std::string controller;  ///< ControllerSpec::label
  std::string scenario;
  double d0 = 0.0;         ///< standstill distance of this run, m
  int event_id = -1;
  double time_headway = 0.0;  ///< HDV's T, s
  int steps = 0;              ///< steps actually run
  std::uint64_t seed = 0;
  double cav_kj_per_km = 0.0, hdv_kj_per_km = 0.0, holistic_kj_per_km = 0.0;  ///< whole episode (A: CAV NaN)
  /// The same without the first transient_s seconds (NaN if the case is not longer).
  double cav_kj_per_km_steady = 0.0, hdv_kj_per_km_steady = 0.0, holistic_kj_per_km_steady = 0.0;
  double min_gap_pc = 0.0;   ///< min PV–CAV gap (A: PV–HDV), m, over k = 0..N
  double min_gap_ch = 0.0;   ///< min CAV–HDV gap (A: NaN), m
  double min_ttc = 0.0;      ///< min over k of gap/closing speed behind the PV (inf: never closing), s
  int state_violations = 0;  ///< steps k = 1..N with x(k) ∉ X
  int input_violations = 0;  ///< steps with the applied u_c ∉ U (A: not checked)
  int collisions = 0;        ///< steps with the PV–CAV gap ≤ collision_gap (A: PV–HDV)
  int collisions_ch = 0;     ///< steps with the CAV–HDV gap ≤ collision_gap
  int fallbacks = 0;         ///< steps whose status is neither "certified" nor "ok" (uncertified)
  /// fallbacks by status: shifted plan, brake backup, linear feedback or infeasible (the
  /// paper's backup), invalid input
  int fallbacks_shifted_plan = 0, fallbacks_backup_brake = 0, fallbacks_linear_feedback = 0,
      fallbacks_invalid_input = 0;
  int tube_flags = 0;        ///< steps with w(k) ∉ W (B/C; realised u, ā_p(0|k) as predicted)
  double max_w_excess = 0.0; ///< max ‖w‖∞ − c_w, m or m/s (NaN for A)
  /// certified steps with w(k) ∈ W whose x(k+1) ∉ X: what the tube's guarantee forbids
  int violations_certified_in_W = 0;
  /// (A3) steps whose newly previewed stage was below −mpc.terminal_leader_decel
  int preview_flags = 0;
  /// (A2) steps whose ā_p(0|k) missed the leader's a_p(k) by more than the stated
  /// world.disturbance.prediction_bound (the tube's assumption on the prediction)
  int prediction_error_flags = 0;
  /// mean of gap_pc(k)/v_c(k) over the steps with v_c ≥ 1 m/s (the reward's time gap), s
  double mean_time_gap_s = 0.0;
  double max_speed_c = 0.0;  ///< the CAV's highest speed (A: the HDV's), m/s
  /// time at a speed above mpc.speed_limit (0 when it is 0: no limit), s
  double time_above_speed_limit_s = 0.0;
  /// Controller time per step (certification), ms: wall time, in timing.csv, not cases.csv.
  double decision_ms_mean = 0.0, decision_ms_max = 0.0;
  /// |u_s − u_RL| over steps with an RL action (NaN: none): mean, 95th percentile (m/s²) and
  /// share of steps above kInterventionThreshold (lib/loop/step_tally.h)
  double mean_abs_rl_correction = 0.0, p95_abs_rl_correction = 0.0, frac_rl_correction_above = 0.0;
  double mean_abs_T_error = 0.0;        ///< mean |T̂ − T|, s
  double final_T_hat = 0.0;             ///< s
  /// per_event: the recorded human follower's own kJ/km over the same steps, whole and
  /// steady (EvaluationCase; the same for every controller of the case); NaN otherwise
  double recorded_follower_kj_per_km = 0.0, recorded_follower_kj_per_km_steady = 0.0;

  int constraint_violations() const { return state_violations + input_violations; }
  /// Column names of cases.csv, and one row's values as text (same order): every
  /// deterministic field (the wall times are in timing.csv).
  static std::vector<std::string> Columns();
  std::vector<std::string> Values() const;
};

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

/// A number as written in the CSV files: 10 significant digits, "nan", "inf", "-inf".
std::string CsvNumber(double v);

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
