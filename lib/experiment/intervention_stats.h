#pragma once
/// @file How far the certified input is from the RL action: mean and 95th percentile of
/// |u_s − u_L| and the share of steps above kInterventionThreshold (metrics.csv, cases.csv,
/// summary.md all use these).

#include <limits>
#include <vector>

namespace ecodrive {

/// A step whose |u_s − u_L| exceeds this (m/s²) counts as an intervention.
constexpr double kInterventionThreshold = 0.1;

struct InterventionStats {
  int steps = 0;  ///< steps with an RL action
  double mean = std::numeric_limits<double>::quiet_NaN();        ///< mean |u_s − u_L|, m/s²
  double p95 = std::numeric_limits<double>::quiet_NaN();         ///< 95th percentile, m/s²
  double frac_above = std::numeric_limits<double>::quiet_NaN();  ///< share of steps > threshold
};

/// From |u_s − u_L| per step; non-finite entries (steps without an RL action) are skipped,
/// no finite entry gives NaN statistics. The percentile interpolates linearly between order
/// statistics (position 0.95 (n − 1), numpy's default).
InterventionStats SummariseInterventions(std::vector<double> abs_corrections);

}  // namespace ecodrive
