#include "lib/safety/tube_sets_json.h"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>

#include "lib/core/number_format.h"

namespace ecodrive {
namespace {

// Round-trip exact; JSON has no literal for NaN / ±inf.
constexpr NumberFormat kJsonNumber = Significant(17, NonFiniteSpelling::kJson);

std::string HRep(const Polyhedron2d& P) {
  std::ostringstream s;
  s << "{\"A\": [";
  for (int i = 0; i < P.NumConstraints(); ++i)
    s << (i ? ", " : "") << "[" << FormatNumber(P.A()(i, 0), kJsonNumber) << ", "
      << FormatNumber(P.A()(i, 1), kJsonNumber) << "]";
  s << "], \"b\": [";
  for (int i = 0; i < P.NumConstraints(); ++i) s << (i ? ", " : "") << FormatNumber(P.b()(i), kJsonNumber);
  s << "]}";
  return s.str();
}

// null for an unbounded set (the robust X_f, X̄ without x2_max): its H-representation says it all.
std::string Vertices(const Polyhedron2d& P) {
  if (!P.IsBounded()) return "null";
  std::ostringstream s;
  s << "[";
  const auto v = P.Vertices();
  for (std::size_t i = 0; i < v.size(); ++i)
    s << (i ? ", " : "") << "[" << FormatNumber(v[i].x(), kJsonNumber) << ", " << FormatNumber(v[i].y(), kJsonNumber)
      << "]";
  s << "]";
  return s.str();
}

std::string Mat(const Eigen::Matrix2d& M) {
  return "[[" + FormatNumber(M(0, 0), kJsonNumber) + ", " + FormatNumber(M(0, 1), kJsonNumber) + "], [" +
         FormatNumber(M(1, 0), kJsonNumber) + ", " + FormatNumber(M(1, 1), kJsonNumber) + "]]";
}

}  // namespace

void WriteTubeSetsJson(const TubeSets& s, double mrpi_epsilon, std::ostream& os) {
  const Polyhedron2d& Z = s.Z;
  const Eigen::Vector2d Kt = s.lqr.K.transpose();
  os << "{\n";
  os << "  \"dynamics\": {\"A\": " << Mat(s.dynamics.A) << ", \"B\": [" << FormatNumber(s.dynamics.B(0), kJsonNumber)
     << ", " << FormatNumber(s.dynamics.B(1), kJsonNumber) << "], \"B_c\": ["
     << FormatNumber(s.dynamics.Bc(0), kJsonNumber) << ", " << FormatNumber(s.dynamics.Bc(1), kJsonNumber)
     << "], \"tau\": " << FormatNumber(s.dynamics.tau, kJsonNumber)
     << ", \"headway\": " << FormatNumber(s.dynamics.headway, kJsonNumber) << "},\n";
  os << "  \"K\": [" << FormatNumber(s.lqr.K(0), kJsonNumber) << ", " << FormatNumber(s.lqr.K(1), kJsonNumber)
     << "],\n";
  os << "  \"P\": " << Mat(s.lqr.P) << ",\n";
  os << "  \"A_K\": " << Mat(s.lqr.AK) << ",\n";
  os << "  \"spectral_radius_A_K\": " << FormatNumber(s.lqr.spectral_radius, kJsonNumber) << ",\n";
  os << "  \"Z\": {\"s\": " << s.z_terms << ", \"alpha\": " << FormatNumber(s.z_alpha, kJsonNumber)
     << ", \"epsilon\": " << FormatNumber(mrpi_epsilon, kJsonNumber) << ",\n        \"extent\": {\"x1\": ["
     << FormatNumber(-Z.Support({-1, 0}), kJsonNumber) << ", " << FormatNumber(Z.Support({1, 0}), kJsonNumber)
     << "], \"x2\": [" << FormatNumber(-Z.Support({0, -1}), kJsonNumber) << ", "
     << FormatNumber(Z.Support({0, 1}), kJsonNumber) << "], \"Kx\": [" << FormatNumber(-Z.Support(-Kt), kJsonNumber)
     << ", " << FormatNumber(Z.Support(Kt), kJsonNumber) << "]},\n        \"vertices\": " << Vertices(Z)
     << ",\n        \"hrep\": " << HRep(Z) << "},\n";
  os << "  \"W\": {\"hrep\": " << HRep(s.W) << "},\n";
  os << "  \"X\": {\"x1_min\": " << FormatNumber(-s.X.Support({-1, 0}), kJsonNumber)
     << ", \"x2_min\": " << FormatNumber(-s.X.Support({0, -1}), kJsonNumber)
     << ", \"x2_max\": " << FormatNumber(s.X.Support({0, 1}), kJsonNumber) << "},\n";
  os << "  \"X_bar\": {\"x1_min\": " << FormatNumber(-s.Xbar.Support({-1, 0}), kJsonNumber)
     << ", \"x2_min\": " << FormatNumber(-s.Xbar.Support({0, -1}), kJsonNumber)
     << ", \"x2_max\": " << FormatNumber(s.Xbar.Support({0, 1}), kJsonNumber) << ", \"hrep\": " << HRep(s.Xbar)
     << "},\n";
  os << "  \"U\": [" << FormatNumber(s.U(0), kJsonNumber) << ", " << FormatNumber(s.U(1), kJsonNumber) << "],\n";
  os << "  \"U_bar\": [" << FormatNumber(s.Ubar(0), kJsonNumber) << ", " << FormatNumber(s.Ubar(1), kJsonNumber)
     << "],\n";
  os << "  \"X_f\": {\"kind\": \"" << (s.terminal_system.b.isZero() ? "nominal" : "robust")
     << "\", \"leader_accel_min\": "
     << FormatNumber(s.terminal_system.b.isZero() ? 0.0 : s.terminal_system.a_lo, kJsonNumber)
     << ", \"bounded\": " << (s.Xf.IsBounded() ? "true" : "false") << ", \"iterations\": " << s.xf_iterations
     << ", \"hrep\": " << HRep(s.Xf) << ", \"vertices\": " << Vertices(s.Xf) << "},\n";
  os << "  \"verification\": {\"dare_residual\": " << FormatNumber(s.lqr.dare_residual, kJsonNumber)
     << ", \"Z_rpi_violation\": " << FormatNumber(s.rpi_violation, kJsonNumber)
     << ", \"Z_is_rpi\": " << (s.rpi_violation <= 1e-9 ? "true" : "false")
     << ", \"X_f_invariance_violation\": " << FormatNumber(s.xf_invariance_violation, kJsonNumber)
     << ", \"X_f_constraint_violation\": " << FormatNumber(s.xf_constraint_violation, kJsonNumber)
     << ", \"X_f_is_invariant\": " << (s.xf_invariance_violation <= 1e-9 ? "true" : "false") << "}\n";
  os << "}\n";
}

}  // namespace ecodrive
