#pragma once
/// @file The tube-based robust MPC certification layer (SPEC §9): an immutable model,
/// per-environment state and per-thread workspace (the Crocoddyl model/data split).
///
/// Each step k, given the measured error state x(k), the RL action u_L(k) (or none: the
/// pure RMPC) and predictions ā_p(·|k), TubeMpc::Certify solves
///   min Σ_{i<N} x̄ᵢᵀQx̄ᵢ + ūᵢᵀRūᵢ + x̄_NᵀPx̄_N + R_l(ū₀ − u_L)²
///   s.t. x̄ᵢ₊₁ = A x̄ᵢ + B_c ūᵢ + B ā_p(i|k), x̄ᵢ ∈ X̄, ūᵢ ∈ Ū, x̄_N ∈ X_f, x(k) ∈ x̄₀ ⊕ Z
/// and applies u_s = ū₀* + K (x(k) − x̄₀*) ∈ U. Solution path (mpc.solver): the verified
/// dual active set warm-started from the env's previous active set (active_set, default), or
/// Ipopt polished by it (ipopt, the reference). If neither certifies, the shifted previous
/// plan ū*_{j|k−j} + K(x − x̄*_{j|k−j}) (clipped to U), then K x clipped to U, is applied and
/// reported; the RL action is never applied uncertified.

#include <Eigen/Dense>

#include <iosfwd>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/config/mpc_config.h"
#include "lib/config/world_config.h"
#include "lib/safety/dual_active_set.h"
#include "lib/safety/tube_qp.h"
#include "lib/safety/tube_sets.h"

