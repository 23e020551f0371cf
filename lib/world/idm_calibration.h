#pragma once
/// @file Offline calibration of a recorded follower's IDM time headway T (SPEC §6, offline form).

#include <vector>

#include "lib/world/idm.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {

/// How T is searched.
struct IdmCalibrationOptions {
  double t_min = 0.1;          ///< search interval of T, s (wider than the accepted range)
  double t_max = 5.0;
  int grid_points = 50;        ///< coarse grid first (avoids local minima of the rollout error)
  double tolerance = 1e-4;     ///< golden-section bracket width at the end, s
  double accept_min = 0.5;     ///< in_range: T in [accept_min, accept_max]
  double accept_max = 3.0;
  int threads = 2;             ///< CalibrateIdmCases: worker threads
};

/// The fit of one event.
struct IdmCalibrationResult {
  int event_id = 0;
  double time_headway = 0.0;  ///< fitted T, s
  double fit_rmse = 0.0;      ///< RMSE of the spacing, m
  int n_samples = 0;          ///< compared samples (rows − 1)
  bool in_range = false;      ///< T within [accept_min, accept_max]
  bool at_search_bound = false;  ///< T at t_min or t_max (the optimum may lie outside)
  double duration_s = 0.0;
  double mean_follower_speed = 0.0;  ///< m/s
};

/// RMSE (m) of the spacing of an open-loop IDM rollout against the record: the follower
/// starts at the recorded gap and speed and follows the IDM (time headway T) behind the
/// recorded leader, whose position integrates v_leader with the trapezoidal rule; each
/// step uses the record's own interval and the stop clamp of the world's vehicles.
double IdmSpacingRmse(const CarFollowingPair& pair, const IdmModel& idm, double T);

/// T minimising IdmSpacingRmse: the best point of a coarse grid over [t_min, t_max], then a
/// golden-section search within one grid cell on each side of it.
IdmCalibrationResult CalibrateIdmTimeHeadway(const CarFollowingPair& pair, const IdmModel& idm,
                                             const IdmCalibrationOptions& options);

/// Calibrates every pair with `options.threads` std::threads; results in input order.
std::vector<IdmCalibrationResult> CalibrateIdmCases(const std::vector<CarFollowingPair>& pairs,
                                                    const IdmModel& idm,
                                                    const IdmCalibrationOptions& options);

}  // namespace ecodrive
