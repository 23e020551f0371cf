#include "lib/safety/tube_sets.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "lib/geometry/robust_control_invariant.h"

namespace ecodrive {

namespace {

constexpr double kVerifyTol = 1e-9;

void CheckTerminalSet(const TubeSets& s) {
  if (s.xf_invariance_violation > kVerifyTol || s.xf_constraint_violation > kVerifyTol) {
    std::ostringstream m;
    m << "terminal set X_f failed verification: invariance violation " << s.xf_invariance_violation
      << ", constraint violation " << s.xf_constraint_violation;
    throw TubeSetError(m.str());
  }
}

double ConstraintViolation(const Polyhedron2d& inner, const Polyhedron2d& C) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < C.NumConstraints(); ++i) {
    worst = std::max(worst, inner.Support(C.A().row(i).transpose()) - C.b()(i));
  }
  return worst;
}

// x̄⁺ = A_K x̄ converges to x̄ = 0, so its maximal invariant set in C is empty unless 0 lies
// inside X̄ = X ⊖ Z and 0 inside Ū; more iterations would not help. Say which key excludes it.
void CheckEquilibriumIsInside(const MpcConfig& mpc, const TubeSets& s) {
  std::ostringstream m;
  const double z1_hi = s.Z.Support({1, 0});
  const double z2_hi = s.Z.Support({0, 1}), z2_lo = -s.Z.Support({0, -1});
  if (!(mpc.x1_min + z1_hi < 0)) {
    m << "mpc.x1_min = " << mpc.x1_min << " m";
  } else if (!(mpc.x2_min + z2_hi < 0)) {
    m << "mpc.x2_min = " << mpc.x2_min << " m/s";
  } else if (mpc.x2_max_hard && !(mpc.x2_max + z2_lo > 0)) {
    m << "mpc.x2_max = " << mpc.x2_max << " m/s (mpc.x2_max_hard = true)";
  } else if (!(s.Ubar(0) < 0 && s.Ubar(1) > 0)) {
    m << "the tightened input set Ū = [" << s.Ubar(0) << ", " << s.Ubar(1)
      << "] m/s² (from mpc.u_min = " << mpc.u_min << ", mpc.u_max = " << mpc.u_max << ")";
  } else {
    return;
  }
  m << " excludes the error state x = 0 to which the LQR terminal law ū = K x̄ drives every "
       "state, so the nominal terminal set X_f (mpc.terminal_set = nominal) is empty; raising "
       "mpc.terminal_max_iterations does not help. Expected 0 inside X̄ = X ⊖ Z and Ū: "
       "mpc.x1_min < " << -z1_hi << " m, mpc.x2_min < " << -z2_hi << " m/s";
  if (mpc.x2_max_hard) m << ", mpc.x2_max > " << -z2_lo << " m/s";
  m << " (the tube Z of mpc.disturbance_bound = " << mpc.disturbance_bound
    << ") and Ū_min < 0 < Ū_max; or use mpc.terminal_set = robust";
  throw TubeSetError(m.str());
}

// Paper: the maximal positively invariant set of x̄⁺ = A_K x̄ in {x̄ ∈ X̄, K x̄ ∈ Ū}.
void BuildNominalTerminalSet(const MpcConfig& mpc, TubeSets* sp) {
  TubeSets& s = *sp;
  Eigen::MatrixX2d Ak(2, 2);
  Ak << s.lqr.K, -s.lqr.K;
  const Polyhedron2d C = s.Xbar.Intersect(Polyhedron2d(Ak, Eigen::Vector2d(s.Ubar(1), -s.Ubar(0))));
  CheckEquilibriumIsInside(mpc, s);
  const MaximalInvariantSet mpi = MaximalPositivelyInvariantSet(s.lqr.AK, C, mpc.terminal_max_iterations);
  s.Xf = mpi.set;
  s.xf_iterations = mpi.iterations;
  if (!mpi.converged) {
    std::ostringstream m;
    m << "terminal set X_f (mpc.terminal_set = nominal): the Gilbert–Tan iteration did not "
         "converge in mpc.terminal_max_iterations = "
      << mpc.terminal_max_iterations << " iterations (raise mpc.terminal_max_iterations)";
    throw TubeSetError(m.str());
  }
  if (s.Xf.IsEmpty()) throw TubeSetError("terminal set X_f is empty");
  s.xf_invariance_violation = InvarianceViolation(s.lqr.AK, s.Xf);
  s.xf_constraint_violation = ConstraintViolation(s.Xf, C);
  CheckTerminalSet(s);
}

}  // namespace

ScalarInputSystem2d TerminalSystem(const TubeSets& s, double leader_decel) {
  ScalarInputSystem2d sys;
  sys.A = s.dynamics.A;
  sys.b = s.dynamics.Bc;
  sys.e = s.dynamics.B;
  sys.u_lo = s.Ubar(0);
  sys.u_hi = s.Ubar(1);
  sys.a_lo = -leader_decel;
  sys.a_hi = std::numeric_limits<double>::infinity();
  return sys;
}

void BuildRobustTerminalSet(const MpcConfig& mpc, TubeSets* sp) {
  TubeSets& s = *sp;
  if (!(mpc.terminal_leader_decel < -s.Ubar(0))) {
    std::ostringstream m;
    m << "mpc.terminal_leader_decel = " << mpc.terminal_leader_decel
      << " m/s²: the robust terminal set must absorb a leader braking that hard with the tightened "
         "input Ū_min = " << s.Ubar(0) << " m/s², so it must be below " << -s.Ubar(0)
      << " (Ū = U ⊖ K Z: a lower mpc.u_min, a smaller mpc.disturbance_bound or a softer LQR "
         "gain K, i.e. larger mpc.r or smaller mpc.q1, mpc.q2, widens it)";
    throw TubeSetError(m.str());
  }
  s.terminal_system = TerminalSystem(s, mpc.terminal_leader_decel);
  const RobustControlInvariantSet rci =
      MaximalRobustControlInvariantSet(s.terminal_system, s.Xbar, mpc.terminal_max_iterations);
  s.Xf = rci.set;
  s.xf_iterations = rci.iterations;
  if (s.Xf.IsEmpty()) {
    std::ostringstream m;
    m << "robust terminal set X_f (mpc.terminal_set = robust) is empty: no state of X̄ = X ⊖ Z "
         "stays in X̄ for every leader deceleration up to mpc.terminal_leader_decel = "
      << mpc.terminal_leader_decel << " m/s² with the tightened input Ū = [" << s.Ubar(0) << ", "
      << s.Ubar(1) << "] m/s²; raising mpc.terminal_max_iterations does not help. Expected a "
         "smaller mpc.terminal_leader_decel, a wider X (mpc.x1_min, mpc.x2_min"
      << (mpc.x2_max_hard ? ", mpc.x2_max" : "") << ") or a smaller mpc.disturbance_bound";
    throw TubeSetError(m.str());
  }
  if (!rci.converged) {
    std::ostringstream m;
    m << "robust terminal set X_f (mpc.terminal_set = robust): the pre-set iteration did not "
         "converge in mpc.terminal_max_iterations = "
      << mpc.terminal_max_iterations << " iterations (raise mpc.terminal_max_iterations or lower "
      << "mpc.terminal_leader_decel = " << mpc.terminal_leader_decel << " m/s²)";
    throw TubeSetError(m.str());
  }
  s.xf_invariance_violation = RobustControlInvarianceViolation(s.terminal_system, s.Xf);
  s.xf_constraint_violation = ConstraintViolation(s.Xf, s.Xbar);
  CheckTerminalSet(s);
}

