#include "lib/safety/tube_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/safety/ipopt_qp_solver.h"

namespace ecodrive {
namespace {
// An Ipopt point that the KKT polish could not confirm is used when its plan (re-simulated
// with the exact dynamics) violates no constraint by more than this (m, m/s, m/s²): Ipopt's
// residual on the 2N dynamics rows accumulates to ~1e-6 over the horizon at tol = 1e-8, far
// below the tightening margins (Z reaches ±1.2).
constexpr double kIpoptFeasibilityTol = 1e-5;
}  // namespace

std::string ToString(CertificationStatus s) {
  switch (s) {
    case CertificationStatus::kCertified: return "certified";
    case CertificationStatus::kFallbackShiftedPlan: return "fallback_shifted_plan";
    case CertificationStatus::kFallbackLinearFeedback: return "fallback_linear_feedback";
    case CertificationStatus::kInfeasible: return "infeasible";
    case CertificationStatus::kInvalidInput: return "invalid_input";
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
}

namespace {

constexpr std::uint64_t kStateMagic = 0x45434f5354415431ULL;  // "ECOSTAT1"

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
  *this = std::move(s);
}

bool TubeMpcState::operator==(const TubeMpcState& o) const {
  return has_plan_ == o.has_plan_ && plan_age_ == o.plan_age_ && plan_.xbar == o.plan_.xbar &&
         plan_.ubar == o.plan_.ubar && active_ == o.active_;
}

// ---------------------------------------------------------------- workspace (per thread)

TubeMpcWorkspace::TubeMpcWorkspace() = default;
TubeMpcWorkspace::~TubeMpcWorkspace() = default;
TubeMpcWorkspace::TubeMpcWorkspace(TubeMpcWorkspace&&) noexcept = default;
TubeMpcWorkspace& TubeMpcWorkspace::operator=(TubeMpcWorkspace&&) noexcept = default;

// ---------------------------------------------------------------- model

TubeMpc::TubeMpc(const MpcConfig& mpc, const DynamicsConfig& dynamics)
    : config_(mpc), sets_(ComputeTubeSets(mpc, dynamics)) {
  qp_pure_ = BuildCondensedQp(sets_, mpc.horizon, 0.0);
  qp_rl_ = BuildCondensedQp(sets_, mpc.horizon, mpc.r_l);
  xbar_plus_z_ = MinkowskiSum(sets_.Xbar, sets_.Z);
  sparse_ = BuildSparseTubeQp(sets_, mpc.horizon, mpc.r_l);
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

CertifyResult TubeMpc::Solve(const CertifyRequest& request, TubeMpcState* state, TubeMpcWorkspace& ws,
                             Mode mode) const {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = config_.horizon;
  CertifyResult res;
  const bool with_rl = request.u_rl.has_value();
  res.u_rl = with_rl ? *request.u_rl : std::numeric_limits<double>::quiet_NaN();
  const double u_pull = with_rl && std::isfinite(*request.u_rl) ? ClipU(*request.u_rl) : 0.0;
  const CondensedQp& qp = this->qp(with_rl);
  auto finish = [&](CertifyResult& r) {
    r.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  // Inputs.
  const bool x_ok = request.x.allFinite();
  bool ok = x_ok && (!with_rl || std::isfinite(*request.u_rl)) && request.predicted_ap.allFinite() &&
            request.predicted_ap.size() <= N;
  if (!ok) {
    res.status = CertificationStatus::kInvalidInput;
    res.u_safe = x_ok ? ClipU(K() * request.x) : 0.0;
    res.message = request.predicted_ap.size() > N ? "more predictions than the horizon"
                                                  : "non-finite state, RL action or prediction";
    return finish(res);
  }
  Eigen::VectorXd ap = Eigen::VectorXd::Zero(N);
  ap.head(request.predicted_ap.size()) = request.predicted_ap;
  MakeQpInstance(qp, request.x, ap, u_pull, &ws.inst_);
  const QpInstance& inst = ws.inst_;

  bool solved = false;
  Eigen::VectorXd z;
  if (!InTightenedTubeRegion(request.x)) {
    // x ∉ X̄ ⊕ Z: no x̄₀ ∈ X̄ with x ∈ x̄₀ ⊕ Z, the QP is infeasible (no solver needed).
    res.qp = QpOutcome::kInfeasible;
    res.message = "x outside X̄ ⊕ Z";
  } else {
    // Fast path.
    if (mode == Mode::kConfigured && config_.fast_path) {
      std::vector<int> guess;
      if (state && !state->active_.empty()) {
        for (int r : state->active_) {
          int s = r;
          for (int k = 0; k <= state->plan_age_ && s >= 0; ++k) s = qp.ShiftedRow(s);
          if (s >= 0) guess.push_back(s);
        }
      }
      SolveDualActiveSet(qp, inst, guess, 4 * qp.n, &ws.das_, &ws.dres_);
      res.iterations += ws.dres_.iterations;
      if (ws.dres_.solved) {
        solved = true;
        res.fast_path = true;
        z = ws.dres_.z;
        res.kkt = ws.dres_.kkt;
        res.qp = QpOutcome::kOptimal;
      } else if (ws.dres_.infeasible) {
        res.fast_path = true;
        res.qp = QpOutcome::kInfeasible;
        res.message = "infeasible (verified Farkas certificate)";
      }
    }
    if (!solved && res.qp != QpOutcome::kInfeasible) {
      if (!ws.ipopt_) ws.ipopt_ = std::make_unique<IpoptQpSolver>(config_.ipopt);
      const SparseTubeQp& sq = sparse_;
      ws.f_sparse_ = Eigen::VectorXd::Zero(sq.n);
      if (with_rl) ws.f_sparse_(2 * (N + 1)) = -2.0 * config_.r_l * u_pull;
      ws.g_upper_ = sq.g_upper0;
      ws.g_lower_ = Eigen::VectorXd::Constant(sq.m, -std::numeric_limits<double>::infinity());
      for (int i = 0; i < N; ++i) {
        ws.g_upper_.segment<2>(2 * i) = sets_.dynamics.B * ap(i);
        ws.g_lower_.segment<2>(2 * i) = sets_.dynamics.B * ap(i);
      }
      ws.g_upper_.segment(sq.tube_offset, sq.tube_A.rows()) -= sq.tube_A * request.x;
      SparseQp spq;
      spq.n = sq.n;
      spq.m = sq.m;
      spq.H_lower = with_rl ? &sq.H_rl : &sq.H_pure;
      spq.G = &sq.G;
      spq.f = &ws.f_sparse_;
      spq.g_lower = &ws.g_lower_;
      spq.g_upper = &ws.g_upper_;
      spq.lb = &sq.lb;
      spq.ub = &sq.ub;
      const Eigen::VectorXd* y0 = nullptr;
      if (mode == Mode::kConfigured && config_.ipopt.warm_start && state && state->has_plan_) {
        // The shifted plan (ū = 0 after its end) as the initial point.
        const int j = std::min(state->plan_age_ + 1, N);
        ws.y0_ = Eigen::VectorXd::Zero(sq.n);
        for (int i = 0; i <= N; ++i) ws.y0_.segment<2>(2 * i) = state->plan_.xbar.row(std::min(i + j, N)).transpose();
        for (int i = 0; i + j < N; ++i) ws.y0_(2 * (N + 1) + i) = state->plan_.ubar(i + j);
        y0 = &ws.y0_;
      }
      const IpoptQpResult ir = ws.ipopt_->Solve(spq, y0);
      res.ipopt_used = true;
      res.iterations += ir.iterations;
      res.message = ir.message;
      if (ir.outcome == IpoptQpResult::Outcome::kSolved) {
        Eigen::VectorXd zi(qp.n);
        zi << ir.y.head<2>(), ir.y.tail(N);
        // Polish: Ipopt's (interior) active rows seed the verified active-set solve, which
        // returns the exact optimum; if that fails, Ipopt's point is used when feasible.
        const Eigen::VectorXd slack = inst.h - qp.G * zi;
        std::vector<int> guess;
        for (int r = 0; r < qp.m; ++r)
          if (slack(r) < 1e-6) guess.push_back(r);
        if (mode == Mode::kConfigured && config_.fast_path) {
          SolveDualActiveSet(qp, inst, guess, 4 * qp.n, &ws.das_, &ws.dres_);
        } else {
          ws.dres_.solved = false;
        }
        if (ws.dres_.solved) {
          solved = true;
          z = ws.dres_.z;
          res.kkt = ws.dres_.kkt;
          res.qp = QpOutcome::kOptimal;
        } else if (-slack.minCoeff() <= kIpoptFeasibilityTol) {
          solved = true;
          z = zi;
          res.kkt = KktResiduals{};
          res.kkt.primal = std::max(0.0, -slack.minCoeff());
          res.kkt.stationarity = std::numeric_limits<double>::quiet_NaN();  // not recomputed
          res.kkt.complementarity = std::numeric_limits<double>::quiet_NaN();
          res.qp = QpOutcome::kOptimal;
          ws.dres_.active = guess;
        } else {
          res.qp = QpOutcome::kSolverFailure;
          res.message += " (primal violation " + std::to_string(-slack.minCoeff()) + ")";
        }
      } else {
        res.qp = ir.outcome == IpoptQpResult::Outcome::kInfeasible ? QpOutcome::kInfeasible
                                                                   : QpOutcome::kSolverFailure;
      }
    }
  }

  if (solved) {
    res.status = CertificationStatus::kCertified;
    res.cost = 0.5 * z.dot(qp.H * z) + inst.f.dot(z) + inst.c0;
    res.plan.ubar = z.tail(N);
    res.plan.xbar.resize(N + 1, 2);
    const Eigen::VectorXd xs = qp.S * z + qp.Ca2 * ap;
    for (int i = 0; i <= N; ++i) res.plan.xbar.row(i) = xs.segment<2>(2 * i).transpose();
    res.xbar0 = z.head<2>();
    res.ubar0 = z(2);
    // u_s = ū₀ + K (x − x̄₀) ∈ Ū ⊕ K Z ⊆ U; the clip only removes rounding.
    res.u_safe = ClipU(res.ubar0 + K() * (request.x - res.xbar0));
    if (state) {
      state->has_plan_ = true;
      state->plan_age_ = 0;
      state->plan_ = res.plan;
      state->active_ = ws.dres_.active;  // seeds the next step's fast path
    }
    return finish(res);
  }

  // Fallbacks: the shifted previous plan, then K x, both clipped to U.
  if (state && state->has_plan_ && state->plan_age_ + 1 <= N - 1) {
    const int j = ++state->plan_age_;
    res.status = CertificationStatus::kFallbackShiftedPlan;
    res.plan_age = j;
    res.xbar0 = state->plan_.xbar.row(j).transpose();
    res.ubar0 = state->plan_.ubar(j);
    res.u_safe = ClipU(res.ubar0 + K() * (request.x - res.xbar0));
  } else {
    if (state && state->has_plan_) ++state->plan_age_;
    const bool never_certified = !(state && state->has_plan_);
    res.status = (res.qp == QpOutcome::kInfeasible && never_certified) ? CertificationStatus::kInfeasible
                                                                       : CertificationStatus::kFallbackLinearFeedback;
    res.u_safe = ClipU(K() * request.x);
  }
  return finish(res);
}

}  // namespace ecodrive
