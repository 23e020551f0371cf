#include "lib/evaluate/steady_state_energy.h"

#include <cmath>
#include <limits>

namespace ecodrive {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

// The 1e-9 keeps k0 = transient_s / τ when that is an integer up to rounding (10 s / 0.5 s).
int FirstSteadyStep(double transient_s, double tau) { return static_cast<int>(std::ceil(transient_s / tau - 1e-9)); }

void SteadyStateTally::Add(int k, double s_c, double s_h, double power_c_W, double power_h_W, double gap_pc_after) {
  if (k < k0_) return;
  if (steps_ == 0) {
    s_c0_ = s_c;
    s_h0_ = s_h;
  }
  ++steps_;
  energy_c_J_ += power_c_W * tau_;
  energy_h_J_ += power_h_W * tau_;
  gap_sum_ += gap_pc_after;
}

void SteadyStateTally::End(double s_c, double s_h) {
  s_c_end_ = s_c;
  s_h_end_ = s_h;
}

double SteadyStateTally::cav_kj_per_km() const {
  const double d = s_c_end_ - s_c0_;
  return steps_ > 0 && d > 0.0 ? energy_c_J_ / d : kNaN;
}

double SteadyStateTally::hdv_kj_per_km() const {
  const double d = s_h_end_ - s_h0_;
  return steps_ > 0 && d > 0.0 ? energy_h_J_ / d : kNaN;
}

double SteadyStateTally::mean_gap_pc() const { return steps_ > 0 ? gap_sum_ / steps_ : kNaN; }

}  // namespace ecodrive
