#include "lib/world/time_headway_estimator.h"

#include <cmath>
#include <istream>
#include <ostream>

#include "lib/core/binary_io.h"

namespace ecodrive {
namespace {
constexpr const char* kState = "world state: time-headway estimator";
}  // namespace

void TimeHeadwayEstimatorState::Save(std::ostream& out) const {
  for (double c : q) binary_io::Write(out, c);
  binary_io::Write(out, count);
  binary_io::Write(out, head);
  binary_io::WriteVector(out, ring);
  binary_io::Write(out, estimate);
}

void TimeHeadwayEstimatorState::Load(std::istream& in) {
  for (double& c : q) c = binary_io::Read<double>(in, kState);
  count = binary_io::Read<int>(in, kState);
  head = binary_io::Read<int>(in, kState);
  binary_io::ReadVector(in, &ring, kState);
  estimate = binary_io::Read<double>(in, kState);
}

TimeHeadwayEstimator::TimeHeadwayEstimator(const EstimatorConfig& e, const IdmConfig& idm,
                                           double tau)
    : idm_(idm),
      tau_(tau),
      initial_(e.initial),
      t_min_(e.min),
      t_max_(e.max),
      window_(e.window),
      min_samples_(e.min_samples) {}

void TimeHeadwayEstimator::Reset(TimeHeadwayEstimatorState* st) const {
  for (double& c : st->q) c = 0.0;
  st->count = 0;
  st->head = 0;
  st->ring.assign(static_cast<std::size_t>(3 * window_), 0.0);
  st->estimate = initial_;
}

void TimeHeadwayEstimator::Update(TimeHeadwayEstimatorState* st, double v, double gap,
                                  double v_leader, double v_next) const {
  if (!(v_next > 0.0)) return;  // the stop clamp distorts a_obs (see class comment)
  const double a_obs = (v_next - v) / tau_;
  const double dv = v - v_leader;
  const double s = gap > idm_.gap_guard() ? gap : idm_.gap_guard();
  const double g = idm_.max_accel() / (s * s);
  const double e = a_obs - idm_.max_accel() * (1.0 - idm_.FreeRoadTerm(v));
  const double k = dv * idm_.inv_2sqrt_ab();  // s* = s0 + max(0, v (T + k))
  double alpha, beta = 0.0, gamma = 0.0;
  const double t_c = -k;  // clipped for T < t_c (when v > 0)
  const bool unclipped = v > 0.0 && (t_c <= t_min_ ? true : (t_c >= t_max_ ? false : st->estimate >= t_c));
  if (unclipped) {
    const double c = idm_.min_gap() + v * k;
    alpha = e + g * c * c;
    beta = 2.0 * g * c * v;
    gamma = g * v * v;
  } else {
    alpha = e + g * idm_.min_gap() * idm_.min_gap();
  }
  auto add = [st](double a, double b, double c, double sign) {
    st->q[0] += sign * a * a;
    st->q[1] += sign * 2.0 * a * b;
    st->q[2] += sign * (b * b + 2.0 * a * c);
    st->q[3] += sign * 2.0 * b * c;
    st->q[4] += sign * c * c;
  };
  if (window_ > 0) {
    double* slot = &st->ring[static_cast<std::size_t>(3 * st->head)];
    if (st->count == window_) {
      add(slot[0], slot[1], slot[2], -1.0);
      --st->count;
    }
    slot[0] = alpha;
    slot[1] = beta;
    slot[2] = gamma;
    st->head = (st->head + 1) % window_;
  }
  add(alpha, beta, gamma, 1.0);
  ++st->count;
  if (st->count >= min_samples_) st->estimate = Minimise(st->q, st->estimate);
}

double TimeHeadwayEstimator::Minimise(const double q[5], double fallback) const {
  auto value = [q](double T) { return (((q[4] * T + q[3]) * T + q[2]) * T + q[1]) * T; };
  const double scale = std::abs(q[1]) + std::abs(q[2]) + std::abs(q[3]) + std::abs(q[4]);
  if (!(scale > 0.0) || !std::isfinite(scale)) return fallback;
  double best_t = t_min_, best = value(t_min_);
  const double at_max = value(t_max_);
  if (at_max < best) { best = at_max; best_t = t_max_; }
  double roots[3];
  const int n = RealCubicRoots(4.0 * q[4], 3.0 * q[3], 2.0 * q[2], q[1], roots);
  for (int i = 0; i < n; ++i) {
    const double t = roots[i];
    if (t > t_min_ && t < t_max_) {
      const double f = value(t);
      if (f < best) { best = f; best_t = t; }
    }
  }
  return best_t;
}

int RealCubicRoots(double a, double b, double c, double d, double roots[3]) {
  const double size = std::abs(b) + std::abs(c) + std::abs(d);
  int n = 0;
  if (std::abs(a) <= 1e-14 * size) {
    if (std::abs(b) <= 1e-14 * (std::abs(c) + std::abs(d))) {
      if (c == 0.0) return 0;
      roots[0] = -d / c;
      return 1;
    }
    const double disc = c * c - 4.0 * b * d;
    if (disc < 0.0) return 0;
    // Numerically stable quadratic formula.
    const double qq = -0.5 * (c + std::copysign(std::sqrt(disc), c));
    roots[n++] = qq / b;
    if (qq != 0.0) roots[n++] = d / qq;
    return n;
  }
  const double B = b / a, C = c / a, D = d / a;
  const double p = C - B * B / 3.0;
  const double q = 2.0 * B * B * B / 27.0 - B * C / 3.0 + D;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  const double shift = -B / 3.0;
  if (disc > 0.0) {
    const double sq = std::sqrt(disc);
    roots[n++] = std::cbrt(-0.5 * q + sq) + std::cbrt(-0.5 * q - sq) + shift;
  } else if (p == 0.0) {
    roots[n++] = shift;
  } else {
    const double r = std::sqrt(-p / 3.0);
    double arg = -q / (2.0 * r * r * r);
    arg = arg < -1.0 ? -1.0 : (arg > 1.0 ? 1.0 : arg);
    const double phi = std::acos(arg);
    for (int k = 0; k < 3; ++k) roots[n++] = 2.0 * r * std::cos((phi - 2.0 * M_PI * k) / 3.0) + shift;
  }
  // Two Newton steps against the original cubic remove the closed form's rounding.
  for (int i = 0; i < n; ++i) {
    for (int it = 0; it < 2; ++it) {
      const double x = roots[i];
      const double f = ((a * x + b) * x + c) * x + d;
      const double df = (3.0 * a * x + 2.0 * b) * x + c;
      if (df != 0.0) roots[i] = x - f / df;
    }
  }
  return n;
}

}  // namespace ecodrive
