#include "lib/safety/ipopt_qp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <mutex>

namespace ecodrive {
namespace {

// The sequential MUMPS that Ipopt links is not thread-safe, so Ipopt's solves are serialised
// process-wide. Only Ipopt takes this lock: with mpc.solver = active_set nothing waits on it.
std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

double Finite(double v) { return std::isfinite(v) ? v : (v > 0 ? 2e19 : -2e19); }

class SparseQpTnlp : public Ipopt::TNLP {
 public:
  SparseQpTnlp(const SparseQp& qp, const Eigen::VectorXd* y0) : qp_(qp), y0_(y0) {
    H_ = Eigen::SparseMatrix<double>(qp.n, qp.n);
    H_.setFromTriplets(qp.H_lower->begin(), qp.H_lower->end());
    G_ = Eigen::SparseMatrix<double, Eigen::RowMajor>(qp.m, qp.n);
    G_.setFromTriplets(qp.G->begin(), qp.G->end());
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = qp_.n;
    m = qp_.m;
    nnz_jac_g = static_cast<Ipopt::Index>(qp_.G->size());
    nnz_h_lag = static_cast<Ipopt::Index>(qp_.H_lower->size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (int j = 0; j < n; ++j) {
      x_l[j] = Finite((*qp_.lb)(j));
      x_u[j] = Finite((*qp_.ub)(j));
    }
    for (int i = 0; i < m; ++i) {
      g_l[i] = Finite((*qp_.g_lower)(i));
      g_u[i] = Finite((*qp_.g_upper)(i));
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x)
      for (int j = 0; j < n; ++j) x[j] = y0_ ? (*y0_)(j) : 0.0;
    return true;
  }

  // ½yᵀHy with H stored as its lower triangle: yᵀ(L + Lᵀ − diag)y / 2.
  Eigen::VectorXd HessTimes(const Eigen::Map<const Eigen::VectorXd>& y) const {
    Eigen::VectorXd r = H_.selfadjointView<Eigen::Lower>() * y;
    return r;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj) override {
    const Eigen::Map<const Eigen::VectorXd> y(x, n);
    obj = 0.5 * y.dot(HessTimes(y)) + qp_.f->dot(y);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> y(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = HessTimes(y) + *qp_.f;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> y(x, n);
    Eigen::Map<Eigen::VectorXd>(g, m) = G_ * y;
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    const auto& T = *qp_.G;
    for (int k = 0; k < nele; ++k) {
      if (values == nullptr) {
        iRow[k] = T[k].row();
        jCol[k] = T[k].col();
      } else {
        values[k] = T[k].value();
      }
    }
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index nele, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    const auto& T = *qp_.H_lower;
    for (int k = 0; k < nele; ++k) {
      if (values == nullptr) {
        iRow[k] = T[k].row();
        jCol[k] = T[k].col();
      } else {
        values[k] = obj_factor * T[k].value();
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.y = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.objective = obj_value;
  }

  IpoptQpResult result_;

 private:
  const SparseQp& qp_;
  const Eigen::VectorXd* y0_;
  Eigen::SparseMatrix<double> H_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> G_;
};

}  // namespace

struct IpoptQpSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptQpSolver::IpoptQpSolver(const IpoptConfig& config) : impl_(new Impl) {
  std::lock_guard<std::mutex> lock(IpoptMutex());
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetNumericValue("tol", config.tol);
  // Ipopt's unscaled acceptance tests default to 1e-4; certification wants the plan
  // feasible to the same order as the optimality tolerance.
  o.SetNumericValue("constr_viol_tol", config.tol);
  o.SetNumericValue("compl_inf_tol", config.tol);
  o.SetIntegerValue("max_iter", config.max_iter);
  o.SetNumericValue("max_cpu_time", config.max_cpu_time);
  o.SetIntegerValue("print_level", config.print_level);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("hessian_constant", "yes");
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("jac_d_constant", "yes");
  impl_->app->Initialize();
}

IpoptQpSolver::~IpoptQpSolver() {
  std::lock_guard<std::mutex> lock(IpoptMutex());
  impl_->app = nullptr;
}

IpoptQpResult IpoptQpSolver::Solve(const SparseQp& qp, const Eigen::VectorXd* y0) {
  std::lock_guard<std::mutex> lock(IpoptMutex());
  SparseQpTnlp* raw = new SparseQpTnlp(qp, y0);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = raw;
  const Ipopt::ApplicationReturnStatus st = impl_->app->OptimizeTNLP(tnlp);
  IpoptQpResult r = raw->result_;
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  r.iterations = IsValid(stats) ? stats->IterationCount() : 0;
  switch (st) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      r.outcome = IpoptQpResult::Outcome::kSolved;
      r.message = st == Ipopt::Solve_Succeeded ? "Solve_Succeeded" : "Solved_To_Acceptable_Level";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.outcome = IpoptQpResult::Outcome::kInfeasible;
      r.message = "Infeasible_Problem_Detected";
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.outcome = IpoptQpResult::Outcome::kFailed;
      r.message = "Maximum_CpuTime_Exceeded";
      break;
    default:
      r.outcome = IpoptQpResult::Outcome::kFailed;
      r.message = "Ipopt status " + std::to_string(static_cast<int>(st));
      break;
  }
  if (r.y.size() != qp.n) r.outcome = IpoptQpResult::Outcome::kFailed;
  return r;
}

}  // namespace ecodrive
