#include "lib/world/leader_profile.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ecodrive {

LeaderProfile LeaderProfile::FromSpeeds(int id, std::string source, double tau,
                                        std::vector<double> speeds) {
  if (speeds.empty()) throw std::invalid_argument("leader profile '" + source + "': no samples");
  LeaderProfile p;
  p.id = id;
  p.source = std::move(source);
  p.tau = tau;
  p.speed = std::move(speeds);
  for (double& v : p.speed) v = v < 0.0 ? 0.0 : v;  // measured speeds may dip below 0 by noise
  p.accel.resize(p.speed.size());
  for (std::size_t k = 0; k + 1 < p.speed.size(); ++k) p.accel[k] = (p.speed[k + 1] - p.speed[k]) / tau;
  p.accel.back() = 0.0;
  return p;
}

std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& y,
                                   double tau) {
  if (t.size() != y.size() || t.empty()) throw std::invalid_argument("ResampleLinear: bad sizes");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("ResampleLinear: times must increase");
  const double span = t.back() - t.front();
  const auto n = static_cast<std::size_t>(std::floor(span / tau + 1e-9)) + 1;
  std::vector<double> out(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = t.front() + tau * static_cast<double>(k);
    while (j + 2 < t.size() && t[j + 1] < tk) ++j;
    if (t.size() == 1) {
      out[k] = y[0];
      continue;
    }
    const double w = (tk - t[j]) / (t[j + 1] - t[j]);
    const double wc = w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w);
    out[k] = y[j] + wc * (y[j + 1] - y[j]);
  }
  return out;
}

LeaderProfile WindowProfile(const LeaderProfile& p, double start, double length) {
  if (start <= 0.0 && length <= 0.0) return p;
  const auto first = static_cast<std::size_t>(std::llround(start / p.tau));
  if (first >= p.speed.size()) {
    std::ostringstream m;
    m << "leader profile " << p.id << " (" << p.source << "): window_start " << start
      << " s is beyond its duration " << p.duration() << " s";
    throw std::invalid_argument(m.str());
  }
  std::size_t last = p.speed.size();
  if (length > 0.0) {
    last = std::min(last, first + static_cast<std::size_t>(std::llround(length / p.tau)) + 1);
  }
  return LeaderProfile::FromSpeeds(
      p.id, p.source, p.tau,
      std::vector<double>(p.speed.begin() + static_cast<std::ptrdiff_t>(first),
                          p.speed.begin() + static_cast<std::ptrdiff_t>(last)));
}

int LeaderPool::IndexOfId(int id) const {
  for (int i = 0; i < size(); ++i)
    if (profiles[static_cast<std::size_t>(i)].id == id) return i;
  std::ostringstream m;
  m << "no leader profile with id " << id << " in the pool (" << size() << " profiles";
  if (!profiles.empty()) m << ", ids " << profiles.front().id << " … " << profiles.back().id;
  m << ")";
  throw std::invalid_argument(m.str());
}

namespace {

// Part p's speeds from its second sample on, offset by `offset` fading linearly to 0 over
// `blend` seconds (clamped at 0).
std::vector<double> BlendedTail(const LeaderProfile& p, double offset, double blend) {
  std::vector<double> out;
  for (std::size_t i = 1; i < p.speed.size(); ++i) {
    const double t = p.tau * static_cast<double>(i);
    const double fade = blend > 0.0 ? std::max(0.0, 1.0 - t / blend) : 0.0;
    out.push_back(std::max(0.0, p.speed[i] + offset * fade));
  }
  return out;
}

// The largest |a| of the blend that exceeds `bound` where the part itself does not
// accelerate that hard (the blend, not the data, is to blame); 0 if there is none.
double WorstBlendExcess(const LeaderProfile& p, double junction_speed, const std::vector<double>& tail,
                        double bound) {
  double worst = 0.0, prev = junction_speed;
  for (std::size_t i = 0; i < tail.size(); ++i) {
    const double a = (tail[i] - prev) / p.tau;
    const double own = std::abs(p.speed[i + 1] - p.speed[i]) / p.tau;
    if (std::abs(a) > bound && std::abs(a) > own + 1e-9) worst = std::max(worst, std::abs(a));
    prev = tail[i];
  }
  return worst;
}

}  // namespace

LeaderProfile StitchProfiles(const std::vector<LeaderProfile>& parts, double blend_s, int id,
                             double accel_bound) {
  if (parts.empty()) throw std::invalid_argument("StitchProfiles: no profiles");
  if (!(accel_bound > 0.0)) throw std::invalid_argument("StitchProfiles: accel_bound must be > 0");
  const double tau = parts.front().tau;
  std::vector<double> v = parts.front().speed;
  std::string source = "stitched:" + parts.front().source;
  for (std::size_t j = 1; j < parts.size(); ++j) {
    const LeaderProfile& p = parts[j];
    if (std::abs(p.tau - tau) > 1e-12) throw std::invalid_argument("StitchProfiles: profiles differ in tau");
    if (p.speed.empty()) continue;
    const double offset = v.back() - p.speed.front();
    // A large speed difference at the seam would make the blend itself a hard-braking or
    // hard-accelerating leader: lengthen this seam's blend (in steps of τ) until it is not.
    double blend = blend_s;
    std::vector<double> tail = BlendedTail(p, offset, blend);
    while (WorstBlendExcess(p, v.back(), tail, accel_bound) > 0.0) {
      if (blend > p.duration()) {
        std::ostringstream m;
        m << "world.leader.stitch: the speeds of leader profiles " << parts[j - 1].id << " and " << p.id
          << " differ by " << std::abs(offset) << " m/s at their seam, and no blend within profile " << p.id
          << "'s " << p.duration() << " s keeps the stitched leader's acceleration within ±"
          << "world.leader.stitch_accel_bound = " << accel_bound
          << " m/s² (the leader bound the certifier assumes, mpc.leader_decel_max); reorder or "
             "choose other world.leader.ids";
        throw std::invalid_argument(m.str());
      }
      blend += tau;
      tail = BlendedTail(p, offset, blend);
    }
    v.insert(v.end(), tail.begin(), tail.end());
  }
  std::ostringstream ids;
  for (std::size_t j = 0; j < parts.size(); ++j) ids << (j ? "+" : "") << parts[j].id;
  return LeaderProfile::FromSpeeds(id, source + "[" + ids.str() + "]", tau, std::move(v));
}

}  // namespace ecodrive
