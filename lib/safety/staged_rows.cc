#include "lib/safety/staged_rows.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lib/safety/condensed_qp.h"

namespace ecodrive {

void NominalStates(const CondensedQp& qp, const Eigen::VectorXd* z, const Eigen::VectorXd* ap, Eigen::VectorXd* xs) {
  const int N = qp.N;
  xs->resize(2 * (N + 1));
  Eigen::Vector2d x = z ? Eigen::Vector2d(z->head<2>()) : Eigen::Vector2d::Zero();
  xs->head<2>() = x;
  for (int i = 0; i < N; ++i) {
    Eigen::Vector2d next = qp.A * x;
    if (z) next += qp.Bc * (*z)(2 + i);
    if (ap) next += qp.B * (*ap)(i);
    x = next;
    xs->segment<2>(2 * (i + 1)) = x;
  }
}

void StagedRowValues(const CondensedQp& qp, const Eigen::VectorXd& xs, const Eigen::VectorXd* z, Eigen::VectorXd* out) {
  out->resize(qp.m);
  for (int r = 0; r < qp.m; ++r) {
    const int s = qp.row_stage[r];
    double v = 0.0;
    if (qp.row_kind[r] != QpRowKind::kInput) v = qp.row_a(r, 0) * xs(2 * s) + qp.row_a(r, 1) * xs(2 * s + 1);
    if (z && qp.row_b(r) != 0.0) v += qp.row_b(r) * (*z)(2 + s);
    (*out)(r) = v;
  }
}

bool HasStageForm(const CondensedQp& qp) {
  return qp.row_a.rows() == qp.m && qp.row_b.size() == qp.m && static_cast<int>(qp.row_stage.size()) == qp.m &&
         static_cast<int>(qp.row_kind.size()) == qp.m && qp.N > 0;
}

void ConstraintProduct(const CondensedQp& qp, const Eigen::VectorXd& z, Eigen::VectorXd* xs, Eigen::VectorXd* out) {
  if (!HasStageForm(qp)) {
    out->noalias() = qp.G * z;
    return;
  }
  NominalStates(qp, &z, nullptr, xs);
  StagedRowValues(qp, *xs, &z, out);
}

void VerifyStagedRows(const CondensedQp& qp) {
  if (!HasStageForm(qp)) throw std::logic_error("condensed QP: no stage form to verify");
  const auto check = [](const Eigen::VectorXd& got, const Eigen::VectorXd& want, const std::string& what, int j) {
    const double err = (got - want).cwiseAbs().maxCoeff();
    if (!(err <= 1e-9 * (1.0 + want.cwiseAbs().maxCoeff())))
      throw std::logic_error("condensed QP: the stage form of " + what + " differs from the dense matrix in column " +
                             std::to_string(j) + " by " + std::to_string(err));
  };
  Eigen::VectorXd xs, v;
  for (int j = 0; j < qp.n; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(qp.n, j);
    ConstraintProduct(qp, e, &xs, &v);
    check(v, qp.G.col(j), "G", j);
    check(xs, qp.S.col(j), "S", j);
  }
  for (int j = 0; j < qp.N; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(qp.N, j);
    NominalStates(qp, nullptr, &e, &xs);
    check(xs, qp.Ca2.col(j), "C", j);
    StagedRowValues(qp, xs, nullptr, &v);
    check(-v, qp.Ha.col(j), "H_a", j);
  }
}

}  // namespace ecodrive
