#include "lib/safety/tube_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/safety/brake_backup.h"
#include "lib/safety/exact_intervention.h"
#include "lib/safety/ipopt_qp_solver.h"
#include "lib/safety/staged_rows.h"

namespace ecodrive {
namespace {
// Relative back-off of Ipopt's inequalities and bounds, so that its plan, re-simulated with
// the exact dynamics, can satisfy the condensed rows exactly despite Ipopt's residual on the
// 2N dynamics rows. 1e-7 keeps the reference within ~2e-6 m/s² of the exact optimum; the
// points it does not cover (certify_benchmark: 0 of 274 UDDS, 15 of 120 US06 rows) are
// not accepted unpolished. 1e-6 would cover more but moves u_s by ~2e-5.
constexpr double kIpoptBackoff = 1e-7;
}  // namespace

std::string ToString(CertificationStatus s) {
  switch (s) {
    case CertificationStatus::kCertified: return "certified";
    case CertificationStatus::kFallbackShiftedPlan: return "fallback_shifted_plan";
    case CertificationStatus::kFallbackLinearFeedback: return "fallback_linear_feedback";
    case CertificationStatus::kInfeasible: return "infeasible";
    case CertificationStatus::kInvalidInput: return "invalid_input";
    case CertificationStatus::kBackupBrake: return "backup_brake";
  }
  return "unknown";
}

std::string ToString(QpOutcome o) {
  switch (o) {
    case QpOutcome::kOptimal: return "optimal";
    case QpOutcome::kInfeasible: return "infeasible";
    case QpOutcome::kSolverFailure: return "solver_failure";
    case QpOutcome::kNotSolved: return "not_solved";
  }
  return "unknown";
}

// ---------------------------------------------------------------- state (per env)

void TubeMpcState::Reset() {
  has_plan_ = false;
  plan_age_ = 0;
  plan_ = NominalPlan{};
  active_.clear();
  preview_.resize(0);
}

namespace {

constexpr std::uint64_t kStateMagic = 0x45434f5354415432ULL;  // "ECOSTAT2"

constexpr const char* kStateWhat = "TubeMpcState::Load";  // names the state in read errors

}  // namespace

void TubeMpcState::Save(std::ostream& os) const {
  namespace io = binary_io;
  io::Write(os, kStateMagic);
  io::Write<std::uint8_t>(os, has_plan_ ? 1 : 0);
  io::Write<std::int32_t>(os, plan_age_);
  io::Write<std::int32_t>(os, static_cast<std::int32_t>(plan_.ubar.size()));
  for (int i = 0; i < plan_.xbar.rows(); ++i) {
    io::Write(os, plan_.xbar(i, 0));
    io::Write(os, plan_.xbar(i, 1));
  }
  for (int i = 0; i < plan_.ubar.size(); ++i) io::Write(os, plan_.ubar(i));
  io::Write<std::int32_t>(os, static_cast<std::int32_t>(active_.size()));
  for (int r : active_) io::Write<std::int32_t>(os, r);
  io::Write<std::int32_t>(os, static_cast<std::int32_t>(preview_.size()));
  for (int i = 0; i < preview_.size(); ++i) io::Write(os, preview_(i));
}

void TubeMpcState::Load(std::istream& is) {
  namespace io = binary_io;
  if (io::Read<std::uint64_t>(is, kStateWhat) != kStateMagic) throw std::runtime_error("TubeMpcState::Load: bad magic");
  TubeMpcState s;
  s.has_plan_ = io::Read<std::uint8_t>(is, kStateWhat) != 0;
  s.plan_age_ = io::Read<std::int32_t>(is, kStateWhat);
  const int N = io::Read<std::int32_t>(is, kStateWhat);
  if (N < 0 || N > 100000) throw std::runtime_error("TubeMpcState::Load: bad horizon");
  s.plan_.xbar.resize(N == 0 ? 0 : N + 1, 2);
  s.plan_.ubar.resize(N);
  for (int i = 0; i < s.plan_.xbar.rows(); ++i) {
    s.plan_.xbar(i, 0) = io::Read<double>(is, kStateWhat);
    s.plan_.xbar(i, 1) = io::Read<double>(is, kStateWhat);
  }
  for (int i = 0; i < N; ++i) s.plan_.ubar(i) = io::Read<double>(is, kStateWhat);
  const int na = io::Read<std::int32_t>(is, kStateWhat);
  if (na < 0 || na > 1000000) throw std::runtime_error("TubeMpcState::Load: bad active set");
  for (int i = 0; i < na; ++i) s.active_.push_back(io::Read<std::int32_t>(is, kStateWhat));
  const int np = io::Read<std::int32_t>(is, kStateWhat);
  if (np < 0 || np > 100000) throw std::runtime_error("TubeMpcState::Load: bad preview");
  s.preview_.resize(np);
  for (int i = 0; i < np; ++i) s.preview_(i) = io::Read<double>(is, kStateWhat);
  *this = std::move(s);
}

bool TubeMpcState::operator==(const TubeMpcState& o) const {
  return has_plan_ == o.has_plan_ && plan_age_ == o.plan_age_ && plan_.xbar == o.plan_.xbar &&
         plan_.ubar == o.plan_.ubar && active_ == o.active_ && preview_ == o.preview_;
}

// ---------------------------------------------------------------- workspace (per thread)

TubeMpcWorkspace::TubeMpcWorkspace() = default;
TubeMpcWorkspace::~TubeMpcWorkspace() = default;
TubeMpcWorkspace::TubeMpcWorkspace(TubeMpcWorkspace&&) noexcept = default;
TubeMpcWorkspace& TubeMpcWorkspace::operator=(TubeMpcWorkspace&&) noexcept = default;

// ---------------------------------------------------------------- model

TubeMpc::TubeMpc(const MpcConfig& mpc, const DynamicsConfig& dynamics)
    : config_(mpc), dynamics_(dynamics), sets_(ComputeTubeSets(mpc, dynamics)) {
  // The savable row's guarantee needs every uncertified step to brake (ApplyBackup).
  if (mpc.brake_savable && mpc.backup != BackupPolicy::kBrake)
    throw std::invalid_argument("mpc.brake_savable: true needs mpc.backup: brake, got '" + ChoiceText(mpc.backup) +
                                "'");
  const AppliedInputRows rows{mpc.stop_aware, HasUpperRow()};
  qp_pure_ = BuildCondensedQp(sets_, mpc.horizon, QpObjective{}, rows);
  qp_rl_ = BuildCondensedQp(sets_, mpc.horizon, RlObjective(mpc), rows);
  xbar_plus_z_ = MinkowskiSum(sets_.Xbar, sets_.Z);
  sparse_ = BuildSparseTubeQp(sets_, mpc.horizon, RlObjective(mpc), rows);
  ipopt_lb_ = sparse_.lb;
  ipopt_ub_ = sparse_.ub;
  for (int j = 0; j < sparse_.n; ++j) {
    if (std::isfinite(ipopt_lb_(j))) ipopt_lb_(j) += kIpoptBackoff * (1.0 + std::abs(ipopt_lb_(j)));
    if (std::isfinite(ipopt_ub_(j))) ipopt_ub_(j) -= kIpoptBackoff * (1.0 + std::abs(ipopt_ub_(j)));
  }
  ipopt_solver_ = mpc.solver == MpcSolver::kIpopt;
  das_options_.max_iterations = mpc.active_set_max_iterations > 0 ? mpc.active_set_max_iterations : 6 * (mpc.horizon + 2);
}

void TubeMpc::PreviewForQp(const CertifyRequest& request, TubeMpcState* state, Eigen::VectorXd* ap) const {
  const int N = horizon();
  ap->setZero(N);
  ap->head(request.predicted_ap.size()) = request.predicted_ap;
  if (config_.preview_memory && state) {
    if (state->preview_.size() == N) {
      // Times k..k+N−2 keep the value first received for them; only k+N−1 is new. The
      // shifted plan of the last step is then a feasible candidate of this step's QP.
      const double newest = (*ap)(N - 1);
      for (int i = 0; i + 1 < N; ++i) (*ap)(i) = state->preview_(i + 1);
      (*ap)(N - 1) = newest;
    }
    // Raw values: the standstill clip below is redone from each step's measured speed. (Keeping
    // the clipped values instead keeps a stop predicted from an earlier, noisier speed for N
    // steps: behind the EPA cycles with noisy_truth that broke A2 on 38 steps, against 0.)
    state->preview_ = *ap;
  }
  if (config_.stop_aware && request.v_c) {
    // A leader that stands stays standing: ā_p(i) ≥ −v̂_p(i)/τ along the predicted speeds,
    // from the measured v_p = v_c + x2.
    const double tau = dynamics_.tau;
    double v = std::max(0.0, *request.v_c + request.x(1));
    for (int i = 0; i < N; ++i) {
      (*ap)(i) = std::max((*ap)(i), -v / tau);
      v = std::max(0.0, v + tau * (*ap)(i));
    }
  }
}

TubeMpc::WorstCaseLeader TubeMpc::WorstCaseInW(const Eigen::Vector2d& x, double v_c) const {
  // The measurement is within W of the truth: gap and leader speed each lower by c_w.
  const double c = config_.disturbance_bound;
  return {x(0) + dynamics_.headway * v_c + dynamics_.standstill_distance - c, v_c + x(1) - c};
}

void TubeMpc::ApplyBackup(const CertifyRequest& request, bool never_certified, CertifyResult* res) const {
  if (config_.backup == BackupPolicy::kBrake) {
    const double v_c = request.v_c.value_or(0.0);
    res->status = CertificationStatus::kBackupBrake;
    res->u_safe = request.v_c ? BrakeBackupInput(v_c, sets_.U(0), dynamics_.tau) : sets_.U(0);
    if (request.v_c) {
      const WorstCaseLeader w = WorstCaseInW(request.x, v_c);
      res->backup_guaranteed = BrakeBackupMinGap(w.gap, v_c, w.v_p, sets_.U(0), config_.leader_decel_max,
                                                 dynamics_.tau) > dynamics_.collision_gap;
    }
    return;
  }
  res->status = (res->qp == QpOutcome::kInfeasible && never_certified) ? CertificationStatus::kInfeasible
                                                                       : CertificationStatus::kFallbackLinearFeedback;
  res->u_safe = ClipU(K() * request.x);
}

double TubeMpc::AppliedInputUpperBound(const CertifyRequest& request, CertifyResult* res) const {
  const double v_c = *request.v_c;
  const double u_b = BrakeBackupInput(v_c, sets_.U(0), dynamics_.tau);
  double upper = kSavableRowInactiveBound;
  if (config_.brake_savable) {
    const WorstCaseLeader w = WorstCaseInW(request.x, v_c);
    const SavableInputBound b = BrakeSavableInputBound(w.gap, v_c, w.v_p, sets_.U(0), sets_.U(1),
                                                       config_.leader_decel_max, dynamics_.tau,
                                                       dynamics_.collision_gap + config_.brake_savable_margin);
    upper = b.u_bound;
    res->u_savable = b.u_bound;
    res->savable = b.savable;
  }
  if (config_.respect_speed_limit) {
    const double limit = request.v_limit && std::isfinite(*request.v_limit) ? *request.v_limit : config_.speed_limit;
    // At or below the limit after the step, but never a bound below the brake input: braking
    // stays allowed (u_b ≤ u_sav), so the row can neither break the invariant nor make it empty.
    if (limit > 0.0) upper = std::min(upper, std::max((limit - v_c) / dynamics_.tau, u_b));
  }
  res->u_upper = upper;
  return upper;
}

double TubeMpc::InvalidInputAction(const CertifyRequest& request, CertifyResult* res) const {
  const bool x_ok = request.x.allFinite();
  if (!config_.brake_savable) return x_ok ? ClipU(K() * request.x) : 0.0;
  // The invariant: at most the upper bound, never harder than the brake input. Without a
  // speed the bound cannot be evaluated: brake at the limit (the stop clamp ends it at rest).
  if (!request.v_c || !std::isfinite(*request.v_c) || *request.v_c < 0.0) return sets_.U(0);
  const double u_b = BrakeBackupInput(*request.v_c, sets_.U(0), dynamics_.tau);
  if (!x_ok) return u_b;
  return std::max(std::min(ClipU(K() * request.x), AppliedInputUpperBound(request, res)), u_b);
}

double TubeMpc::ClipU(double u) const { return std::clamp(u, sets_.U(0), sets_.U(1)); }

bool TubeMpc::InTightenedTubeRegion(const Eigen::Vector2d& x) const {
  return xbar_plus_z_.Contains(x, 1e-9);
}

CertifyResult TubeMpc::Certify(const CertifyRequest& request, TubeMpcState& state,
                               TubeMpcWorkspace& workspace) const {
  return Solve(request, &state, workspace, Mode::kConfigured);
}

CertifyResult TubeMpc::SolveWithIpopt(const CertifyRequest& request, TubeMpcWorkspace& workspace) const {
  return Solve(request, nullptr, workspace, Mode::kIpoptOnly);
}

std::vector<int> TubeMpc::WarmStartGuess(const CondensedQp& qp, const TubeMpcState* state) const {
  std::vector<int> guess;
  if (!state) return guess;
  if (!config_.shift_warm_start) return state->active_;  // mpc.shift_warm_start (mpc_config.h)
  for (int r : state->active_) {
    int s = r;
    for (int k = 0; k <= state->plan_age_ && s >= 0; ++k) s = qp.ShiftedRow(s);
    if (s >= 0) guess.push_back(s);
  }
  // The shift leaves the last stage without a guess: it repeats the stage before (a plan at
  // a bound near its end tends to stay there).
  std::vector<char> guessed(qp.m, 0);
  for (int s : guess) guessed[s] = 1;
  for (int r = 0; r < qp.m; ++r) {
    if (qp.row_stage[r] != qp.N - 1 || (qp.row_kind[r] != QpRowKind::kState && qp.row_kind[r] != QpRowKind::kInput))
      continue;
    const int before = qp.ShiftedRow(r);
    if (before >= 0 && guessed[before]) guess.push_back(r);
  }
  return guess;
}

bool TubeMpc::SolveActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                             TubeMpcWorkspace& ws, CertifyResult* res, Eigen::VectorXd* z) const {
  SolveDualActiveSet(qp, inst, guess, das_options_, &ws.das_, &ws.dres_);
  res->iterations += ws.dres_.iterations;
  res->fast_path = ws.dres_.solved || ws.dres_.infeasible;
  if (ws.dres_.solved) {
    *z = ws.dres_.z;
    res->kkt = ws.dres_.kkt;
    res->qp = QpOutcome::kOptimal;
    return true;
  }
  if (ws.dres_.infeasible) {
    res->qp = QpOutcome::kInfeasible;
    res->message = "infeasible (verified Farkas certificate)";
  } else {
    res->qp = QpOutcome::kNotSolved;
    res->message = ws.dres_.iteration_cap ? "active set: iteration cap reached" : "active set: not verified";
  }
  return false;
}

