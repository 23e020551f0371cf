#pragma once
/// @file The SPEC §7 observation of a following vehicle, defined once for every world (the
/// vectorised world, SUMO's CAVs) and every consumer of its size (policies, VecEnv).

#include "lib/config/world_config.h"

namespace ecodrive {

/// The observation size of a scenario: C has a follower behind the CAV (5), A and B do not (3).
inline int ObservationDim(WorldScenario scenario) { return scenario == WorldScenario::kC ? 5 : 3; }

/// The observation of a vehicle at speed v behind a leader (gap gap_front, speed v_front) and,
/// for dim 5, ahead of a follower (gap gap_back, speed v_back): [gap_front, gap_back,
/// v_front − v, v, v_back] (dim 5) or [gap_front, v_front − v, v] (dim 3), physical units.
inline void WriteFollowingObservation(int dim, double gap_front, double gap_back, double v_front, double v,
                                      double v_back, double* out) {
  if (dim == 5) {
    out[0] = gap_front;
    out[1] = gap_back;
    out[2] = v_front - v;
    out[3] = v;
    out[4] = v_back;
  } else {
    out[0] = gap_front;
    out[1] = v_front - v;
    out[2] = v;
  }
}

}  // namespace ecodrive