namespace ecodrive {

class IpoptQpSolver;

/// What was applied.
enum class CertificationStatus {
  kCertified,               ///< u_s from this step's optimal QP solution
  kFallbackShiftedPlan,     ///< QP not solved; u from the last certified plan, shifted
  kFallbackLinearFeedback,  ///< QP not solved, no plan left; u = clip(K x, U)
  kInfeasible,              ///< QP infeasible and no certified plan at all; u = clip(K x, U)
  kInvalidInput,            ///< non-finite x, u_L or ā; u = clip(K x, U) (0 if x non-finite)
  /// mpc.backup = brake: no QP solution and no valid shifted plan, or the leader outside
  /// the stated bound; u = max(u_min, −v_c/τ) (CertifyResult::backup_guaranteed says
  /// whether its guarantee condition held)
  kBackupBrake,
};
std::string ToString(CertificationStatus status);

/// What happened to this step's QP.
enum class QpOutcome { kOptimal, kInfeasible, kSolverFailure, kNotSolved };
std::string ToString(QpOutcome outcome);

/// One certification request.
struct CertifyRequest {
  Eigen::Vector2d x = Eigen::Vector2d::Zero();  ///< measured [x1 (m), x2 (m/s)]
  /// RL action u_L (m/s²); empty: pure RMPC (no R_l term), asked for explicitly. A
  /// non-finite value is invalid input (never read as "pure RMPC"); a finite one is clipped
  /// to U before the QP (the pull term only needs its position inside U).
  std::optional<double> u_rl;
  /// ā_p(0..|k) (m/s²); missing entries (beyond its size, up to N) are 0.
  Eigen::VectorXd predicted_ap;
  /// The CAV's speed v_c (m/s, ≥ 0) for the stop row, the standstill-aware preview and the
  /// brake backup; empty: unknown (stop row inactive, backup guarantee not evaluated). The
  /// measured leader speed is then v_c + x2.
  std::optional<double> v_c;
  /// The road's speed limit (m/s, ≥ 0) for mpc.respect_speed_limit, e.g. SUMO's lane speed;
  /// empty: mpc.speed_limit (0: none).
  std::optional<double> v_limit;
};

/// The nominal plan x̄(0..N|k), ū(0..N−1|k).
struct NominalPlan {
  Eigen::MatrixX2d xbar;  ///< (N+1)×2
  Eigen::VectorXd ubar;   ///< N
};

/// Result of one certification.
struct CertifyResult {
  CertificationStatus status = CertificationStatus::kInvalidInput;
  QpOutcome qp = QpOutcome::kNotSolved;
  double u_safe = 0.0;    ///< the acceleration to apply, m/s² (always in U)
  double u_rl = std::numeric_limits<double>::quiet_NaN();  ///< the request's u_L (NaN: pure RMPC)
  Eigen::Vector2d xbar0 = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double ubar0 = std::numeric_limits<double>::quiet_NaN();
  NominalPlan plan;       ///< this step's optimal plan (certified) — empty otherwise
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< optimal QP objective
  int iterations = 0;     ///< active-set changes (fast path) + Ipopt iterations
  double solve_time_us = 0.0;
  /// The fast path decided this step: a KKT-verified optimum, or a verified Farkas
  /// certificate of infeasibility (then qp = kInfeasible and no Ipopt call).
  bool fast_path = false;
  bool ipopt_used = false;
  int plan_age = 0;       ///< fallback on the shifted plan: steps since it was certified
  /// ā_p(0|k) the QP used (the preview memory's value; the monitor measures w against it)
  double ap0 = 0.0;
  /// The leader's previewed acceleration ā_p(0|k) is below −mpc.leader_decel_max.
  bool leader_outside_bounds = false;
  /// kBackupBrake: BrakeBackupMinGap > collision gap at this step (v_c known).
  bool backup_guaranteed = false;
  /// mpc.brake_savable with v_c known: the bound u_sav on the applied input this step (u_safe
  /// ≤ u_sav unless the state is not savable and the QP fails) and whether the state is
  /// brake-savable (BrakeSavableInputBound, worst case inside W); NaN / false otherwise.
  double u_savable = std::numeric_limits<double>::quiet_NaN();
  bool savable = false;
  /// The bound of the applied-input upper row this step (v_c known, mpc.brake_savable or
  /// mpc.respect_speed_limit): min(u_sav, max((v_limit − v_c)/τ, u_b)); every mode applies
  /// at most this or the brake input u_b. NaN when the row does not apply.
  double u_upper = std::numeric_limits<double>::quiet_NaN();
  /// (A3 broken) The newly previewed stage ā_p(N−1|k) is below −mpc.terminal_leader_decel:
  /// the QP's recursive feasibility is not claimed from this step (the savable invariant
  /// does not depend on it).
  bool preview_beyond_bound = false;
  KktResiduals kkt;       ///< of the accepted QP solution
  std::string message;    ///< solver detail for non-certified steps
};

class TubeMpc;

/// Per-environment state: the last certified plan (for the fallback) and the active set
/// (warm start). Results depend only on the request and this state, so batch results are
/// independent of threads and scheduling. Serialisable for exact resume.
class TubeMpcState {
 public:
  /// Episode start: forget the plan and the warm start.
  void Reset();
  bool has_plan() const { return has_plan_; }
  int plan_age() const { return plan_age_; }
  const NominalPlan& plan() const { return plan_; }
  const std::vector<int>& active_set() const { return active_; }
  /// mpc.preview_memory: ā_p of the next N steps as first received (empty before the first step)
  const Eigen::VectorXd& preview() const { return preview_; }
  /// Binary, exact (doubles bit for bit). Load throws std::runtime_error on a bad stream.
  void Save(std::ostream& os) const;
  void Load(std::istream& is);
  bool operator==(const TubeMpcState& o) const;

 private:
  friend class TubeMpc;
  bool has_plan_ = false;
  int plan_age_ = 0;  // steps since the plan was certified
  NominalPlan plan_;
  std::vector<int> active_;
  Eigen::VectorXd preview_;
};

/// Per-thread scratch storage (fast-path buffers, the Ipopt application).
class TubeMpcWorkspace {
 public:
  TubeMpcWorkspace();
  ~TubeMpcWorkspace();
  TubeMpcWorkspace(TubeMpcWorkspace&&) noexcept;
  TubeMpcWorkspace& operator=(TubeMpcWorkspace&&) noexcept;

 private:
  friend class TubeMpc;
  QpInstance inst_;
  DualActiveSetWorkspace das_;
  DualActiveSetResult dres_;
  std::unique_ptr<IpoptQpSolver> ipopt_;  // created on first use
  IpoptConfig ipopt_config_;              // the options ipopt_ was created with
  Eigen::VectorXd f_sparse_, g_lower_, g_upper_, y0_;
};

/// The immutable certification model: sets, matrices and QP data for the pure RMPC and
/// the RL-pull variant. Thread-safe (const).
class TubeMpc {
 public:
  /// Builds and verifies the sets (throws TubeSetError) and the condensed QPs.
  TubeMpc(const MpcConfig& mpc, const DynamicsConfig& dynamics);

