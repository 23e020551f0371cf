#pragma once
/// @file What one closed-loop step did to one lane (StepRecord) and the counters of a run of
/// steps (StepTally): defined once, read by every output (the trainer's metrics.csv, the
/// evaluation's cases.csv, the co-simulation's cases.csv, the Python VecEnv's info).

#include <iosfwd>
#include <limits>
#include <optional>
#include <vector>

#include "lib/control/controller.h"

namespace ecodrive {

/// A step whose |u_s − u_L| exceeds this (m/s²) counts as an intervention: the certifier
/// changed the proposed action by more than a rounding or a solver tolerance would.
constexpr double kInterventionThreshold = 0.1;

/// One lane's step k: the decision and what the transition k → k+1 showed. An aggregate: the
/// decision's five members come first (DecisionOf builds it so).
struct StepRecord {
  /// The proposed action u_L (the learner's, or the controller a certifier wraps), m/s²;
  /// NaN: the controller proposes none (an uncertified model-based controller).
  double u_L = std::numeric_limits<double>::quiet_NaN();
  double u_s = 0.0;  ///< the input sent to the world (certified u_s, or the controller's u), m/s²
  std::optional<CertificationStatus> status;  ///< the certifier's status; none: not certified
  bool preview_beyond_bound = false;  ///< the newly previewed stage broke its bound (A3)
  double certify_ms = 0.0;            ///< time spent certifying, ms
  // The transition; a world that cannot judge one (SUMO after a leader change) says judged = false.
  bool judged = true;          ///< x(k) → x(k+1) is a transition of the same car-following pair
  bool x_in_X = true;          ///< x(k) ∈ X
  bool x_next_in_X = true;     ///< x(k+1) ∈ X
  bool u_applied_in_U = true;  ///< the realised input (after the stop clamp) ∈ U
  std::optional<bool> w_in_W = std::nullopt;  ///< the tube monitor's verdict on the realised w (none: not monitored)
  bool prediction_error = false;  ///< |ā_p(0|k) − a_p(k)| > world.disturbance.prediction_bound (A2)

  /// |u_s − u_L| (NaN without u_L).
  double Correction() const;
  /// |u_s − u_L| > kInterventionThreshold.
  bool Intervened() const;
  /// x(k+1) ∉ X or the realised u ∉ U (a judged transition).
  bool Violation() const { return judged && (!x_next_in_X || !u_applied_in_U); }
  /// The tube monitor saw w ∉ W (a judged transition).
  bool TubeFlag() const { return judged && w_in_W && !*w_in_W; }
};

/// |u_s − u_L| over steps with a u_L: mean and 95th percentile, share above the threshold.
struct InterventionStats {
  int steps = 0;  ///< steps with a u_L
  double mean = std::numeric_limits<double>::quiet_NaN();        ///< mean |u_s − u_L|, m/s²
  double p95 = std::numeric_limits<double>::quiet_NaN();         ///< 95th percentile, m/s²
  double frac_above = std::numeric_limits<double>::quiet_NaN();  ///< share of steps > kInterventionThreshold
};

/// From |u_s − u_L| per step; non-finite entries (steps without a u_L) are skipped, no finite
/// entry gives NaN statistics. The percentile interpolates linearly between order statistics
/// (position 0.95 (n − 1), numpy's default).
InterventionStats SummariseInterventions(std::vector<double> abs_corrections);

/// The counters of a run of steps of one lane (an episode, a case, a CAV's drive).
struct StepTally {
  int steps = 0;
  int violation_steps = 0;    ///< judged steps with x(k+1) ∉ X or the realised u ∉ U
  int state_violations = 0;   ///< judged steps with x(k+1) ∉ X
  int exits_from_X = 0;       ///< judged steps from x(k) ∈ X to x(k+1) ∉ X
  int input_violations = 0;   ///< steps whose realised u ∉ U
  int fallbacks = 0;          ///< IsFallback(status) (controller.h)
  /// fallbacks by status: shifted plan, brake backup, linear feedback or infeasible (the
  /// paper's backup), invalid input
  int fallbacks_shifted_plan = 0, fallbacks_backup_brake = 0, fallbacks_linear_feedback = 0,
      fallbacks_invalid_input = 0;
  int interventions = 0;      ///< StepRecord::Intervened
  int tube_flags = 0;         ///< StepRecord::TubeFlag
  /// certified judged steps with w ∈ W that end outside X: what the tube's guarantee forbids
  int violations_certified_in_W = 0;
  int preview_flags = 0;           ///< StepRecord::preview_beyond_bound
  int prediction_error_flags = 0;  ///< StepRecord::prediction_error
  double certify_ms_sum = 0.0, certify_ms_max = 0.0;
  std::vector<double> corrections;  ///< |u_s − u_L| of every step with a u_L, in step order

  void Add(const StepRecord& step);
  InterventionStats Interventions() const { return SummariseInterventions(corrections); }
  double certify_ms_mean() const { return steps > 0 ? certify_ms_sum / steps : 0.0; }

  /// Binary, for checkpoints (Load of what Save wrote restores it exactly).
  void Save(std::ostream& out) const;
  void Load(std::istream& in, const char* what);
};

}  // namespace ecodrive
