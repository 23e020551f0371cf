#include "lib/bound/clairvoyant_bound.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "lib/world/idm.h"

namespace ecodrive::bound {
namespace {

constexpr int kVarsPerStep = 6;   // u_k, a_k, s_c(k+1), v_c(k+1), s_h(k+1), v_h(k+1)
constexpr int kRowsPerStep = 8;   // 4 dynamics, IDM, X row, time-gap row, CAV–HDV gap row
constexpr int kIdmRow = 4;
constexpr double kInf = 2e19;     // Ipopt's default nlp_{lower,upper}_bound_inf is ±1e19
// The rows X and the band are met with this margin (m): Ipopt meets constraints to its tolerances
// only, and the world's checks (InStateSet) allow 1e-9.
constexpr double kRowMargin = 1e-6;
enum State { kSc = 0, kVc = 1, kSh = 2, kVh = 3 };

void Check(const BoundProblem& p) {
  const int n = p.steps();
  if (n < 1) throw std::invalid_argument("bound: the leader trajectory needs at least 2 points (s_p, v_p)");
  if (p.v_p.size() != p.s_p.size())
    throw std::invalid_argument("bound: s_p has " + std::to_string(p.s_p.size()) + " points, v_p " +
                                std::to_string(p.v_p.size()));
  for (std::size_t k = 0; k < p.s_p.size(); ++k)
    if (!std::isfinite(p.s_p[k]) || !std::isfinite(p.v_p[k]))
      throw std::invalid_argument("bound: leader point " + std::to_string(k) + " is not finite");
  for (double v : {p.dynamics.tau, p.start.s_c, p.start.v_c, p.start.s_h, p.start.v_h, p.band.time_gap_max, p.band.standstill_gap, p.time_headway, p.follower_weight})
    if (!std::isfinite(v)) throw std::invalid_argument("bound: a non-finite scalar in the problem");
  if (!(p.dynamics.tau > 0)) throw std::invalid_argument("bound: tau must be > 0");
  if (!(p.mpc.u_min < p.mpc.u_max)) throw std::invalid_argument("bound: u_min must be < u_max");
  if (!(p.min_gap_ch > p.idm.gap_guard))
    throw std::invalid_argument("bound: min_gap_ch must exceed world.idm.gap_guard (the guard is not smoothed)");
  if (!(p.start.s_h + p.min_gap_ch <= p.start.s_c)) throw std::invalid_argument("bound: the initial CAV-HDV gap is below min_gap_ch");
  if (!(p.idm.exponent >= 2.0)) throw std::invalid_argument("bound: world.idm.exponent must be >= 2 (C2 free-road term)");
  if (!std::isnan(p.terminal_speed_c)) {
    const double vp = p.v_p.back();
    if (!(p.terminal_speed_c >= std::max(0.0, vp - p.mpc.x2_max) && p.terminal_speed_c <= vp - p.mpc.x2_min))
      throw std::invalid_argument("bound: terminal_speed_c " + std::to_string(p.terminal_speed_c) +
                                  " m/s is outside X's speed rows at N (leader " + std::to_string(vp) + " m/s)");
  }
}

struct LinearRow {
  std::vector<std::pair<int, double>> terms;
  double constant = 0.0;
  double lower = 0.0, upper = 0.0;
};

// Sparse lower-triangular Hessian pattern and an accumulator into it.
class HessianPattern {
 public:
  void Add(int i, int j) {
    if (i < 0 || j < 0) return;
    index_.emplace(Key(i, j), 0);
  }
  void Finalise() {
    int next = 0;
    for (auto& [key, idx] : index_) {
      idx = next++;
      rows_.push_back(key.first);
      cols_.push_back(key.second);
    }
  }
  int Index(int i, int j) const { return index_.at(Key(i, j)); }
  int nnz() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }

