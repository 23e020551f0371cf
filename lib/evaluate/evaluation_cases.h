#pragma once
/// @file The evaluation cases of `ecodrive evaluate` (issue 5): the paper protocol (one
/// fixed leader, one case per calibrated NGSIM driver), the per-event protocol (each event's
/// own leader and T) and the leaders protocol (drive cycles / platoon leaders × given T).

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/world/idm_calibration.h"
#include "lib/world/leader_profile.h"

namespace ecodrive {

/// One evaluation case: a leader profile, a human driver (T) and a seed. Every controller
/// runs the same case with the same seed (common random numbers: identical PV noise and HDV
/// noise draws), so controllers are compared on paired samples.
struct EvaluationCase {
  int index = 0;             ///< 0..n−1, the order of cases.csv
  std::string name;          ///< e.g. "event_156", "nycc_T1.20"
  std::string leader;        ///< the leader profile's short name, e.g. "stitched_ngsim", "nycc", "platoons_2"
  int event_id = -1;         ///< calibration event the driver comes from (−1: none)
  int profile_index = 0;     ///< into EvaluationCaseSet::pool
  double time_headway = 0.0; ///< the HDV's IDM T, s
  double fit_rmse = 0.0;     ///< spacing RMSE of the calibration, m (NaN: not calibrated)
  int steps = 0;             ///< episode length, steps of τ
  std::uint64_t seed = 0;    ///< world seed of the case
  /// eval.start = recorded_follower: s_pc(0) and v_c(0) of the recorded follower (NaN:
  /// eval.gap_pc and world.initial)
  double gap_pc0 = std::numeric_limits<double>::quiet_NaN();
  double speed_c0 = std::numeric_limits<double>::quiet_NaN();
  /// per_event: the recorded follower's own consumption over the case's steps, whole and
  /// after eval.transient_s (recorded_follower.h); NaN otherwise
  double recorded_follower_kj_per_km = std::numeric_limits<double>::quiet_NaN();
  double recorded_follower_kj_per_km_steady = std::numeric_limits<double>::quiet_NaN();
  double recorded_follower_kj_per_km_steady_kinetic_neutral = std::numeric_limits<double>::quiet_NaN();
};

/// All cases of one evaluation and what they were built from.
struct EvaluationCaseSet {
  EvalProtocol protocol = EvalProtocol::kPaper;
  std::string leader_description;  ///< which leader(s), for the report
  LeaderPoolPtr pool;
  std::vector<EvaluationCase> cases;
  /// Every calibrated pair (in and out of the accepted T range); empty for `leaders`.
  std::vector<IdmCalibrationResult> calibration;
  int calibrated_in_range = 0;  ///< pairs with T in [time_headway_min, time_headway_max]
};

/// Calibrates the IDM T of every pair of `pairs_file` (the world room's CalibrateIdmCases),
/// or reads the result from `cache_path` when that file exists and was written for the
/// same data file (its FNV-1a content hash), IDM parameters and calibration options. Writes the cache
/// when it had to calibrate (cache_path empty: no cache).
std::vector<IdmCalibrationResult> CalibrateOrLoad(const std::string& pairs_file, const IdmConfig& idm,
                                                  const IdmCalibrationOptions& options,
                                                  const std::string& cache_path, std::ostream* log = nullptr);

/// Writes / reads the calibration table (CSV with a `# key` first line and a
/// `# rows=N fnv1a64=H` last line over everything above it; doubles in 17 significant
/// digits so that reading back is exact). Read throws std::runtime_error on a malformed row.
void WriteCalibrationCsv(const std::vector<IdmCalibrationResult>& results, const std::string& key,
                         const std::string& path);
/// Returns false (and leaves `out` empty) when the file is absent, its key differs, or its
/// last line does not match the rows (truncated or edited: a stale cache).
bool ReadCalibrationCsv(const std::string& path, const std::string& key, std::vector<IdmCalibrationResult>* out);


/// The cases `config.eval` describes (paths relative to ResolveDataDir(config)). `cache_dir`
/// (may be empty) holds calibration.csv between runs.
EvaluationCaseSet BuildEvaluationCases(const ExperimentConfig& config, const std::string& cache_dir,
                                       std::ostream* log = nullptr);

/// Indices of an evenly spaced subset of m of n items (i·n/m, i < m); all when m ≤ 0 or m ≥ n.
std::vector<int> EvenlySpacedSubset(int n, int m);

}  // namespace ecodrive
