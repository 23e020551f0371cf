#pragma once
/// @file Config of `ecodrive falsify`: the search for a leader profile, within stated bounds,
/// that breaks the certified CAV's safety claim (lib/falsify/README.md).

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "lib/config/bounds.h"

namespace ecodrive {

struct FalsifyConfig {
  /// CAV controllers: rmpc, rmpc_rl (needs --policy), adversarial_max (certifies u_L = u_max
  /// at every step: the worst RL agent), adversarial_random (a seeded uniform u_L in U).
  std::vector<std::string> controllers = {"rmpc", "adversarial_max", "adversarial_random"};
  /// world.disturbance.predictor values searched (each is a separate arm).
  std::vector<std::string> predictors = {"constant_speed", "constant_accel", "noisy_truth"};
  /// world.dynamics.standstill_distance values d0 (m) searched.
  std::vector<double> standstill_distances = {0.0, 3.0};
  /// world.disturbance.pv_noise values searched (measurement modes: the leader's true motion
  /// obeys the bounds, the CAV's measurement is off by at most b_s, b_v).
  std::vector<std::string> noise = {"measurement_optimistic", "measurement_vertices"};
  /// Profile families: stop_and_go, oscillation, hard_stop, random_piecewise.
  std::vector<std::string> families = {"stop_and_go", "oscillation", "hard_stop", "random_piecewise"};
  /// The leader's true acceleration lies in [−(mpc.leader_decel_max + leader_decel_extra),
  /// leader_accel_max]; leader_decel_extra > 0 only for the negative control beyond the bound.
  double leader_accel_max = 2.5;
  double leader_decel_extra = 0.0;
  double speed_max = 35.0;          ///< leader speeds in [0, speed_max], CAV start speed too, m/s
  double hard_stop_speed_min = 20.0;  ///< hard stops brake from [hard_stop_speed_min, speed_max]
  double duration = 60.0;           ///< s per candidate (the profile; the episode runs as long)
  /// Start gap = the smallest brake-savable gap + start_gap_range·θ², θ ∈ [0, 1] (m).
  double start_gap_range = 40.0;
  int random_candidates = 600;      ///< random search: candidates over all arms together
  /// Local improvement: perturbations of the worst case found (per objective: gap, X).
  int improvement_steps = 200;
  double improvement_sigma = 0.15;  ///< initial perturbation of the normalised parameters
  std::int64_t seed = 1;

  template <class V>
  void Visit(V& v) {
    v.Field("controllers", controllers);
    v.Field("predictors", predictors);
    v.Field("standstill_distances", standstill_distances, NonNegative());
    v.Field("noise", noise);
    v.Field("families", families);
    v.Field("leader_accel_max", leader_accel_max, Positive());
    v.Field("leader_decel_extra", leader_decel_extra, NonNegative());
    v.Field("speed_max", speed_max, Positive());
    v.Field("hard_stop_speed_min", hard_stop_speed_min, NonNegative());
    v.Field("duration", duration, Positive());
    v.Field("start_gap_range", start_gap_range, NonNegative());
    v.Field("random_candidates", random_candidates, AtLeast(1));
    v.Field("improvement_steps", improvement_steps, NonNegative());
    v.Field("improvement_sigma", improvement_sigma, Positive());
    v.Field("seed", seed, NonNegative());
    v.Check(hard_stop_speed_min <= speed_max, "hard_stop_speed_min", "hard_stop_speed_min <= speed_max");
    v.Check(AllIn(controllers, {"rmpc", "rmpc_rl", "adversarial_max", "adversarial_random"}) && !controllers.empty(),
            "controllers", "a non-empty list of rmpc, rmpc_rl, adversarial_max, adversarial_random");
    v.Check(AllIn(predictors, {"constant_speed", "constant_accel", "noisy_truth", "truth"}) && !predictors.empty(),
            "predictors", "a non-empty list of constant_speed, constant_accel, noisy_truth, truth");
    v.Check(!standstill_distances.empty(), "standstill_distances", "at least one d0");
    v.Check(AllIn(noise, {"measurement", "measurement_vertices", "measurement_optimistic"}) && !noise.empty(),
            "noise", "a non-empty list of measurement, measurement_vertices, measurement_optimistic");
    v.Check(AllIn(families, {"stop_and_go", "oscillation", "hard_stop", "random_piecewise"}) && !families.empty(),
            "families", "a non-empty list of stop_and_go, oscillation, hard_stop, random_piecewise");
  }

 private:
  static bool AllIn(const std::vector<std::string>& values, std::initializer_list<const char*> allowed) {
    return std::all_of(values.begin(), values.end(), [&](const std::string& s) {
      return std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return s == a; });
    });
  }
};

}  // namespace ecodrive