 private:
  static std::pair<int, int> Key(int i, int j) { return i >= j ? std::make_pair(i, j) : std::make_pair(j, i); }
  std::map<std::pair<int, int>, int> index_;
  std::vector<int> rows_, cols_;
};

// The NLP shared by the Ipopt adapter and the dense test interface.
class BoundNlp {
 public:
  explicit BoundNlp(const BoundProblem& p) : p_(p), n_steps_(p.steps()) {
    Check(p_);
    BuildLinearRows();
    BuildJacobianPattern();
    BuildHessianPattern();
  }

  int n() const { return kVarsPerStep * n_steps_; }
  int m() const { return kRowsPerStep * n_steps_; }
  int jac_nnz() const { return static_cast<int>(jac_rows_.size()); }
  const HessianPattern& hessian() const { return hess_; }
  const std::vector<int>& jac_rows() const { return jac_rows_; }
  const std::vector<int>& jac_cols() const { return jac_cols_; }
  const BoundProblem& problem() const { return p_; }

  static int U(int k) { return kVarsPerStep * k; }
  static int A(int k) { return kVarsPerStep * k + 1; }
  // Index of state j at step k (−1 at k = 0: a constant).
  static int StateIndex(int k, int j) { return k == 0 ? -1 : kVarsPerStep * (k - 1) + 2 + j; }
  double StateValue(const double* x, int k, int j) const {
    if (k > 0) return x[StateIndex(k, j)];
    const double init[4] = {p_.start.s_c, p_.start.v_c, p_.start.s_h, p_.start.v_h};
    return init[j];
  }

  void VariableBounds(double* lo, double* hi) const {
    for (int k = 0; k < n_steps_; ++k) {
      const double vp = p_.v_p[static_cast<std::size_t>(k + 1)];
      lo[U(k)] = p_.mpc.u_min;
      hi[U(k)] = p_.mpc.u_max;
      lo[A(k)] = -kInf;
      hi[A(k)] = kInf;
      for (int j : {kSc, kSh, kVh}) {
        lo[StateIndex(k + 1, j)] = -kInf;
        hi[StateIndex(k + 1, j)] = kInf;
      }
      // X's speed rows and the stop row u_c(k) ≥ −v_c(k)/τ, i.e. v_c(k+1) ≥ 0.
      lo[StateIndex(k + 1, kVc)] = std::max(0.0, vp - p_.mpc.x2_max);
      hi[StateIndex(k + 1, kVc)] = vp - p_.mpc.x2_min;
    }
    if (!std::isnan(p_.terminal_speed_c)) lo[StateIndex(n_steps_, kVc)] = hi[StateIndex(n_steps_, kVc)] = p_.terminal_speed_c;
  }
  void RowBounds(double* lo, double* hi) const {
    for (int r = 0; r < m(); ++r) {
      if (r % kRowsPerStep == kIdmRow) {
        lo[r] = hi[r] = 0.0;
      } else {
        const LinearRow& row = linear_[static_cast<std::size_t>(r)];
        lo[r] = row.lower;
        hi[r] = row.upper;
      }
    }
  }

  // The HDV's smoothed acceleration at step k as a function of its four states.
  Dual2<4> Follower(const double* x, int k) const {
    using D = Dual2<4>;
    return SmoothFollowerAcceleration(p_.idm, p_.time_headway, p_.dynamics.tau, p_.smoothing, D::Variable(kSc, StateValue(x, k, kSc)),
                                      D::Variable(kVc, StateValue(x, k, kVc)), D::Variable(kSh, StateValue(x, k, kSh)),
                                      D::Variable(kVh, StateValue(x, k, kVh)));
  }
  // Power of one vehicle at step k, as a function of (v(k), acceleration).
  Dual2<2> Power(const double* x, int k, bool cav) const {
    using D = Dual2<2>;
    const double v = StateValue(x, k, cav ? kVc : kVh);
    const double a = x[cav ? U(k) : A(k)];
    return MotorPower(p_.energy, D::Variable(0, v), D::Variable(1, a));
  }