bool TubeMpc::SolveIpopt(const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double u_pull, bool with_rl,
                         double v_c_row, double u_upper, const CondensedQp& qp, const QpInstance& inst, const TubeMpcState* state, bool polish,
                         TubeMpcWorkspace& ws, CertifyResult* res, Eigen::VectorXd* z) const {
  const int N = config_.horizon;
  const IpoptConfig& ic = config_.ipopt;
  const IpoptConfig& wc = ws.ipopt_config_;
  if (!ws.ipopt_ || wc.tol != ic.tol || wc.max_iter != ic.max_iter || wc.print_level != ic.print_level ||
      wc.max_cpu_time != ic.max_cpu_time) {
    // A workspace may serve several TubeMpc models: its Ipopt application follows this one's options.
    ws.ipopt_.reset();
    ws.ipopt_ = std::make_unique<IpoptQpSolver>(ic);
    ws.ipopt_config_ = ic;
  }
  const SparseTubeQp& sq = sparse_;
  ws.f_sparse_ = Eigen::VectorXd::Zero(sq.n);
  if (with_rl) ws.f_sparse_ = (sq.min_intervention ? u_pull - K().dot(x) : u_pull) * sq.f_t;
  ws.g_upper_ = sq.g_upper0;
  ws.g_lower_ = Eigen::VectorXd::Constant(sq.m, -std::numeric_limits<double>::infinity());
  for (int i = 0; i < N; ++i) {
    ws.g_upper_.segment<2>(2 * i) = sets_.dynamics.B * ap(i);
    ws.g_lower_.segment<2>(2 * i) = sets_.dynamics.B * ap(i);
  }
  ws.g_upper_.segment(sq.tube_offset, sq.tube_A.rows()) -= sq.tube_A * x;
  if (sq.stop_row >= 0) ws.g_upper_(sq.stop_row) = v_c_row / dynamics_.tau + K() * x;
  if (sq.savable_row >= 0) ws.g_upper_(sq.savable_row) = u_upper - K() * x;
  // Ipopt's point is feasible only to its tolerance (and its dynamics residuals add up over
  // the horizon): the inequalities are backed off so that the re-simulated plan can satisfy
  // the condensed rows exactly.
  for (int r = sq.eq_rows; r < sq.m; ++r) ws.g_upper_(r) -= kIpoptBackoff * (1.0 + std::abs(ws.g_upper_(r)));
  SparseQp spq;
  spq.n = sq.n;
  spq.m = sq.m;
  spq.H_lower = with_rl ? &sq.H_rl : &sq.H_pure;
  spq.G = &sq.G;
  spq.f = &ws.f_sparse_;
  spq.g_lower = &ws.g_lower_;
  spq.g_upper = &ws.g_upper_;
  spq.lb = &ipopt_lb_;
  spq.ub = &ipopt_ub_;
  const Eigen::VectorXd* y0 = nullptr;
  if (config_.ipopt.warm_start && state && state->has_plan_) {
    // The shifted plan (ū = 0 after its end) as the initial point.
    const int j = std::min(state->plan_age_ + 1, N);
    ws.y0_ = Eigen::VectorXd::Zero(sq.n);
    for (int i = 0; i <= N; ++i) ws.y0_.segment<2>(2 * i) = state->plan_.xbar.row(std::min(i + j, N)).transpose();
    for (int i = 0; i + j < N; ++i) ws.y0_(2 * (N + 1) + i) = state->plan_.ubar(i + j);
    y0 = &ws.y0_;
  }
  const IpoptQpResult ir = ws.ipopt_->Solve(spq, y0);
  res->ipopt_used = true;
  res->iterations += ir.iterations;
  res->message = ir.message;
  if (ir.outcome != IpoptQpResult::Outcome::kSolved) {
    // Ipopt's "infeasible" is a local statement, not a certificate; either way the step
    // falls back.
    res->qp = ir.outcome == IpoptQpResult::Outcome::kInfeasible ? QpOutcome::kInfeasible : QpOutcome::kSolverFailure;
    return false;
  }
  Eigen::VectorXd zi(qp.n);
  zi << ir.y.head<2>(), ir.y.tail(N);
  const Eigen::VectorXd slack = inst.h - qp.G * zi;
  if (polish) {
    // Ipopt's (interior) active rows seed the verified active-set solve.
    std::vector<int> guess;
    for (int r = 0; r < qp.m; ++r)
      if (slack(r) < 1e-6 * (1.0 + std::abs(inst.h(r)))) guess.push_back(r);
    SolveDualActiveSet(qp, inst, guess, das_options_, &ws.das_, &ws.dres_);
    res->iterations += ws.dres_.iterations;
    if (ws.dres_.solved) {
      *z = ws.dres_.z;
      res->kkt = ws.dres_.kkt;
      res->qp = QpOutcome::kOptimal;
      return true;
    }
  }
  // Ipopt's own point: only if it satisfies the constraints exactly (no tolerance).
  if (slack.minCoeff() >= 0.0) {
    *z = zi;
    res->kkt = KktResiduals{};
    res->kkt.stationarity = std::numeric_limits<double>::quiet_NaN();  // not recomputed
    res->kkt.complementarity = std::numeric_limits<double>::quiet_NaN();
    res->qp = QpOutcome::kOptimal;
    ws.dres_.active.clear();
    for (int r = 0; r < qp.m; ++r)
      if (slack(r) < 1e-6 * (1.0 + std::abs(inst.h(r)))) ws.dres_.active.push_back(r);
    return true;
  }
  res->qp = QpOutcome::kSolverFailure;
  res->message += " (primal violation " + std::to_string(-slack.minCoeff()) + ")";
  return false;
}

