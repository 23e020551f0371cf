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

struct ControllersConfig {
  FollowerStopperConfig follower_stopper;

  template <class V>
  void Visit(V& v) {
    v.Field("follower_stopper", follower_stopper);
  }
};

}  // namespace ecodrive