  struct Totals {
    double e_c = 0, e_h = 0, d_c = 0, d_h = 0;
  };
  Totals Energies(const double* x) const {
    Totals t;
    for (int k = 0; k < n_steps_; ++k) {
      t.e_c += p_.dynamics.tau * Power(x, k, true).v;
      t.e_h += p_.dynamics.tau * Power(x, k, false).v;
    }
    t.d_c = StateValue(x, n_steps_, kSc) - p_.start.s_c;
    t.d_h = StateValue(x, n_steps_, kSh) - p_.start.s_h;
    return t;
  }
  // Holistic consumption E_c/D_c + w E_h/D_h, J/m = kJ/km (w = follower_weight).
  double Objective(const double* x) const {
    const Totals t = Energies(x);
    return t.e_c / t.d_c + p_.follower_weight * t.e_h / t.d_h;
  }
  // The objective's weight of one vehicle.
  double Weight(bool cav) const { return cav ? 1.0 : p_.follower_weight; }
  void Gradient(const double* x, double* g) const {
    std::fill(g, g + n(), 0.0);
    const Totals t = Energies(x);
    for (int k = 0; k < n_steps_; ++k) {
      for (bool cav : {true, false}) {
        const Dual2<2> P = Power(x, k, cav);
        const double w = Weight(cav) / (cav ? t.d_c : t.d_h);
        const int iv = StateIndex(k, cav ? kVc : kVh);
        if (iv >= 0) g[iv] += p_.dynamics.tau * P.g[0] * w;
        g[cav ? U(k) : A(k)] += p_.dynamics.tau * P.g[1] * w;
      }
    }
    g[StateIndex(n_steps_, kSc)] -= t.e_c / (t.d_c * t.d_c);
    g[StateIndex(n_steps_, kSh)] -= p_.follower_weight * t.e_h / (t.d_h * t.d_h);
  }
  void Constraints(const double* x, double* g) const {
    for (int r = 0; r < m(); ++r) {
      if (r % kRowsPerStep == kIdmRow) {
        const int k = r / kRowsPerStep;
        g[r] = x[A(k)] - Follower(x, k).v;
      } else {
        const LinearRow& row = linear_[static_cast<std::size_t>(r)];
        double s = row.constant;
        for (const auto& [i, c] : row.terms) s += c * x[i];
        g[r] = s;
      }
    }
  }
  void JacobianValues(const double* x, double* values) const {
    int e = 0;
    for (int r = 0; r < m(); ++r) {
      if (r % kRowsPerStep == kIdmRow) {
        const int k = r / kRowsPerStep;
        const Dual2<4> F = Follower(x, k);
        values[e++] = 1.0;
        for (int j = 0; j < 4; ++j)
          if (StateIndex(k, j) >= 0) values[e++] = -F.g[j];
      } else {
        for (const auto& term : linear_[static_cast<std::size_t>(r)].terms) values[e++] = term.second;
      }
    }
  }
  void HessianValues(const double* x, double sigma, const double* lambda, double* values) const {
    std::fill(values, values + hess_.nnz(), 0.0);
    auto add = [&](int i, int j, double v) {
      if (i >= 0 && j >= 0) values[hess_.Index(i, j)] += v;
    };
    const Totals t = Energies(x);
    const int sc_n = StateIndex(n_steps_, kSc), sh_n = StateIndex(n_steps_, kSh);
    for (int k = 0; k < n_steps_; ++k) {
      for (bool cav : {true, false}) {
        const Dual2<2> P = Power(x, k, cav);
        const double d = cav ? t.d_c : t.d_h, sw = sigma * Weight(cav);
        const int idx[2] = {StateIndex(k, cav ? kVc : kVh), cav ? U(k) : A(k)};
        const int dist = cav ? sc_n : sh_n;
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b <= a; ++b) add(idx[a], idx[b], sw * p_.dynamics.tau * P.h[a][b] / d);
          add(idx[a], dist, -sw * p_.dynamics.tau * P.g[a] / (d * d));
        }
      }
      if (k > 0) {
        const Dual2<4> F = Follower(x, k);
        const double l = lambda[kRowsPerStep * k + kIdmRow];
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b <= a; ++b) add(StateIndex(k, a), StateIndex(k, b), -l * F.h[a][b]);
      }
    }
    add(sc_n, sc_n, sigma * 2.0 * t.e_c / (t.d_c * t.d_c * t.d_c));
    add(sh_n, sh_n, sigma * p_.follower_weight * 2.0 * t.e_h / (t.d_h * t.d_h * t.d_h));
  }

  // Forward simulation of the NLP's own model (CAV exact, HDV smoothed) under inputs u.
  std::vector<double> Simulate(const std::vector<double>& u) const {
    if (static_cast<int>(u.size()) != n_steps_) throw std::invalid_argument("bound: Simulate needs N inputs");
    std::vector<double> x(static_cast<std::size_t>(n()), 0.0);
    const double tau = p_.dynamics.tau;
    for (int k = 0; k < n_steps_; ++k) {
      const double sc = StateValue(x.data(), k, kSc), vc = StateValue(x.data(), k, kVc);
      const double sh = StateValue(x.data(), k, kSh), vh = StateValue(x.data(), k, kVh);
      const double a = Follower(x.data(), k).v;
      const double uk = u[static_cast<std::size_t>(k)];
      x[U(k)] = uk;
      x[A(k)] = a;
      x[StateIndex(k + 1, kSc)] = sc + tau * vc + 0.5 * tau * tau * uk;
      x[StateIndex(k + 1, kVc)] = vc + tau * uk;
      x[StateIndex(k + 1, kSh)] = sh + tau * vh + 0.5 * tau * tau * a;
      x[StateIndex(k + 1, kVh)] = vh + tau * a;
    }
    return x;
  }
  // The default start: an IDM CAV (T = 1.5 s) behind the PV, clipped to U and the stop row.
  std::vector<double> DefaultStartInputs() const {
    const IdmModel idm(p_.idm);
    std::vector<double> u(static_cast<std::size_t>(n_steps_));
    double sc = p_.start.s_c, vc = p_.start.v_c;
    for (int k = 0; k < n_steps_; ++k) {
      const double vp = p_.v_p[static_cast<std::size_t>(k)];
      double a = idm.Acceleration(1.5, vc, p_.s_p[static_cast<std::size_t>(k)] - sc, vc - vp);
      a = std::max(std::clamp(a, p_.mpc.u_min, p_.mpc.u_max), -vc / p_.dynamics.tau);
      u[static_cast<std::size_t>(k)] = a;
      sc += p_.dynamics.tau * vc + 0.5 * p_.dynamics.tau * p_.dynamics.tau * a;
      vc += p_.dynamics.tau * a;
    }
    return u;
  }

 private:
  void BuildLinearRows() {
    linear_.assign(static_cast<std::size_t>(m()), LinearRow());
    const double tau = p_.dynamics.tau, half = 0.5 * tau * tau;
    for (int k = 0; k < n_steps_; ++k) {
      LinearRow* rows = &linear_[static_cast<std::size_t>(kRowsPerStep * k)];
      // Term c·(state j at k): a variable, or a constant at k = 0.
      auto state = [&](LinearRow& row, int kk, int j, double c) {
        const int i = StateIndex(kk, j);
        if (i >= 0) row.terms.emplace_back(i, c);
        else row.constant += c * StateValue(nullptr, kk, j);
      };
      // Dynamics (SPEC §2): s' = s + τ v + τ²/2 a, v' = v + τ a, for CAV (a = u_k) and HDV (a = a_k).
      for (bool cav : {true, false}) {
        const int s = cav ? kSc : kSh, v = cav ? kVc : kVh, in = cav ? U(k) : A(k);
        LinearRow& pos = rows[cav ? 0 : 2];
        state(pos, k + 1, s, 1.0);
        state(pos, k, s, -1.0);
        state(pos, k, v, -tau);
        pos.terms.emplace_back(in, -half);
        LinearRow& vel = rows[cav ? 1 : 3];
        state(vel, k + 1, v, 1.0);
        state(vel, k, v, -1.0);
        vel.terms.emplace_back(in, -tau);
      }
      const double sp = p_.s_p[static_cast<std::size_t>(k + 1)];
      // X: x1 = s_p − s_c − h v_c − d0 ≥ x1_min.
      LinearRow& x1 = rows[5];
      state(x1, k + 1, kSc, 1.0);
      state(x1, k + 1, kVc, p_.dynamics.headway);
      x1.lower = -kInf;
      x1.upper = sp - p_.dynamics.standstill_distance - p_.mpc.x1_min - kRowMargin;
      // Time gap: s_p − s_c ≤ TG v_c + standstill_gap.
      LinearRow& tg = rows[6];
      state(tg, k + 1, kSc, 1.0);
      state(tg, k + 1, kVc, p_.band.time_gap_max);
      tg.lower = k + 1 >= p_.band.start_step ? sp - p_.band.standstill_gap + kRowMargin : -kInf;
      tg.upper = kInf;
      LinearRow& ch = rows[7];
      state(ch, k + 1, kSc, 1.0);
      state(ch, k + 1, kSh, -1.0);
      ch.lower = p_.min_gap_ch;
      ch.upper = kInf;
    }
  }
  void BuildJacobianPattern() {
    for (int r = 0; r < m(); ++r) {
      if (r % kRowsPerStep == kIdmRow) {
        const int k = r / kRowsPerStep;
        jac_rows_.push_back(r);
        jac_cols_.push_back(A(k));
        for (int j = 0; j < 4; ++j)
          if (StateIndex(k, j) >= 0) {
            jac_rows_.push_back(r);
            jac_cols_.push_back(StateIndex(k, j));
          }
      } else {
        for (const auto& term : linear_[static_cast<std::size_t>(r)].terms) {
          jac_rows_.push_back(r);
          jac_cols_.push_back(term.first);
        }
      }
    }
  }
  void BuildHessianPattern() {
    const int sc_n = StateIndex(n_steps_, kSc), sh_n = StateIndex(n_steps_, kSh);
    for (int k = 0; k < n_steps_; ++k) {
      for (bool cav : {true, false}) {
        const int idx[2] = {StateIndex(k, cav ? kVc : kVh), cav ? U(k) : A(k)};
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b <= a; ++b) hess_.Add(idx[a], idx[b]);
          hess_.Add(idx[a], cav ? sc_n : sh_n);
        }
      }
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b <= a; ++b) hess_.Add(StateIndex(k, a), StateIndex(k, b));
    }
    hess_.Add(sc_n, sc_n);
    hess_.Add(sh_n, sh_n);
    hess_.Finalise();
  }

  BoundProblem p_;
  int n_steps_;
  std::vector<LinearRow> linear_;
  std::vector<int> jac_rows_, jac_cols_;
  HessianPattern hess_;
};

