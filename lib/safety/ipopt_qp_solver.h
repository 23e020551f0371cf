#pragma once
/// @file Ipopt behind one small adapter: a sparse convex QP
///   min ½ yᵀHy + fᵀy  s.t.  g_l ≤ G y ≤ g_u,  lb ≤ y ≤ ub
/// solved through an Ipopt TNLP with exact constant Hessian and Jacobian. Nothing else
/// in the project includes an Ipopt header.

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <memory>
#include <string>
#include <vector>

#include "lib/config/mpc_config.h"

namespace ecodrive {

/// Structure and values of a sparse QP. The pointed-to data must outlive Solve.
struct SparseQp {
  int n = 0;  ///< variables
  int m = 0;  ///< general constraint rows
  const std::vector<Eigen::Triplet<double>>* H_lower = nullptr;  ///< lower triangle of H
  const std::vector<Eigen::Triplet<double>>* G = nullptr;        ///< m×n Jacobian entries
  const Eigen::VectorXd* f = nullptr;
  const Eigen::VectorXd* g_lower = nullptr;  ///< −inf allowed
  const Eigen::VectorXd* g_upper = nullptr;  ///< +inf allowed; g_l = g_u: equality
  const Eigen::VectorXd* lb = nullptr;       ///< variable bounds (±inf allowed)
  const Eigen::VectorXd* ub = nullptr;
};

/// What Ipopt returned, in Eigen types (Ipopt's sign convention for the multipliers).
struct IpoptQpResult {
  enum class Outcome { kSolved, kInfeasible, kFailed };
  Outcome outcome = Outcome::kFailed;
  Eigen::VectorXd y;
  double objective = 0.0;  ///< ½yᵀHy + fᵀy
  int iterations = 0;
  std::string message;     ///< Ipopt's status name
};

/// One Ipopt application (create one per thread; not shareable between threads).
class IpoptQpSolver {
 public:
  explicit IpoptQpSolver(const IpoptConfig& config);
  ~IpoptQpSolver();
  IpoptQpSolver(const IpoptQpSolver&) = delete;
  IpoptQpSolver& operator=(const IpoptQpSolver&) = delete;

  /// Solves `qp` from the initial point `y0` (nullptr: from 0).
  IpoptQpResult Solve(const SparseQp& qp, const Eigen::VectorXd* y0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecodrive
