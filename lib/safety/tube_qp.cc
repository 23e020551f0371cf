#include "lib/safety/tube_qp.h"

#include <limits>
#include <stdexcept>

#include "lib/safety/staged_rows.h"

namespace ecodrive {

QpObjective RlObjective(const MpcConfig& mpc) {
  QpObjective o;
  o.r_l = mpc.r_l;
  o.min_intervention = mpc.objective == MpcObjective::kMinIntervention;
  o.regularizer = mpc.intervention_regularizer;
  return o;
}

CondensedQp BuildCondensedQp(const TubeSets& sets, int N, const QpObjective& objective, AppliedInputRows rows) {
  if (objective.min_intervention && !(objective.regularizer > 0.0))
    throw std::invalid_argument("min_intervention objective needs intervention_regularizer > 0");
  CondensedQp qp;
  qp.N = N;
  qp.n = N + 2;
  qp.objective = objective;
  const double r_l = objective.r_l;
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
  // J_p = ½zᵀH_pz + (F_p ā)ᵀz + Σ c_iᵀQ̄_ic_i: H_p = 2(SᵀQ̄S + R I_u), F_p = 2 SᵀQ̄C.
  Eigen::MatrixXd Hp = 2.0 * qp.S.transpose() * qp.Qbar * qp.S;
  for (int i = 0; i < N; ++i) Hp(2 + i, 2 + i) += 2.0 * sets.R;
  Hp = 0.5 * (Hp + Hp.transpose());
  const Eigen::MatrixXd Fp = 2.0 * qp.S.transpose() * qp.Qbar * qp.Ca2;
  qp.K = sets.lqr.K;
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, 2);
  if (!objective.min_intervention) {
    // Paper: + R_l(ū₀ − t)², t = u_L.
    qp.H = Hp;
    qp.H(2, 2) += 2.0 * r_l;
    qp.Fa = Fp;
    qp.f_t = -2.0 * r_l * e;
    qp.c_ta = Eigen::RowVectorXd::Zero(N);
    qp.c_tt = r_l;
    qp.w_c = 1.0;
  } else {
    // R_l(aᵀz − t)² + ρ J_p(P z + e t), t = u_L − K x, P = I − e aᵀ (tube_qp.h).
    const double rho = objective.regularizer;
    Eigen::VectorXd a = e;
    a.head<2>() = -sets.lqr.K.transpose();
    const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - e * a.transpose();
    qp.H = 2.0 * r_l * a * a.transpose() + rho * P.transpose() * Hp * P;
    qp.H = 0.5 * (qp.H + qp.H.transpose());
    qp.Fa = rho * P.transpose() * Fp;
    qp.f_t = rho * P.transpose() * Hp * e - 2.0 * r_l * a;
    qp.c_ta = rho * Fp.row(2);
    qp.c_tt = r_l + 0.5 * rho * Hp(2, 2);
    qp.w_c = rho;
  }

  // Constraint rows.
  const Polyhedron2d& Xb = sets.Xbar;
  const Polyhedron2d& Xf = sets.Xf;
  const Polyhedron2d& Z = sets.Z;
  const int nx = Xb.NumConstraints(), nf = Xf.NumConstraints(), nz = Z.NumConstraints();
  qp.m = N * nx + 2 * N + nf + nz + (rows.stop ? 1 : 0) + (rows.savable ? 1 : 0);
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
  // The applied-input rows ±(K x̄_0 − ū_0) ≤ … (their right-hand sides per request).
  auto add_applied_input_row = [&](double sign, QpRowKind kind, int* index) {
    *index = r;
    qp.G.block<1, 2>(r, 0) = sign * sets.lqr.K;
    qp.G(r, 2) = -sign;
    qp.Hx.row(r) = sign * sets.lqr.K;
    qp.row_kind[r] = kind;
    ++r;
  };
  if (rows.stop) add_applied_input_row(1.0, QpRowKind::kStop, &qp.stop_row);            // ≤ v_c/τ + K x
  if (rows.savable) add_applied_input_row(-1.0, QpRowKind::kSavable, &qp.savable_row);  // ≤ u_sav − K x

  // Stage form of the rows (verified against the dense G and H_a below).
  qp.A = A;
  qp.Bc = Bc;
  qp.B = B;
  qp.row_a = Eigen::MatrixX2d::Zero(qp.m, 2);
  qp.row_b = Eigen::VectorXd::Zero(qp.m);
  for (int row = 0; row < qp.m; ++row) {
    switch (qp.row_kind[row]) {
      case QpRowKind::kState: qp.row_a.row(row) = Xb.A().row(row % nx); break;
      case QpRowKind::kInput: qp.row_b(row) = qp.G(row, 2 + qp.row_stage[row]); break;
      case QpRowKind::kTerminal: qp.row_a.row(row) = Xf.A().row(row - qp.terminal_offset); break;
      case QpRowKind::kTube: qp.row_a.row(row) = -Z.A().row(row - qp.tube_offset); break;
      case QpRowKind::kStop:
      case QpRowKind::kSavable:  // stage 0: the row's x̄_0 and ū_0 coefficients
        qp.row_a.row(row) = qp.G.block<1, 2>(row, 0);
        qp.row_b(row) = qp.G(row, 2);
        break;
    }
  }
  qp.G_row_l1 = qp.G.cwiseAbs().rowwise().sum();
  VerifyStagedRows(qp);