class BoundTnlp : public Ipopt::TNLP {
 public:
  BoundTnlp(const BoundNlp& nlp, std::vector<double> x0) : nlp_(nlp), x0_(std::move(x0)) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.n();
    m = nlp_.m();
    nnz_jac = nlp_.jac_nnz();
    nnz_h = nlp_.hessian().nnz();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    nlp_.VariableBounds(xl, xu);
    nlp_.RowBounds(gl, gu);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda || !init_x) return false;
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = nlp_.Objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    nlp_.Gradient(x, g);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    nlp_.Constraints(x, g);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(nlp_.jac_rows().begin(), nlp_.jac_rows().end(), rows);
      std::copy(nlp_.jac_cols().begin(), nlp_.jac_cols().end(), cols);
    } else {
      nlp_.JacobianValues(x, values);
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(nlp_.hessian().rows().begin(), nlp_.hessian().rows().end(), rows);
      std::copy(nlp_.hessian().cols().begin(), nlp_.hessian().cols().end(), cols);
    } else {
      nlp_.HessianValues(x, sigma, lambda, values);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    objective_ = obj;
  }
  const std::vector<double>& x() const { return x_; }
  double objective() const { return objective_; }

 private:
  const BoundNlp& nlp_;
  std::vector<double> x0_, x_;
  double objective_ = 0.0;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_status_" + std::to_string(static_cast<int>(s));
  }
}


}  // namespace

