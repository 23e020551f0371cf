#include "lib/safety/tube_sets.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace ecodrive {

TubeSets ComputeTubeSets(const MpcConfig& mpc, const DynamicsConfig& dynamics) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kVerifyTol = 1e-9;
  TubeSets s;
  s.dynamics = MakeErrorDynamics(dynamics);
  s.Q = Eigen::Vector2d(mpc.q1, mpc.q2).asDiagonal();
  s.R = mpc.r;
  s.lqr = SolveDiscreteLqr(s.dynamics.A, s.dynamics.Bc, s.Q, s.R);
  s.X = Polyhedron2d::Box({mpc.x1_min, mpc.x2_min}, {kInf, mpc.x2_max});
  s.U = {mpc.u_min, mpc.u_max};
  const double c = mpc.disturbance_bound;
  s.W = Polyhedron2d::Box({-c, -c}, {c, c});
  if (c > 0) {
    const MrpiApproximation z = MinimalRpiOuterApproximation(s.lqr.AK, s.W, mpc.mrpi_epsilon);
    s.Z = z.set;
    s.z_terms = z.s;
    s.z_alpha = z.alpha;
  } else {
    s.Z = Polyhedron2d::Box({0, 0}, {0, 0});  // no disturbance: the tube is a point
  }
  s.rpi_violation = RpiViolation(s.lqr.AK, s.Z, s.W);
  if (s.rpi_violation > kVerifyTol) {
    std::ostringstream m;
    m << "Z is not robust positively invariant: A_K Z ⊕ W leaves Z by " << s.rpi_violation;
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
      << (z2_hi - z2_lo) - (mpc.x2_max - mpc.x2_min) << " m/s; reduce disturbance_bound ("
      << c << ") or widen X";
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
      << " m/s²; reduce disturbance_bound (" << c << ") or widen U";
    throw TubeSetError(m.str());
  }
  // Constraint set of the terminal set: x̄ ∈ X̄ and K x̄ ∈ Ū.
  Eigen::MatrixX2d Ak(2, 2);
  Ak << s.lqr.K, -s.lqr.K;
  const Polyhedron2d C = s.Xbar.Intersect(Polyhedron2d(Ak, Eigen::Vector2d(s.Ubar(1), -s.Ubar(0))));
  const MaximalInvariantSet mpi = MaximalPositivelyInvariantSet(s.lqr.AK, C, mpc.terminal_max_iterations);
  s.Xf = mpi.set;
  s.xf_iterations = mpi.iterations;
  if (!mpi.converged) {
    std::ostringstream m;
    m << "terminal set X_f: the Gilbert–Tan iteration did not converge in "
      << mpc.terminal_max_iterations << " iterations (raise mpc.terminal_max_iterations)";
    throw TubeSetError(m.str());
  }
  if (s.Xf.IsEmpty()) throw TubeSetError("terminal set X_f is empty");
  s.xf_invariance_violation = InvarianceViolation(s.lqr.AK, s.Xf);
  s.xf_constraint_violation = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < C.NumConstraints(); ++i) {
    s.xf_constraint_violation =
        std::max(s.xf_constraint_violation, s.Xf.Support(C.A().row(i).transpose()) - C.b()(i));
  }
  if (s.xf_invariance_violation > kVerifyTol || s.xf_constraint_violation > kVerifyTol) {
    std::ostringstream m;
    m << "terminal set X_f failed verification: invariance violation " << s.xf_invariance_violation
      << ", constraint violation " << s.xf_constraint_violation;
    throw TubeSetError(m.str());
  }
  return s;
}

}  // namespace ecodrive
