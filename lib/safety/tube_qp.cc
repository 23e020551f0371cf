#include "lib/safety/tube_qp.h"

#include <limits>

namespace ecodrive {

int CondensedQp::ShiftedRow(int row) const {
  // A state or input row of stage i becomes the same row of stage i − 1 after a shift;
  // terminal and tube rows stay what they are.
  if (row < input_offset) return row >= rows_per_stage ? row - rows_per_stage : -1;
  if (row < terminal_offset) return row >= input_offset + 2 ? row - 2 : -1;
  return row;
}

CondensedQp BuildCondensedQp(const TubeSets& sets, int N, double r_l, bool stop_row) {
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
  qp.m = N * nx + 2 * N + nf + nz + (stop_row ? 1 : 0);
  qp.tau = sets.dynamics.tau;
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
  if (stop_row) {
    qp.stop_row = r;
    qp.G.block<1, 2>(r, 0) = sets.lqr.K;
    qp.G(r, 2) = -1.0;
    qp.Hx.row(r) = sets.lqr.K;
    qp.row_kind[r] = QpRowKind::kStop;
    ++r;
  }

  qp.H_llt.compute(qp.H);
  qp.Hinv = qp.H_llt.solve(Eigen::MatrixXd::Identity(n, n));
  qp.HinvGt = qp.H_llt.solve(qp.G.transpose());
  qp.M = qp.G * qp.HinvGt;
  qp.M = 0.5 * (qp.M + qp.M.transpose());
  return qp;
}

void MakeQpInstance(const CondensedQp& qp, const Eigen::Vector2d& x,
                    const Eigen::VectorXd& ap, double u_l, double v_c, QpInstance* out) {
  out->f.noalias() = qp.Fa * ap;
  out->h = qp.h0;
  out->h.noalias() += qp.Ha * ap;
  out->h.noalias() += qp.Hx * x;
  if (qp.stop_row >= 0) out->h(qp.stop_row) += v_c / qp.tau;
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

namespace ecodrive {

SparseTubeQp BuildSparseTubeQp(const TubeSets& sets, int N, double r_l, bool stop_row) {
  SparseTubeQp q;
  q.N = N;
  q.n = 3 * N + 2;
  const int u0 = 2 * (N + 1);  // index of ū_0
  auto add_block_lower = [](std::vector<Eigen::Triplet<double>>& T, int off, const Eigen::Matrix2d& M) {
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b <= a; ++b)
        if (M(a, b) != 0.0) T.emplace_back(off + a, off + b, M(a, b));
  };
  for (auto* H : {&q.H_pure, &q.H_rl}) {
    for (int i = 0; i < N; ++i) add_block_lower(*H, 2 * i, 2.0 * sets.Q);
    add_block_lower(*H, 2 * N, 2.0 * sets.lqr.P);
    for (int i = 0; i < N; ++i) H->emplace_back(u0 + i, u0 + i, 2.0 * sets.R + (H == &q.H_rl && i == 0 ? 2.0 * r_l : 0.0));
  }
  const Eigen::Matrix2d& A = sets.dynamics.A;
  const Eigen::Vector2d& Bc = sets.dynamics.Bc;
  int r = 0;
  for (int i = 0; i < N; ++i, r += 2) {
    for (int a = 0; a < 2; ++a) {
      q.G.emplace_back(r + a, 2 * (i + 1) + a, 1.0);
      for (int b = 0; b < 2; ++b)
        if (A(a, b) != 0.0) q.G.emplace_back(r + a, 2 * i + b, -A(a, b));
      q.G.emplace_back(r + a, u0 + i, -Bc(a));
    }
  }
  q.eq_rows = r;
  std::vector<double> upper;
  auto add_rows = [&](const Polyhedron2d& P, int var, double sign) {
    for (int k = 0; k < P.NumConstraints(); ++k, ++r) {
      for (int b = 0; b < 2; ++b)
        if (P.A()(k, b) != 0.0) q.G.emplace_back(r, var + b, sign * P.A()(k, b));
      upper.push_back(P.b()(k));
    }
  };
  for (int i = 0; i < N; ++i) add_rows(sets.Xbar, 2 * i, 1.0);
  add_rows(sets.Xf, 2 * N, 1.0);
  q.tube_offset = r;
  add_rows(sets.Z, 0, -1.0);
  if (stop_row) {  // K x̄_0 − ū_0 ≤ v_c/τ + K x (both parts per request)
    q.stop_row = r;
    for (int b = 0; b < 2; ++b) q.G.emplace_back(r, b, sets.lqr.K(b));
    q.G.emplace_back(r, u0, -1.0);
    upper.push_back(0.0);
    ++r;
  }
  q.m = r;
  q.g_upper0 = Eigen::VectorXd::Zero(q.m);
  for (std::size_t k = 0; k < upper.size(); ++k) q.g_upper0(q.eq_rows + k) = upper[k];
  q.lb = Eigen::VectorXd::Constant(q.n, -std::numeric_limits<double>::infinity());
  q.ub = Eigen::VectorXd::Constant(q.n, std::numeric_limits<double>::infinity());
  q.lb.tail(N).setConstant(sets.Ubar(0));
  q.ub.tail(N).setConstant(sets.Ubar(1));
  q.tube_A = sets.Z.A();
  return q;
}

}  // namespace ecodrive