  qp.H_llt.compute(qp.H);
  qp.Hinv = qp.H_llt.solve(Eigen::MatrixXd::Identity(n, n));
  qp.HinvGt = qp.H_llt.solve(qp.G.transpose());
  qp.M = qp.G * qp.HinvGt;
  qp.M = 0.5 * (qp.M + qp.M.transpose());
  return qp;
}

void MakeQpInstance(const CondensedQp& qp, const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double u_l,
                    double v_c, double u_savable, QpInstance* out) {
  out->f.noalias() = qp.Fa * ap;
  // h = h0 + H_a ā + H_x x, with H_a ā = −(rows of the states C ā of z = 0).
  Eigen::VectorXd& c = out->free_states;  // C ā
  NominalStates(qp, nullptr, &ap, &c);
  StagedRowValues(qp, c, nullptr, &out->h);
  out->h = qp.h0 - out->h;
  out->h.noalias() += qp.Hx * x;
  if (qp.stop_row >= 0) out->h(qp.stop_row) += v_c / qp.tau;
  if (qp.savable_row >= 0) out->h(qp.savable_row) += u_savable;
  // c0 = w_c Σ c_iᵀ Q̄_i c_i + t² c_tt + t c_ta ā (block-diagonal Q̄: loop over stages).
  double c0 = 0.0;
  const int N = qp.N;
  for (int i = 0; i <= N; ++i) {
    const Eigen::Vector2d ci = c.segment<2>(2 * i);
    c0 += ci.dot(qp.Qbar.block<2, 2>(2 * i, 2 * i) * ci);
  }
  c0 *= qp.w_c;
  if (qp.objective.r_l > 0) {
    const double t = qp.objective.min_intervention ? u_l - qp.K.dot(x) : u_l;
    out->f.noalias() += t * qp.f_t;
    c0 += t * t * qp.c_tt + t * qp.c_ta.dot(ap);
  }
  out->c0 = c0;
}

}  // namespace ecodrive

namespace ecodrive {

SparseTubeQp BuildSparseTubeQp(const TubeSets& sets, int N, const QpObjective& rl_objective, AppliedInputRows rows) {
  SparseTubeQp q;
  q.N = N;
  q.n = 3 * N + 2;
  const int u0 = 2 * (N + 1);  // index of ū_0
  const double r_l = rl_objective.r_l;
  const Eigen::Matrix2d& A = sets.dynamics.A;
  const Eigen::Vector2d& Bc = sets.dynamics.Bc;
  // ½-form Hessian of J_p on y: 2Q per stage, 2P at N, 2R per input.
  Eigen::MatrixXd Hp = Eigen::MatrixXd::Zero(q.n, q.n);
  for (int i = 0; i < N; ++i) Hp.block<2, 2>(2 * i, 2 * i) = 2.0 * sets.Q;
  Hp.block<2, 2>(2 * N, 2 * N) = 2.0 * sets.lqr.P;
  for (int i = 0; i < N; ++i) Hp(u0 + i, u0 + i) = 2.0 * sets.R;
  Eigen::MatrixXd Hrl = Hp;
  q.f_t = Eigen::VectorXd::Zero(q.n);
  q.min_intervention = rl_objective.min_intervention;
  if (!rl_objective.min_intervention) {
    Hrl(u0, u0) += 2.0 * r_l;  // R_l(ū_0 − u_L)²
    q.f_t(u0) = -2.0 * r_l;
  } else {
    // R_l δ² + ρ(J_p + 2δ s + γδ²), δ = t + dᵀy, s = qᵀy (tube_qp.h).
    if (!(rl_objective.regularizer > 0.0))
      throw std::invalid_argument("min_intervention objective needs intervention_regularizer > 0");
    const double rho = rl_objective.regularizer;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(q.n), qs = Eigen::VectorXd::Zero(q.n);
    d.head<2>() = sets.lqr.K.transpose();
    d(u0) = -1.0;
    double gamma = sets.R;
    qs(u0) = sets.R;
    Eigen::Vector2d g = Bc;  // g_1 = B_c, g_{i+1} = A g_i
    for (int i = 1; i <= N; ++i, g = A * g) {
      const Eigen::Matrix2d& Qi = i < N ? sets.Q : sets.lqr.P;
      qs.segment<2>(2 * i) = Qi * g;
      gamma += g.dot(Qi * g);
    }
    Hrl = rho * Hp + 2.0 * (r_l + rho * gamma) * d * d.transpose() + 2.0 * rho * (d * qs.transpose() + qs * d.transpose());
    q.f_t = 2.0 * (r_l + rho * gamma) * d + 2.0 * rho * qs;
  }
  auto lower_triplets = [](const Eigen::MatrixXd& M, std::vector<Eigen::Triplet<double>>* T) {
    for (int a = 0; a < M.rows(); ++a)
      for (int b = 0; b <= a; ++b)
        if (M(a, b) != 0.0) T->emplace_back(a, b, M(a, b));
  };
  lower_triplets(Hp, &q.H_pure);
  lower_triplets(Hrl, &q.H_rl);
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
  // The applied-input rows ±(K x̄_0 − ū_0) ≤ … (their right-hand sides per request).
  auto add_applied_input_row = [&](double sign, int* index) {
    *index = r;
    for (int b = 0; b < 2; ++b) q.G.emplace_back(r, b, sign * sets.lqr.K(b));
    q.G.emplace_back(r, u0, -sign);
    upper.push_back(0.0);
    ++r;
  };
  if (rows.stop) add_applied_input_row(1.0, &q.stop_row);         // ≤ v_c/τ + K x
  if (rows.savable) add_applied_input_row(-1.0, &q.savable_row);  // ≤ u_sav − K x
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
