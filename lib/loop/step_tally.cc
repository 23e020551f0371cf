#include "lib/loop/step_tally.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>

#include "lib/core/binary_io.h"

namespace ecodrive {

double StepRecord::Correction() const { return std::isfinite(u_L) ? std::abs(u_s - u_L) : std::numeric_limits<double>::quiet_NaN(); }

bool StepRecord::Intervened() const { return Correction() > kInterventionThreshold; }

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

void StepTally::Add(const StepRecord& r) {
  ++steps;
  if (r.Violation()) ++violation_steps;
  if (r.judged && !r.x_next_in_X) ++state_violations;
  if (r.judged && r.x_in_X && !r.x_next_in_X) ++exits_from_X;
  if (!r.u_applied_in_U) ++input_violations;
  if (IsFallback(r.status)) {
    ++fallbacks;
    switch (*r.status) {
      case CertificationStatus::kFallbackShiftedPlan: ++fallbacks_shifted_plan; break;
      case CertificationStatus::kBackupBrake: ++fallbacks_backup_brake; break;
      case CertificationStatus::kInvalidInput: ++fallbacks_invalid_input; break;
      default: ++fallbacks_linear_feedback;  // fallback_linear_feedback, infeasible
    }
  }
  if (r.Intervened()) ++interventions;
  if (r.TubeFlag()) ++tube_flags;
  if (r.judged && r.w_in_W.value_or(false) && !r.x_next_in_X && r.status == CertificationStatus::kCertified)
    ++violations_certified_in_W;
  if (r.preview_beyond_bound) ++preview_flags;
  if (r.prediction_error) ++prediction_error_flags;
  certify_ms_sum += r.certify_ms;
  certify_ms_max = std::max(certify_ms_max, r.certify_ms);
  if (std::isfinite(r.u_L)) corrections.push_back(r.Correction());
}

namespace {
// Every counter of StepTally, in the order Save writes them.
template <class Tally, class F>
void ForEachCounter(Tally& t, F&& f) {
  for (auto* c : {&t.steps, &t.violation_steps, &t.state_violations, &t.exits_from_X, &t.input_violations,
                  &t.fallbacks, &t.fallbacks_shifted_plan, &t.fallbacks_backup_brake, &t.fallbacks_linear_feedback,
                  &t.fallbacks_invalid_input, &t.interventions, &t.tube_flags, &t.violations_certified_in_W,
                  &t.preview_flags, &t.prediction_error_flags})
    f(c);
}
}  // namespace

void StepTally::Save(std::ostream& out) const {
  ForEachCounter(*this, [&](const int* c) { binary_io::Write<std::int32_t>(out, *c); });
  binary_io::Write<double>(out, certify_ms_sum);
  binary_io::Write<double>(out, certify_ms_max);
  binary_io::WriteVector(out, corrections);
}

void StepTally::Load(std::istream& in, const char* what) {
  ForEachCounter(*this, [&](int* c) { *c = binary_io::Read<std::int32_t>(in, what); });
  certify_ms_sum = binary_io::Read<double>(in, what);
  certify_ms_max = binary_io::Read<double>(in, what);
  binary_io::ReadVector(in, &corrections, what);
}

}  // namespace ecodrive
