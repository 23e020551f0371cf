#pragma once
/// @file Config of the tube-based robust MPC certification layer (SPEC §9).

#include <array>
#include <string>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"

namespace ecodrive {

/// mpc.objective: the certification QP's cost (YAML words in ChoiceWords).
enum class MpcObjective { kPaper, kMinIntervention };
constexpr std::array<ChoiceWord<MpcObjective>, 2> ChoiceWords(MpcObjective) {
  return {{{MpcObjective::kPaper, "paper"}, {MpcObjective::kMinIntervention, "min_intervention"}}};
}

/// mpc.solver: the QP solver of each certification (YAML words in ChoiceWords).
enum class MpcSolver { kActiveSet, kIpopt };
constexpr std::array<ChoiceWord<MpcSolver>, 2> ChoiceWords(MpcSolver) {
  return {{{MpcSolver::kActiveSet, "active_set"}, {MpcSolver::kIpopt, "ipopt"}}};
}

/// mpc.terminal_set: which terminal set X_f (YAML words in ChoiceWords).
enum class TerminalSetKind { kRobust, kNominal };
constexpr std::array<ChoiceWord<TerminalSetKind>, 2> ChoiceWords(TerminalSetKind) {
  return {{{TerminalSetKind::kRobust, "robust"}, {TerminalSetKind::kNominal, "nominal"}}};
}

/// mpc.backup: the last resort when no plan is certified (YAML words in ChoiceWords).
enum class BackupPolicy { kBrake, kLinearFeedback };
constexpr std::array<ChoiceWord<BackupPolicy>, 2> ChoiceWords(BackupPolicy) {
  return {{{BackupPolicy::kBrake, "brake"}, {BackupPolicy::kLinearFeedback, "linear_feedback"}}};
}

/// Ipopt options of the certification QP.
struct IpoptConfig {
  double tol = 1e-8;
  int max_iter = 100;
  int print_level = 0;
  bool warm_start = true;
  /// Ipopt's max_cpu_time (s): a solve that needs longer ends as a solver failure (the
  /// step falls back). Ipopt 3.11 measures the CPU time of the whole process.
  double max_cpu_time = 0.2;