TubeSets ComputeTubeSets(const MpcConfig& mpc, const DynamicsConfig& dynamics) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  TubeSets s;
  s.dynamics = MakeErrorDynamics(dynamics);
  s.Q = Eigen::Vector2d(mpc.q1, mpc.q2).asDiagonal();
  s.R = mpc.r;
  try {
    s.lqr = SolveDiscreteLqr(s.dynamics.A, s.dynamics.Bc, s.Q, s.R);
  } catch (const std::runtime_error& e) {
    std::ostringstream m;
    m << "LQR gain K of the tube: " << e.what() << " for Q = diag(mpc.q1, mpc.q2) = diag("
      << mpc.q1 << ", " << mpc.q2 << "), R = mpc.r = " << mpc.r
      << " and world.dynamics.tau = " << dynamics.tau << " s. Expected weights within a few "
         "orders of magnitude of each other (the recursion slows down as mpc.r / mpc.q1 or "
         "mpc.r / mpc.q2 grows and as world.dynamics.tau shrinks)";
    throw TubeSetError(m.str());
  }
  s.X = Polyhedron2d::Box({mpc.x1_min, mpc.x2_min}, {kInf, mpc.x2_max_hard ? mpc.x2_max : kInf});
  s.U = {mpc.u_min, mpc.u_max};
  const double c = mpc.disturbance_bound;
  s.W = Polyhedron2d::Box({-c, -c}, {c, c});
  if (c > 0) {
    MrpiApproximation z;
    try {
      z = MinimalRpiOuterApproximation(s.lqr.AK, s.W, mpc.mrpi_epsilon);
    } catch (const std::runtime_error& e) {
      std::ostringstream m;
      m << "tube Z: " << e.what() << ". The LQR closed loop A + B K has spectral radius "
        << s.lqr.spectral_radius << " (from mpc.q1 = " << mpc.q1 << ", mpc.q2 = " << mpc.q2
        << ", mpc.r = " << mpc.r << ", world.dynamics.tau = " << dynamics.tau
        << " s) and decays too slowly to reach mpc.mrpi_epsilon = " << mpc.mrpi_epsilon
        << ". Expected a faster closed loop (smaller mpc.r or larger mpc.q1, mpc.q2) or a "
           "larger mpc.mrpi_epsilon";
      throw TubeSetError(m.str());
    }
    s.Z = z.set;
    s.z_terms = z.s;
    s.z_alpha = z.alpha;
  } else {
    s.Z = Polyhedron2d::Box({0, 0}, {0, 0});  // no disturbance: the tube is a point
  }
  s.rpi_violation = RpiViolation(s.lqr.AK, s.Z, s.W);
  if (s.rpi_violation > kVerifyTol) {
    std::ostringstream m;
    m << "Z is not robust positively invariant: A_K Z ⊕ W leaves Z by " << s.rpi_violation
      << " (the outer approximation's margin from mpc.mrpi_epsilon = " << mpc.mrpi_epsilon
      << " is below the rounding of its " << s.z_terms << "-term Minkowski sum). Expected a "
         "larger mpc.mrpi_epsilon (the default 1e-4 works for the paper's sets)";
    throw TubeSetError(m.str());
  }
  const Polyhedron2d& Z = s.Z;
  // X̄ = X ⊖ Z, row by row. Only x2 can make it empty (x1 is unbounded above).
  s.Xbar = PontryaginDifference(s.X, Z);
  const double z2_hi = Z.Support({0, 1}), z2_lo = -Z.Support({0, -1});
  if (s.Xbar.IsEmpty()) {
    std::ostringstream m;
    m << "tightened state set X̄ = X ⊖ Z is empty: X allows x2 in [" << mpc.x2_min << ", "
      << mpc.x2_max << "] (width " << mpc.x2_max - mpc.x2_min << ") but the tube Z spans x2 in ["
      << z2_lo << ", " << z2_hi << "] (width " << z2_hi - z2_lo << "), short by "
      << (z2_hi - z2_lo) - (mpc.x2_max - mpc.x2_min) << " m/s; reduce mpc.disturbance_bound ("
      << c << ") or widen X (mpc.x2_min, mpc.x2_max)";
    throw TubeSetError(m.str());
  }
  const Eigen::Vector2d Kt = s.lqr.K.transpose();
  const double kz_hi = Z.Support(Kt), kz_lo = -Z.Support(-Kt);
  s.Ubar = {mpc.u_min - kz_lo, mpc.u_max - kz_hi};
  if (!(s.Ubar(0) <= s.Ubar(1))) {
    std::ostringstream m;
    m << "tightened input set Ū = U ⊖ K Z is empty: U = [" << mpc.u_min << ", " << mpc.u_max
      << "] (width " << mpc.u_max - mpc.u_min << ") but K Z = [" << kz_lo << ", " << kz_hi
      << "] (width " << kz_hi - kz_lo << "), short by " << s.Ubar(0) - s.Ubar(1)
      << " m/s²; reduce mpc.disturbance_bound (" << c << ") or widen U (mpc.u_min, mpc.u_max)";
    throw TubeSetError(m.str());
  }
  if (mpc.terminal_set == TerminalSetKind::kRobust) {
    BuildRobustTerminalSet(mpc, &s);
  } else {
    BuildNominalTerminalSet(mpc, &s);
  }
  return s;
}

}  // namespace ecodrive
