#pragma once
/// @file Config of the tube-based robust MPC certification layer (SPEC §9).

#include <string>

#include "lib/config/bounds.h"

namespace ecodrive {

/// Ipopt options of the certification QP.
struct IpoptConfig {
  double tol = 1e-8;
  int max_iter = 100;
  int print_level = 0;
  bool warm_start = true;
  /// Ipopt's max_cpu_time (s): a solve that needs longer ends as a solver failure (the
  /// step falls back). Ipopt 3.11 measures the CPU time of the whole process.
  double max_cpu_time = 0.2;

  template <class V>
  void Visit(V& v) {
    v.Field("tol", tol, Positive());
    v.Field("max_cpu_time", max_cpu_time, Positive());
    v.Field("max_iter", max_iter, AtLeast(1));
    v.Field("print_level", print_level, Between(0, 12));
    v.Field("warm_start", warm_start);
  }
};

struct MpcConfig {
  int horizon = 50;             ///< N
  double q1 = 1.0, q2 = 1.0;    ///< Q = diag(q1, q2)
  double r = 1.0;               ///< R
  double r_l = 50.0;            ///< weight pulling ū₀ towards the RL action
  double disturbance_bound = 0.3;  ///< c_w of W = {‖w‖∞ ≤ c_w}
  double x1_min = -2.0;         ///< X: x1 ≥ x1_min (m)
  double x2_min = -5.0;         ///< X: x2_min ≤ x2 ≤ x2_max (m/s)
  double x2_max = 5.0;
  double u_min = -3.0;          ///< U: u_min ≤ u_c ≤ u_max (m/s²)
  double u_max = 3.0;
  double mrpi_epsilon = 1e-4;   ///< ε of the Raković et al. outer approximation of Z
  int terminal_max_iterations = 500;  ///< Gilbert–Tan iterations for X_f
  /// QP solver of each certification: "active_set" (the verified active-set fast path only,
  /// bounded time; a step it cannot decide within active_set_max_iterations falls back) or
  /// "ipopt" (the reference: Ipopt under ipopt.max_cpu_time, its point polished by the active
  /// set; Ipopt's point itself only if it satisfies the constraints exactly).
  std::string solver = "active_set";
  /// Cap on the active-set changes per certification (0: 6·(N + 2)); bounds the decision time.
  int active_set_max_iterations = 0;
  int threads = 2;              ///< certification worker threads (batch calls)
  IpoptConfig ipopt;

  template <class V>
  void Visit(V& v) {
    v.Field("horizon", horizon, Between(1, 1000));  // the condensed QP is O(N²) in memory
    v.Field("q1", q1, Positive());
    v.Field("q2", q2, Positive());
    v.Field("r", r, Positive());
    v.Field("r_l", r_l, NonNegative());
    v.Field("disturbance_bound", disturbance_bound, NonNegative());
    v.Field("x1_min", x1_min, Any());
    v.Field("x2_min", x2_min, Any());
    v.Field("x2_max", x2_max, Any());
    v.Field("u_min", u_min, Any());
    v.Field("u_max", u_max, Any());
    v.Field("mrpi_epsilon", mrpi_epsilon, Positive());
    v.Field("terminal_max_iterations", terminal_max_iterations, AtLeast(1));
    v.Choice("solver", solver, {"active_set", "ipopt"});
    v.Field("active_set_max_iterations", active_set_max_iterations, NonNegative());
    v.Field("threads", threads, AtLeast(1));
    v.Field("ipopt", ipopt);
    v.Check(x2_min < x2_max, "x2_max", "x2_max > x2_min");
    v.Check(u_min < u_max, "u_max", "u_max > u_min");
  }
};

}  // namespace ecodrive
