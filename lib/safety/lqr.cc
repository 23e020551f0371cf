#include "lib/safety/lqr.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ecodrive {
namespace {

Eigen::Matrix2d RiccatiMap(const Eigen::Matrix2d& A, const Eigen::Vector2d& B,
                           const Eigen::Matrix2d& Q, double R, const Eigen::Matrix2d& P) {
  const Eigen::RowVector2d BtPA = B.transpose() * P * A;
  const double S = R + B.dot(P * B);
  return Q + A.transpose() * P * A - BtPA.transpose() * BtPA / S;
}

}  // namespace

double DareResidual(const Eigen::Matrix2d& A, const Eigen::Vector2d& B, const Eigen::Matrix2d& Q,
                    double R, const Eigen::Matrix2d& P) {
  return (RiccatiMap(A, B, Q, R, P) - P).cwiseAbs().maxCoeff();
}

LqrSolution SolveDiscreteLqr(const Eigen::Matrix2d& A, const Eigen::Vector2d& B,
                             const Eigen::Matrix2d& Q, double R) {
  LqrSolution out;
  Eigen::Matrix2d P = Q;
  constexpr int kMaxIterations = 100000;
  int it = 0;
  for (; it < kMaxIterations; ++it) {
    const Eigen::Matrix2d next = RiccatiMap(A, B, Q, R, P);
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = 0.5 * (next + next.transpose());
    if (change <= 1e-15 * std::max(1.0, P.cwiseAbs().maxCoeff())) break;
  }
  if (it == kMaxIterations) {
    throw std::runtime_error("the Riccati recursion did not converge in " +
                             std::to_string(kMaxIterations) + " iterations");
  }
  const Eigen::RowVector2d K = -(B.transpose() * P * A) / (R + B.dot(P * B));
  const Eigen::Matrix2d AK = A + B * K;
  out.P = P;
  out.K = K;
  out.AK = AK;
  out.spectral_radius = AK.eigenvalues().cwiseAbs().maxCoeff();
  out.dare_residual = DareResidual(A, B, Q, R, P);
  out.iterations = it;
  if (!(out.spectral_radius < 1.0)) {
    throw std::runtime_error("the closed loop A + B K is not Schur stable");
  }
  return out;
}

}  // namespace ecodrive
