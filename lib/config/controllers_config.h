#pragma once
/// @file Parameters of the controllers that have some (config `controllers`); the IDM's are
/// world.idm (the same model drives the HDV).

#include "lib/config/bounds.h"

namespace ecodrive {

/// FollowerStopper (Stern et al. 2018): the command speed U it drives at when the gap is large.
struct FollowerStopperConfig {
  double command_speed = 30.0;  ///< U, m/s (a highway speed: above the leaders', so it follows them)

  template <class V>
  void Visit(V& v) {
    v.Field("command_speed", command_speed, Positive());
  }
};

/// The keep-up guard of a learned policy's proposal (rl, rmpc_rl, training): beyond a time gap
/// the policy may not fall further behind. With s the gap and s_max = standstill_gap +
/// time_gap_max v_c: for s > s_max, u_L ← max(u_L, min(u_floor, u_max)) with u_floor =
/// (v_p + catch_up_speed min(1, (s − s_max)/catch_up_distance) − v_c)/response_time. Off by
/// default (the paper's policies have none). It binds only the proposal: the certifier still
/// decides u_s.
struct KeepUpGuardConfig {
  bool enabled = false;
  double time_gap_max = 2.5;       ///< s: the paper's efficiency band (r_t = 0 up to a 2.5 s time gap)
  double standstill_gap = 3.0;     ///< m
  double catch_up_speed = 1.0;     ///< m/s above the leader's speed when far behind (Stern et al.'s v_catch)
  double catch_up_distance = 23.0; ///< m beyond s_max over which the catch-up speed ramps in (their g_u − g_l)
  double response_time = 2.0;      ///< s to reach the reference speed

  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled);
    v.Field("time_gap_max", time_gap_max, Positive());
    v.Field("standstill_gap", standstill_gap, NonNegative());
    v.Field("catch_up_speed", catch_up_speed, NonNegative());
    v.Field("catch_up_distance", catch_up_distance, Positive());
    v.Field("response_time", response_time, Positive());
  }
};

struct ControllersConfig {
  FollowerStopperConfig follower_stopper;
  KeepUpGuardConfig policy_keep_up;  ///< the learned policies' proposal guard

  template <class V>
  void Visit(V& v) {
    v.Field("follower_stopper", follower_stopper);
    v.Field("policy_keep_up", policy_keep_up);
  }
};

}  // namespace ecodrive