  template <class V>
  void Visit(V& v) {
    v.Field("tol", tol, Positive());
    v.Field("max_cpu_time", max_cpu_time, Positive());
    v.Field("max_iter", max_iter, AtLeast(1));
    v.Field("print_level", print_level, Between(0, 12));
    v.Field("warm_start", warm_start);
  }
};

struct MpcConfig {
  int horizon = 50;             ///< N
  double q1 = 1.0, q2 = 1.0;    ///< Q = diag(q1, q2)
  double r = 1.0;               ///< R
  double r_l = 50.0;            ///< weight pulling ū₀ (paper) or u_s (min_intervention) towards the RL action
  /// Cost of the certification QP with an RL action: "paper" (SPEC §9: R_l(ū₀ − u_L)² plus
  /// the RMPC's tracking cost; the applied u_s = ū₀ + K(x − x̄₀) can be far from u_L) or
  /// "min_intervention" (a safety filter: u_s = u_L whenever some feasible plan applies u_L,
  /// else the closest achievable input; the QP R_l(u_s − u_L)² plus intervention_regularizer
  /// times the tracking cost of the plan whose applied input is u_L, lib/safety/tube_qp.h,
  /// then a second solve where that QP misses u_L, lib/safety/exact_intervention.h). The pure
  /// RMPC always uses the paper's cost.
  MpcObjective objective = MpcObjective::kPaper;
  /// ρ of the min_intervention regulariser (> 0; small: it only shapes the plan).
  double intervention_regularizer = 1e-3;
  double disturbance_bound = 0.3;  ///< c_w of W = {‖w‖∞ ≤ c_w}
  double x1_min = -2.0;         ///< X: x1 ≥ x1_min (m)
  double x2_min = -5.0;         ///< X: x2_min ≤ x2 ≤ x2_max (m/s)
  double x2_max = 5.0;
  double u_min = -3.0;          ///< U: u_min ≤ u_c ≤ u_max (m/s²)
  double u_max = 3.0;
  double mrpi_epsilon = 1e-4;   ///< ε of the Raković et al. outer approximation of Z
  int terminal_max_iterations = 500;  ///< Gilbert–Tan iterations for X_f
  /// QP solver of each certification: "active_set" (the verified active-set fast path only,
  /// bounded time; a step it cannot decide within active_set_max_iterations falls back) or
  /// "ipopt" (the reference: Ipopt under ipopt.max_cpu_time, its point polished by the active
  /// set; Ipopt's point itself only if it satisfies the constraints exactly).
  MpcSolver solver = MpcSolver::kActiveSet;
  /// Cap on the active-set changes per certification (0: 6·(N + 2)); bounds the decision time.
  int active_set_max_iterations = 0;
  /// Warm start of the active set: false = the last step's active rows as they are; true = those
  /// rows shifted by one stage (the paper formulation's pin, as at 48c5bb6). With the
  /// brake-savable and speed rows the plan is re-made at each step rather than shifted, and the
  /// rows as they are were measured the better guess (certify_benchmark, US06 warm: 15 → 4 median
  /// active-set changes, lib/safety/README.md "Speed"). Same optimum either way; only the path
  /// and its rounding differ.
  bool shift_warm_start = false;
  // Safe formulation (lib/safety/README.md "What is guaranteed"). The paper's formulation is
  // x2_max_hard: true, terminal_set: nominal, stop_aware: false, preview_memory: false,
  // backup: linear_feedback, brake_savable: false, respect_speed_limit: false (and its
  // solver path: shift_warm_start: true).
  /// x2 ≤ x2_max (CAV slower than the PV by at most 5 m/s) as a hard constraint. It is not a
  /// safety constraint and a leader that accelerates harder than U allows must break it, so
  /// the safe formulation drops it.
  bool x2_max_hard = false;
  /// Terminal set X_f: "nominal" (paper: maximal positively invariant set of A_K with ā_p = 0
  /// beyond the horizon; bounds x1, so large gaps are infeasible) or "robust" (maximal robust
  /// control invariant set inside X̄ for every leader acceleration ≥ −terminal_leader_decel
  /// beyond the horizon; unbounded above in x1).
  TerminalSetKind terminal_set = TerminalSetKind::kRobust;
  /// Leader deceleration (m/s², > 0) the robust terminal set absorbs at each new preview
  /// stage; must be below −Ū_min (the nominal braking the tube leaves the CAV).
  double terminal_leader_decel = 1.5;
  /// Stop-aware certification: the first-step stop row u_s ≥ −v_c/τ in the QP (the certified
  /// input never asks a CAV to reverse, so the world's stop clamp never changes it), and the
  /// preview clipped to ā_p(i) ≥ −v̂_p(i)/τ from the measured leader speed (a stopped leader
  /// is never predicted to reverse).
  bool stop_aware = true;
  /// Keep, per future time, the preview value first received for it (the new last stage
  /// each step), so that the shifted plan stays a feasible candidate for the next QP.
  bool preview_memory = true;
  /// Last resort when no QP solution and no valid shifted plan exist, or the leader leaves
  /// the stated bounds: "brake" (u = max(u_min, −v_c/τ), status backup_brake, guarantee in
  /// lib/safety/README.md) or "linear_feedback" (paper: K x clipped to U, no guarantee).
  BackupPolicy backup = BackupPolicy::kBrake;
  /// Stated bound on the leader's deceleration (m/s², > 0) behind which the brake backup's
  /// guarantee holds; a previewed leader acceleration ā_p(0|k) below −leader_decel_max
  /// switches to the backup and is labelled. 4.5 covers every EPA cycle (LA92: −3.93 m/s² at
  /// 0.5 s) with the preview noise; NGSIM platoon leaders reach −5.8.
  double leader_decel_max = 4.5;
  /// The safety invariant of the default formulation (lib/safety/README.md "What is
  /// guaranteed"): every applied input, in every mode, is bounded by u_s ≤ u_sav(k), so that
  /// after it the CAV braking at u_min (BrakeBackupInput) still keeps the gap above
  /// collision_gap + brake_savable_margin while the leader brakes at leader_decel_max, with gap
  /// and leader speed lowered by disturbance_bound (lib/safety/brake_backup.h). It needs no
  /// prediction. Needs backup: brake; off in the paper's formulation.
  bool brake_savable = true;
  double brake_savable_margin = 0.5;  ///< m, above collision_gap
  /// Speed-limit row: the applied input keeps the CAV at or below the speed limit after the
  /// step, u_s ≤ (v_limit − v_c)/τ (never below the brake input, so braking always remains
  /// allowed), with v_limit the request's (the road's, e.g. SUMO's lane speed) or else
  /// speed_limit. Off in the paper's formulation (its cost has no speed term).
  bool respect_speed_limit = true;
  /// The speed limit (m/s) where the request gives none; 0: none.
  double speed_limit = 0.0;
  int threads = 2;              ///< certification worker threads (batch calls)
  IpoptConfig ipopt;

