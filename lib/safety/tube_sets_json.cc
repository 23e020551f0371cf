#include "lib/safety/tube_sets_json.h"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>

namespace ecodrive {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return v > 0 ? "\"inf\"" : (v < 0 ? "\"-inf\"" : "null");
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

std::string HRep(const Polyhedron2d& P) {
  std::ostringstream s;
  s << "{\"A\": [";
  for (int i = 0; i < P.NumConstraints(); ++i)
    s << (i ? ", " : "") << "[" << Num(P.A()(i, 0)) << ", " << Num(P.A()(i, 1)) << "]";
  s << "], \"b\": [";
  for (int i = 0; i < P.NumConstraints(); ++i) s << (i ? ", " : "") << Num(P.b()(i));
  s << "]}";
  return s.str();
}

// null for an unbounded set (the robust X_f, X̄ without x2_max): its H-representation says it all.
std::string Vertices(const Polyhedron2d& P) {
  if (!P.IsBounded()) return "null";
  std::ostringstream s;
  s << "[";
  const auto v = P.Vertices();
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << "[" << Num(v[i].x()) << ", " << Num(v[i].y()) << "]";
  s << "]";
  return s.str();
}

std::string Mat(const Eigen::Matrix2d& M) {
  return "[[" + Num(M(0, 0)) + ", " + Num(M(0, 1)) + "], [" + Num(M(1, 0)) + ", " + Num(M(1, 1)) + "]]";
}

}  // namespace

void WriteTubeSetsJson(const TubeSets& s, double mrpi_epsilon, std::ostream& os) {
  const Polyhedron2d& Z = s.Z;
  const Eigen::Vector2d Kt = s.lqr.K.transpose();
  os << "{\n";
  os << "  \"dynamics\": {\"A\": " << Mat(s.dynamics.A) << ", \"B\": [" << Num(s.dynamics.B(0)) << ", "
     << Num(s.dynamics.B(1)) << "], \"B_c\": [" << Num(s.dynamics.Bc(0)) << ", " << Num(s.dynamics.Bc(1))
     << "], \"tau\": " << Num(s.dynamics.tau) << ", \"headway\": " << Num(s.dynamics.headway) << "},\n";
  os << "  \"K\": [" << Num(s.lqr.K(0)) << ", " << Num(s.lqr.K(1)) << "],\n";
  os << "  \"P\": " << Mat(s.lqr.P) << ",\n";
  os << "  \"A_K\": " << Mat(s.lqr.AK) << ",\n";
  os << "  \"spectral_radius_A_K\": " << Num(s.lqr.spectral_radius) << ",\n";
  os << "  \"Z\": {\"s\": " << s.z_terms << ", \"alpha\": " << Num(s.z_alpha) << ", \"epsilon\": "
     << Num(mrpi_epsilon) << ",\n        \"extent\": {\"x1\": [" << Num(-Z.Support({-1, 0})) << ", "
     << Num(Z.Support({1, 0})) << "], \"x2\": [" << Num(-Z.Support({0, -1})) << ", " << Num(Z.Support({0, 1}))
     << "], \"Kx\": [" << Num(-Z.Support(-Kt)) << ", " << Num(Z.Support(Kt)) << "]},\n        \"vertices\": "
     << Vertices(Z) << ",\n        \"hrep\": " << HRep(Z) << "},\n";
  os << "  \"W\": {\"hrep\": " << HRep(s.W) << "},\n";
  os << "  \"X\": {\"x1_min\": " << Num(-s.X.Support({-1, 0})) << ", \"x2_min\": " << Num(-s.X.Support({0, -1}))
     << ", \"x2_max\": " << Num(s.X.Support({0, 1})) << "},\n";
  os << "  \"X_bar\": {\"x1_min\": " << Num(-s.Xbar.Support({-1, 0})) << ", \"x2_min\": "
     << Num(-s.Xbar.Support({0, -1})) << ", \"x2_max\": " << Num(s.Xbar.Support({0, 1})) << ", \"hrep\": "
     << HRep(s.Xbar) << "},\n";
  os << "  \"U\": [" << Num(s.U(0)) << ", " << Num(s.U(1)) << "],\n";
  os << "  \"U_bar\": [" << Num(s.Ubar(0)) << ", " << Num(s.Ubar(1)) << "],\n";
  os << "  \"X_f\": {\"kind\": \"" << (s.terminal_system.b.isZero() ? "nominal" : "robust") << "\", \"leader_accel_min\": "
     << Num(s.terminal_system.b.isZero() ? 0.0 : s.terminal_system.a_lo) << ", \"bounded\": "
     << (s.Xf.IsBounded() ? "true" : "false") << ", \"iterations\": " << s.xf_iterations << ", \"hrep\": "
     << HRep(s.Xf) << ", \"vertices\": " << Vertices(s.Xf) << "},\n";
  os << "  \"verification\": {\"dare_residual\": " << Num(s.lqr.dare_residual)
     << ", \"Z_rpi_violation\": " << Num(s.rpi_violation) << ", \"Z_is_rpi\": "
     << (s.rpi_violation <= 1e-9 ? "true" : "false") << ", \"X_f_invariance_violation\": "
     << Num(s.xf_invariance_violation) << ", \"X_f_constraint_violation\": " << Num(s.xf_constraint_violation)
     << ", \"X_f_is_invariant\": " << (s.xf_invariance_violation <= 1e-9 ? "true" : "false") << "}\n";
  os << "}\n";
}

}  // namespace ecodrive