CertifyResult TubeMpc::Solve(const CertifyRequest& request, TubeMpcState* state, TubeMpcWorkspace& ws,
                             Mode mode) const {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = config_.horizon;
  CertifyResult res;
  // A non-finite u_L is invalid input: the pure RMPC is solved and applied, labelled so.
  const bool rl_invalid = request.u_rl.has_value() && !std::isfinite(*request.u_rl);
  const bool with_rl = request.u_rl.has_value() && !rl_invalid;
  res.u_rl = request.u_rl ? *request.u_rl : std::numeric_limits<double>::quiet_NaN();
  const double u_pull = with_rl ? ClipU(*request.u_rl) : 0.0;
  const CondensedQp& qp = this->qp(with_rl);
  auto finish = [&](CertifyResult& r) {
    r.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  // Inputs.
  const bool x_ok = request.x.allFinite();
  const bool v_ok = !request.v_c || (std::isfinite(*request.v_c) && *request.v_c >= 0.0);
  const bool limit_ok = !request.v_limit || (std::isfinite(*request.v_limit) && *request.v_limit >= 0.0);
  bool ok = x_ok && v_ok && limit_ok && request.predicted_ap.allFinite() && request.predicted_ap.size() <= N;
  if (!ok) {
    res.status = CertificationStatus::kInvalidInput;
    res.u_safe = InvalidInputAction(request, &res);
    res.message = request.predicted_ap.size() > N ? "more predictions than the horizon"
                                                  : "non-finite state, speed, speed limit or prediction";
    return finish(res);
  }
  Eigen::VectorXd ap;
  PreviewForQp(request, mode == Mode::kConfigured ? state : nullptr, &ap);
  res.ap0 = ap(0);
  res.preview_beyond_bound = ap(N - 1) < -config_.terminal_leader_decel;
  res.leader_outside_bounds =
      std::min(ap(0), request.predicted_ap.size() > 0 ? request.predicted_ap(0) : 0.0) < -config_.leader_decel_max;
  const double v_c_row = request.v_c.value_or(kStopRowInactiveSpeed);
  const double u_upper =
      HasUpperRow() && request.v_c ? AppliedInputUpperBound(request, &res) : kSavableRowInactiveBound;
  MakeQpInstance(qp, request.x, ap, u_pull, v_c_row, u_upper, &ws.inst_);
  const QpInstance& inst = ws.inst_;

  bool solved = false;
  Eigen::VectorXd z;
  if (mode == Mode::kConfigured && config_.backup == BackupPolicy::kBrake && res.leader_outside_bounds) {
    // The certificate's assumption on the leader is broken: the backup, no QP.
    res.message = "leader acceleration below -leader_decel_max";
    if (state) state->has_plan_ = false;
    ApplyBackup(request, true, &res);
    return finish(res);
  }
  if (mode == Mode::kConfigured && config_.backup == BackupPolicy::kBrake && request.v_c &&
      u_upper <= BrakeBackupInput(*request.v_c, sets_.U(0), dynamics_.tau)) {
    // The upper row leaves only the brake input (a state braking no longer saves with more,
    // or far above the speed limit): the QP's feasible set would be that one point.
    res.message = config_.brake_savable && !res.savable ? "not brake-savable: braking"
                                                        : "upper bound at the brake input: braking";
    if (state) state->has_plan_ = false;
    ApplyBackup(request, true, &res);
    return finish(res);
  }
  if (!InTightenedTubeRegion(request.x)) {
    // x ∉ X̄ ⊕ Z: no x̄₀ ∈ X̄ with x ∈ x̄₀ ⊕ Z, the QP is infeasible (no solver needed).
    res.qp = QpOutcome::kInfeasible;
    res.message = "x outside X̄ ⊕ Z";
  } else if (mode == Mode::kConfigured && !ipopt_solver_) {
    solved = SolveActiveSet(qp, inst, WarmStartGuess(qp, state), ws, &res, &z);
  } else {
    solved = SolveIpopt(request.x, ap, u_pull, with_rl, v_c_row, u_upper, qp, inst,
                        mode == Mode::kConfigured ? state : nullptr,
                        /*polish=*/mode == Mode::kConfigured, ws, &res, &z);
  }
  if (solved && with_rl && qp.objective.min_intervention)  // u_s = u_L where achievable (exact_intervention.h)
    res.iterations += MakeInterventionExact(qp, &ws.inst_, u_pull - K().dot(request.x), ws.dres_.active,
                                            das_options_, &ws.das_, &z).iterations;

  if (solved) {
    res.status = rl_invalid ? CertificationStatus::kInvalidInput : CertificationStatus::kCertified;
    if (rl_invalid) res.message = "non-finite RL action: the pure RMPC was applied";
    res.cost = 0.5 * z.dot(qp.H * z) + inst.f.dot(z) + inst.c0;
    res.plan.ubar = z.tail(N);
    res.plan.xbar.resize(N + 1, 2);
    Eigen::VectorXd xs;
    NominalStates(qp, &z, &ap, &xs);
    for (int i = 0; i <= N; ++i) res.plan.xbar.row(i) = xs.segment<2>(2 * i).transpose();
    res.xbar0 = z.head<2>();
    res.ubar0 = z(2);
    // u_s = ū₀ + K (x − x̄₀) ∈ Ū ⊕ K Z ⊆ U, and ≤ u_upper; the clips only remove rounding.
    res.u_safe = std::min(ClipU(res.ubar0 + K() * (request.x - res.xbar0)), u_upper);
    if (state) {
      state->has_plan_ = true;
      state->plan_age_ = 0;
      state->plan_ = res.plan;
      state->active_ = ws.dres_.active;  // seeds the next step's fast path
    }
    return finish(res);
  }

  // Fallbacks: the shifted previous plan (clipped to U) while it is younger than N steps,
  // x is still in its tube (x − x̄_j ∈ Z, the precondition of its guarantee), it does not ask
  // a stopped CAV to reverse and stays below the upper row's bound, then the backup of
  // mpc.backup. The paper's formulation (backup: linear_feedback) applies it regardless.
  const bool never_certified = !(state && state->has_plan_);
  if (state && state->has_plan_ && state->plan_age_ + 1 <= N - 1) {
    const int j = state->plan_age_ + 1;
    const Eigen::Vector2d xbar_j = state->plan_.xbar.row(j).transpose();
    const double u = ClipU(state->plan_.ubar(j) + K() * (request.x - xbar_j));
    const bool reverses = config_.stop_aware && request.v_c && u < -*request.v_c / dynamics_.tau;
    const bool above_upper = u > u_upper;  // with backup: linear_feedback the plan is applied regardless
    const bool in_tube = sets_.Z.Contains(request.x - xbar_j, 1e-9);
    if (!in_tube) res.message = "shifted plan: x - xbar_j outside Z";
    if ((!reverses && !above_upper && in_tube) || config_.backup != BackupPolicy::kBrake) {
      state->plan_age_ = j;
      res.status = CertificationStatus::kFallbackShiftedPlan;
      res.plan_age = j;
      res.xbar0 = xbar_j;
      res.ubar0 = state->plan_.ubar(j);
      res.u_safe = u;
      return finish(res);
    }
  }
  if (state && state->has_plan_) ++state->plan_age_;
  if (state && config_.backup == BackupPolicy::kBrake) state->has_plan_ = false;  // braking leaves the plan's tube
  ApplyBackup(request, never_certified, &res);
  return finish(res);
}

}  // namespace ecodrive
