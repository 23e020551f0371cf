#include "lib/safety/tube_qp.h"

namespace ecodrive {

int CondensedQp::ShiftedRow(int row) const {
  // A state or input row of stage i becomes the same row of stage i − 1 after a shift;
  // terminal and tube rows stay what they are.
  if (row < input_offset) return row >= rows_per_stage ? row - rows_per_stage : -1;
  if (row < terminal_offset) return row >= input_offset + 2 ? row - 2 : -1;
  return row;
}

CondensedQp BuildCondensedQp(const TubeSets& sets, int N, double r_l) {
  CondensedQp qp;
  qp.N = N;
  qp.n = N + 2;
  qp.r_l = r_l;
  const int n = qp.n;
  const Eigen::Matrix2d& A = sets.dynamics.A;
  const Eigen::Vector2d& Bc = sets.dynamics.Bc;
  const Eigen::Vector2d& B = sets.dynamics.B;
  // S_i, C_i by the recursion S_{i+1} = A S_i + B_c e_{u_i}, C_{i+1} = A C_i + B e_i.
  qp.S = Eigen::MatrixXd::Zero(2 * (N + 1), n);
  qp.Ca2 = Eigen::MatrixXd::Zero(2 * (N + 1), N);
  qp.S.block(0, 0, 2, 2).setIdentity();
  for (int i = 0; i < N; ++i) {
    qp.S.block(2 * (i + 1), 0, 2, n) = A * qp.S.block(2 * i, 0, 2, n);
    qp.S.block(2 * (i + 1), 2 + i, 2, 1) += Bc;
    qp.Ca2.block(2 * (i + 1), 0, 2, N) = A * qp.Ca2.block(2 * i, 0, 2, N);
    qp.Ca2.block(2 * (i + 1), i, 2, 1) += B;
  }
  qp.Qbar = Eigen::MatrixXd::Zero(2 * (N + 1), 2 * (N + 1));
  for (int i = 0; i < N; ++i) qp.Qbar.block(2 * i, 2 * i, 2, 2) = sets.Q;
  qp.Qbar.block(2 * N, 2 * N, 2, 2) = sets.lqr.P;
  // ½zᵀHz + fᵀz: H = 2(SᵀQ̄S + R I_u + R_l e e ᵀ), f = 2 SᵀQ̄C ā − 2 R_l u_L e.
  qp.H = 2.0 * qp.S.transpose() * qp.Qbar * qp.S;
  for (int i = 0; i < N; ++i) qp.H(2 + i, 2 + i) += 2.0 * sets.R;
  qp.H(2, 2) += 2.0 * r_l;
  qp.H = 0.5 * (qp.H + qp.H.transpose());
  qp.Fa = 2.0 * qp.S.transpose() * qp.Qbar * qp.Ca2;

  // Constraint rows.
  const Polyhedron2d& Xb = sets.Xbar;
  const Polyhedron2d& Xf = sets.Xf;
  const Polyhedron2d& Z = sets.Z;
  const int nx = Xb.NumConstraints(), nf = Xf.NumConstraints(), nz = Z.NumConstraints();
  qp.m = N * nx + 2 * N + nf + nz;
  qp.G = Eigen::MatrixXd::Zero(qp.m, n);
  qp.h0 = Eigen::VectorXd::Zero(qp.m);
  qp.Ha = Eigen::MatrixXd::Zero(qp.m, N);
  qp.Hx = Eigen::MatrixX2d::Zero(qp.m, 2);
  qp.row_kind.assign(qp.m, QpRowKind::kState);
  qp.row_stage.assign(qp.m, 0);
  qp.rows_per_stage = nx;
  qp.input_offset = N * nx;
  qp.terminal_offset = N * nx + 2 * N;
  qp.tube_offset = qp.terminal_offset + nf;
  int r = 0;
  for (int i = 0; i < N; ++i) {
    qp.G.middleRows(r, nx) = Xb.A() * qp.S.middleRows(2 * i, 2);
    qp.h0.segment(r, nx) = Xb.b();
    qp.Ha.middleRows(r, nx) = -Xb.A() * qp.Ca2.middleRows(2 * i, 2);
    for (int j = 0; j < nx; ++j) qp.row_stage[r + j] = i;
    r += nx;
  }
  for (int i = 0; i < N; ++i) {
    qp.G(r, 2 + i) = 1.0;
    qp.h0(r) = sets.Ubar(1);
    qp.G(r + 1, 2 + i) = -1.0;
    qp.h0(r + 1) = -sets.Ubar(0);
    for (int j = 0; j < 2; ++j) {
      qp.row_kind[r + j] = QpRowKind::kInput;
      qp.row_stage[r + j] = i;
    }
    r += 2;
  }
  qp.G.middleRows(r, nf) = Xf.A() * qp.S.middleRows(2 * N, 2);
  qp.h0.segment(r, nf) = Xf.b();
  qp.Ha.middleRows(r, nf) = -Xf.A() * qp.Ca2.middleRows(2 * N, 2);
  for (int j = 0; j < nf; ++j) {
    qp.row_kind[r + j] = QpRowKind::kTerminal;
    qp.row_stage[r + j] = N;
  }
  r += nf;
  qp.G.block(r, 0, nz, 2) = -Z.A();
  qp.h0.segment(r, nz) = Z.b();
  qp.Hx.middleRows(r, nz) = -Z.A();
  for (int j = 0; j < nz; ++j) qp.row_kind[r + j] = QpRowKind::kTube;
  r += nz;

  qp.H_llt.compute(qp.H);
  qp.Hinv = qp.H_llt.solve(Eigen::MatrixXd::Identity(n, n));
  qp.HinvGt = qp.H_llt.solve(qp.G.transpose());
  qp.M = qp.G * qp.HinvGt;
  qp.M = 0.5 * (qp.M + qp.M.transpose());
  return qp;
}

void MakeQpInstance(const CondensedQp& qp, const Eigen::Vector2d& x,
                    const Eigen::VectorXd& ap, double u_l, QpInstance* out) {
  out->f.noalias() = qp.Fa * ap;
  out->h = qp.h0;
  out->h.noalias() += qp.Ha * ap;
  out->h.noalias() += qp.Hx * x;
  // c0 = Σ c_iᵀ Q̄_i c_i + R_l u_L², c = C ā (block-diagonal Q̄: loop over stages).
  double c0 = 0.0;
  Eigen::VectorXd c = qp.Ca2 * ap;
  const int N = qp.N;
  for (int i = 0; i <= N; ++i) {
    const Eigen::Vector2d ci = c.segment<2>(2 * i);
    c0 += ci.dot(qp.Qbar.block<2, 2>(2 * i, 2 * i) * ci);
  }
  if (qp.r_l > 0) {
    out->f(2) -= 2.0 * qp.r_l * u_l;
    c0 += qp.r_l * u_l * u_l;
  }
  out->c0 = c0;
}

}  // namespace ecodrive