  const MpcConfig& config() const { return config_; }
  const TubeSets& sets() const { return sets_; }
  int horizon() const { return config_.horizon; }
  /// The QP data (r_l = 0: pure RMPC).
  const CondensedQp& qp(bool with_rl) const { return with_rl ? qp_rl_ : qp_pure_; }
  const Eigen::RowVector2d& K() const { return sets_.lqr.K; }
  const DynamicsConfig& dynamics() const { return dynamics_; }

  /// Certifies one request with the env's `state` (updated) and a thread's `workspace`.
  CertifyResult Certify(const CertifyRequest& request, TubeMpcState& state,
                        TubeMpcWorkspace& workspace) const;

  /// Solves the QP once with Ipopt only (no fast path, no fallback, fresh start): the
  /// straightforward reference of benchmarks and tests. `state` is not needed.
  CertifyResult SolveWithIpopt(const CertifyRequest& request, TubeMpcWorkspace& workspace) const;

  /// Whether x can be in x̄₀ ⊕ Z for some x̄₀ ∈ X̄ (necessary for feasibility).
  bool InTightenedTubeRegion(const Eigen::Vector2d& x) const;

  /// Whether this formulation reads the CAV speed CertifyRequest::v_c: the stop row and the
  /// standstill-aware preview (mpc.stop_aware), the brake backup's input and guarantee
  /// (mpc.backup = brake), the savable row (mpc.brake_savable) and the speed-limit row
  /// (mpc.respect_speed_limit). Without it they are
  /// inactive or unguaranteed, so callers should not leave it out.
  bool NeedsCavSpeed() const {
    return config_.stop_aware || config_.backup == BackupPolicy::kBrake || config_.brake_savable ||
           config_.respect_speed_limit;
  }

 private:
  enum class Mode { kConfigured, kIpoptOnly };
  CertifyResult Solve(const CertifyRequest& request, TubeMpcState* state, TubeMpcWorkspace& ws,
                      Mode mode) const;
  double ClipU(double u) const;
  // Solver selection (mpc.solver): each returns whether z is a certified optimum and sets
  // res->qp, message, iterations, fast_path / ipopt_used and kkt.
  // The active-set guess from the last certified step (mpc.shift_warm_start).
  std::vector<int> WarmStartGuess(const CondensedQp& qp, const TubeMpcState* state) const;
  bool SolveActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                      TubeMpcWorkspace& ws, CertifyResult* res, Eigen::VectorXd* z) const;
  bool SolveIpopt(const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double u_pull, bool with_rl,
                  double v_c_row, double u_upper, const CondensedQp& qp, const QpInstance& inst, const TubeMpcState* state, bool polish,
                  TubeMpcWorkspace& ws, CertifyResult* res, Eigen::VectorXd* z) const;
  // The ā_p the QP uses this step: the memory (updated in `state`) or the request's, made
  // standstill-aware from the measured leader speed when v_c is known.
  void PreviewForQp(const CertifyRequest& request, TubeMpcState* state, Eigen::VectorXd* ap) const;
  // The gap and leader speed of the worst measurement error inside W (x measured, v_c known).
  struct WorstCaseLeader {
    double gap, v_p;
  };
  WorstCaseLeader WorstCaseInW(const Eigen::Vector2d& x, double v_c) const;
  // The backup of mpc.backup for a step without a certificate.
  void ApplyBackup(const CertifyRequest& request, bool never_certified, CertifyResult* res) const;
  // Whether the applied-input upper row (brake-savable bound, speed limit) is in the QP.
  bool HasUpperRow() const { return config_.brake_savable || config_.respect_speed_limit; }
  // Its bound for a request with finite x and v_c (fills res->u_savable, savable, u_upper).
  double AppliedInputUpperBound(const CertifyRequest& request, CertifyResult* res) const;
  // The input of an invalid request: K x clipped to U (0 if x is not finite) in the paper's
  // formulation; with mpc.brake_savable, at most the upper bound, or the brake input when
  // the bound cannot be evaluated.
  double InvalidInputAction(const CertifyRequest& request, CertifyResult* res) const;

  MpcConfig config_;
  DynamicsConfig dynamics_;
  TubeSets sets_;
  CondensedQp qp_pure_, qp_rl_;
  Polyhedron2d xbar_plus_z_;
  SparseTubeQp sparse_;  // the uncondensed form given to Ipopt
  Eigen::VectorXd ipopt_lb_, ipopt_ub_;  // its variable bounds, backed off
  bool ipopt_solver_ = false;            // mpc.solver == MpcSolver::kIpopt
  DualActiveSetOptions das_options_;
};

}  // namespace ecodrive
