#include "lib/geometry/invariant_sets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ecodrive {

MrpiApproximation MinimalRpiOuterApproximation(const Eigen::Matrix2d& A, const Polyhedron2d& W,
                                               double epsilon, int max_s) {
  if (!(epsilon > 0)) throw std::invalid_argument("MinimalRpiOuterApproximation: epsilon must be > 0");
  if (W.IsEmpty() || !W.IsBounded()) {
    throw std::invalid_argument("MinimalRpiOuterApproximation: W must be a nonempty bounded polytope");
  }
  if (W.b().minCoeff() <= 0) {
    throw std::invalid_argument("MinimalRpiOuterApproximation: 0 must lie in the interior of W");
  }
  const Eigen::Vector2d e[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  Eigen::Matrix2d As = Eigen::Matrix2d::Identity();  // Aˢ
  double sums[4] = {0, 0, 0, 0};                      // Σ_{i<s} h_W((Aⁱ)ᵀ e_d)
  for (int s = 1; s <= max_s; ++s) {
    for (int d = 0; d < 4; ++d) sums[d] += W.Support(As.transpose() * e[d]);
    As = A * As;
    double alpha = 0.0;
    for (int j = 0; j < W.NumConstraints(); ++j) {
      alpha = std::max(alpha, W.Support(As.transpose() * W.A().row(j).transpose()) / W.b()(j));
    }
    const double M = *std::max_element(sums, sums + 4);
    if (alpha <= epsilon / (epsilon + M)) {
      Polyhedron2d F = W;
      Eigen::Matrix2d Ai = Eigen::Matrix2d::Identity();
      for (int i = 1; i < s; ++i) {
        Ai = A * Ai;
        F = MinkowskiSum(F, W.LinearMap(Ai));
      }
      MrpiApproximation out;
      out.set = F.Scale(1.0 / (1.0 - alpha)).RemoveRedundant();
      out.s = s;
      out.alpha = alpha;
      out.epsilon = epsilon;
      return out;
    }
  }
  throw std::runtime_error("MinimalRpiOuterApproximation: no s <= " + std::to_string(max_s) +
                           " reaches epsilon (is A Schur stable?)");
}

double RpiViolation(const Eigen::Matrix2d& A, const Polyhedron2d& Z, const Polyhedron2d& W) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < Z.NumConstraints(); ++i) {
    const Eigen::Vector2d a = Z.A().row(i).transpose();
    worst = std::max(worst, Z.Support(A.transpose() * a) + W.Support(a) - Z.b()(i));
  }
  return worst;
}

MaximalInvariantSet MaximalPositivelyInvariantSet(const Eigen::Matrix2d& A, const Polyhedron2d& C,
                                                  int max_iterations) {
  MaximalInvariantSet out;
  Polyhedron2d O = C.RemoveRedundant();
  const Eigen::MatrixX2d G = O.A();
  const Eigen::VectorXd g = O.b();
  Eigen::Matrix2d At = A;  // A^{t+1}
  for (int t = 0; t < max_iterations; ++t) {
    const Eigen::MatrixX2d Gt = G * At;
    bool implied = true;
    for (int i = 0; i < Gt.rows() && implied; ++i) {
      implied = O.Support(Gt.row(i).transpose()) <= g(i) + Polyhedron2d::kTolerance;
    }
    if (implied) {
      out.set = O.RemoveRedundant();
      out.iterations = t;
      out.converged = true;
      return out;
    }
    O = O.Intersect(Polyhedron2d(Gt, g)).RemoveRedundant();
    if (O.IsEmpty()) break;
    At = A * At;
  }
  out.set = O;
  out.iterations = max_iterations;
  out.converged = false;
  return out;
}

double InvarianceViolation(const Eigen::Matrix2d& A, const Polyhedron2d& O) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < O.NumConstraints(); ++i) {
    worst = std::max(worst, O.Support(A.transpose() * O.A().row(i).transpose()) - O.b()(i));
  }
  return worst;
}

}  // namespace ecodrive
