#include "lib/geometry/robust_control_invariant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ecodrive {

Polyhedron2d RobustPreSet(const ScalarInputSystem2d& sys, const Polyhedron2d& S) {
  // Row j of S on the successor: F_j A x + c_j u ≤ g'_j, c_j = F_j b,
  // g'_j = g_j − max(F_j e a_lo, F_j e a_hi) (the worst disturbance for this row).
  struct Row {
    Eigen::RowVector2d a;  // coefficient of x
    double c;              // coefficient of u
    double g;              // right-hand side
  };
  std::vector<Row> rows;
  for (int j = 0; j < S.NumConstraints(); ++j) {
    const Eigen::RowVector2d F = S.A().row(j);
    const double fe = F.dot(sys.e);
    // Worst disturbance for this row; bounds may be infinite (0·∞ avoided): a row the
    // disturbance can push out without limit leaves no x.
    const double worst = fe > 0 ? fe * sys.a_hi : fe < 0 ? fe * sys.a_lo : 0.0;
    if (std::isinf(worst)) return Polyhedron2d::Empty();
    rows.push_back({F * sys.A, F.dot(sys.b), S.b()(j) - worst});
  }
  // The input bounds as rows u ≤ u_hi, −u ≤ −u_lo.
  rows.push_back({Eigen::RowVector2d::Zero(), 1.0, sys.u_hi});
  rows.push_back({Eigen::RowVector2d::Zero(), -1.0, -sys.u_lo});
  // Fourier–Motzkin: rows with c = 0 stay; each (c > 0, c < 0) pair gives
  // (a_p/c_p + a_n/|c_n|) x ≤ g_p/c_p + g_n/|c_n|.
  constexpr double kZero = 1e-14;
  std::vector<Eigen::RowVector2d> out_a;
  std::vector<double> out_b;
  for (const Row& r : rows) {
    if (std::abs(r.c) <= kZero) {
      out_a.push_back(r.a);
      out_b.push_back(r.g);
    }
  }
  for (const Row& p : rows) {
    if (p.c <= kZero) continue;
    for (const Row& n : rows) {
      if (n.c >= -kZero) continue;
      out_a.push_back(p.a / p.c + n.a / -n.c);
      out_b.push_back(p.g / p.c + n.g / -n.c);
    }
  }
  Eigen::MatrixX2d A(out_a.size(), 2);
  Eigen::VectorXd b(out_b.size());
  for (std::size_t i = 0; i < out_a.size(); ++i) {
    A.row(i) = out_a[i];
    b(i) = out_b[i];
  }
  return Polyhedron2d(A, b).RemoveRedundant();
}

RobustControlInvariantSet MaximalRobustControlInvariantSet(const ScalarInputSystem2d& sys,
                                                           const Polyhedron2d& C, int max_iterations) {
  RobustControlInvariantSet out;
  Polyhedron2d S = C.RemoveRedundant();
  for (int t = 0; t < max_iterations; ++t) {
    const Polyhedron2d pre = RobustPreSet(sys, S);
    if (pre.Contains(S)) {
      out.set = S;
      out.iterations = t;
      out.converged = true;
      return out;
    }
    S = S.Intersect(pre).RemoveRedundant();
    if (S.IsEmpty()) break;
  }
  out.set = S;
  out.iterations = max_iterations;
  return out;
}

double RobustControlInvarianceViolation(const ScalarInputSystem2d& sys, const Polyhedron2d& S) {
  const Polyhedron2d pre = RobustPreSet(sys, S);
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < pre.NumConstraints(); ++i) {
    worst = std::max(worst, S.Support(pre.A().row(i).transpose()) - pre.b()(i));
  }
  return worst;
}

}  // namespace ecodrive