BoundSolution SolveClairvoyantBound(const BoundProblem& problem, const BoundOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const BoundNlp nlp(problem);
  const int n_steps = problem.steps();
  std::vector<double> u0 = options.u_start.empty() ? nlp.DefaultStartInputs() : options.u_start;
  if (static_cast<int>(u0.size()) != n_steps)
    throw std::invalid_argument("bound: u_start has " + std::to_string(u0.size()) + " inputs, the problem " +
                                std::to_string(n_steps) + " steps");
  Ipopt::SmartPtr<BoundTnlp> tnlp = new BoundTnlp(nlp, nlp.Simulate(u0));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetNumericValue("tol", options.tol);
  o.SetIntegerValue("max_iter", options.max_iter);
  o.SetIntegerValue("print_level", options.print_level);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("mu_strategy", "adaptive");
  // Ipopt relaxes every bound by 1e-8·max(1, |bound|) by default: positions of 10 km would then
  // leave X and the band by 1e-4 m.
  o.SetNumericValue("bound_relax_factor", 0.0);
  BoundSolution out;
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
  out.status = StatusName(status);
  out.solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  const std::vector<double>& x = tnlp->x();
  if (static_cast<int>(x.size()) == nlp.n()) {
    for (int k = 0; k < n_steps; ++k) {
      out.u.push_back(x[static_cast<std::size_t>(BoundNlp::U(k))]);
      out.a_h.push_back(x[static_cast<std::size_t>(BoundNlp::A(k))]);
    }
    out.objective_kj_per_km = tnlp->objective();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

BoundNlpFunctions::BoundNlpFunctions(const BoundProblem& problem) : p_(problem) { Check(p_); }
int BoundNlpFunctions::num_variables() const { return kVarsPerStep * p_.steps(); }
int BoundNlpFunctions::num_constraints() const { return kRowsPerStep * p_.steps(); }
double BoundNlpFunctions::Objective(const std::vector<double>& x) const { return BoundNlp(p_).Objective(x.data()); }
std::vector<double> BoundNlpFunctions::ObjectiveGradient(const std::vector<double>& x) const {
  std::vector<double> g(x.size());
  BoundNlp(p_).Gradient(x.data(), g.data());
  return g;
}
std::vector<double> BoundNlpFunctions::Constraints(const std::vector<double>& x) const {
  std::vector<double> g(static_cast<std::size_t>(num_constraints()));
  BoundNlp(p_).Constraints(x.data(), g.data());
  return g;
}
std::vector<double> BoundNlpFunctions::DenseJacobian(const std::vector<double>& x) const {
  const BoundNlp nlp(p_);
  std::vector<double> values(static_cast<std::size_t>(nlp.jac_nnz()));
  nlp.JacobianValues(x.data(), values.data());
  std::vector<double> dense(static_cast<std::size_t>(nlp.m()) * static_cast<std::size_t>(nlp.n()), 0.0);
  for (std::size_t e = 0; e < values.size(); ++e)
    dense[static_cast<std::size_t>(nlp.jac_rows()[e]) * static_cast<std::size_t>(nlp.n()) +
          static_cast<std::size_t>(nlp.jac_cols()[e])] += values[e];
  return dense;
}
std::vector<double> BoundNlpFunctions::DenseLagrangianHessian(const std::vector<double>& x, double sigma,
                                                              const std::vector<double>& lambda) const {
  const BoundNlp nlp(p_);
  std::vector<double> values(static_cast<std::size_t>(nlp.hessian().nnz()));
  nlp.HessianValues(x.data(), sigma, lambda.data(), values.data());
  const auto n = static_cast<std::size_t>(nlp.n());
  std::vector<double> dense(n * n, 0.0);
  for (std::size_t e = 0; e < values.size(); ++e) {
    const auto i = static_cast<std::size_t>(nlp.hessian().rows()[e]), j = static_cast<std::size_t>(nlp.hessian().cols()[e]);
    dense[i * n + j] += values[e];
    if (i != j) dense[j * n + i] += values[e];
  }
  return dense;
}
std::vector<double> BoundNlpFunctions::Simulate(const std::vector<double>& u) const { return BoundNlp(p_).Simulate(u); }

}  // namespace ecodrive::bound
