#include "lib/experiment/intervention_stats.h"

#include <algorithm>
#include <cmath>

namespace ecodrive {

InterventionStats SummariseInterventions(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  InterventionStats s;
  s.steps = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  int above = 0;
  for (double x : v) {
    sum += x;
    above += x > kInterventionThreshold ? 1 : 0;
  }
  s.mean = sum / s.steps;
  s.frac_above = static_cast<double>(above) / s.steps;
  const double pos = 0.95 * (s.steps - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  s.p95 = v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  return s;
}

}  // namespace ecodrive