  /// The paper's formulation (SPEC §9) with the other fields at their defaults.
  static MpcConfig PaperFormulation() {
    MpcConfig c;
    c.x2_max_hard = true;
    c.terminal_set = TerminalSetKind::kNominal;
    c.stop_aware = false;
    c.preview_memory = false;
    c.backup = BackupPolicy::kLinearFeedback;
    c.brake_savable = false;
    c.respect_speed_limit = false;
    c.shift_warm_start = true;
    return c;
  }

  template <class V>
  void Visit(V& v) {
    v.Field("horizon", horizon, Between(1, 1000));  // the condensed QP is O(N²) in memory
    v.Field("q1", q1, Positive());
    v.Field("q2", q2, Positive());
    v.Field("r", r, Positive());
    v.Field("r_l", r_l, NonNegative());
    v.Choice("objective", objective);
    v.Field("intervention_regularizer", intervention_regularizer, Positive());
    v.Field("disturbance_bound", disturbance_bound, NonNegative());
    v.Field("x1_min", x1_min, Any());
    v.Field("x2_min", x2_min, Any());
    v.Field("x2_max", x2_max, Any());
    v.Field("u_min", u_min, Any());
    v.Field("u_max", u_max, Any());
    v.Field("mrpi_epsilon", mrpi_epsilon, Positive());
    v.Field("terminal_max_iterations", terminal_max_iterations, AtLeast(1));
    v.Choice("solver", solver);
    v.Field("active_set_max_iterations", active_set_max_iterations, NonNegative());
    v.Field("shift_warm_start", shift_warm_start);
    v.Removed("fast_path",
              "removed at f4702f9 (2026-12-16). true tried a KKT-verified active-set guess before Ipopt, "
              "false solved with Ipopt only; today mpc.solver: active_set (the verified fast path, "
              "no Ipopt; the default) or ipopt (Ipopt, its point polished by the active set)");
    v.Field("x2_max_hard", x2_max_hard);
    v.Choice("terminal_set", terminal_set);
    v.Field("terminal_leader_decel", terminal_leader_decel, Positive());
    v.Field("stop_aware", stop_aware);
    v.Field("preview_memory", preview_memory);
    v.Choice("backup", backup);
    v.Field("leader_decel_max", leader_decel_max, Positive());
    v.Field("brake_savable", brake_savable);
    v.Field("brake_savable_margin", brake_savable_margin, NonNegative());
    v.Field("respect_speed_limit", respect_speed_limit);
    v.Field("speed_limit", speed_limit, NonNegative());
    v.Field("threads", threads, AtLeast(1));
    v.Field("ipopt", ipopt);
    v.Check(x2_min < x2_max, "x2_max", "x2_max > x2_min");
    v.Check(u_min < u_max, "u_max", "u_max > u_min");
    v.Check(!brake_savable || backup == BackupPolicy::kBrake, "brake_savable",
            "backup: brake with brake_savable: true (the paper's backup: linear_feedback needs brake_savable: false)");
  }
};

}  // namespace ecodrive
