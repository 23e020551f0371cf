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

LeaderProfile StitchProfiles(const std::vector<LeaderProfile>& parts, double blend_s, int id) {
  if (parts.empty()) throw std::invalid_argument("StitchProfiles: no profiles");
  const double tau = parts.front().tau;
  std::vector<double> v = parts.front().speed;
  std::string source = "stitched:" + parts.front().source;
  for (std::size_t j = 1; j < parts.size(); ++j) {
    const LeaderProfile& p = parts[j];
    if (std::abs(p.tau - tau) > 1e-12) throw std::invalid_argument("StitchProfiles: profiles differ in tau");
    if (p.speed.empty()) continue;
    const double offset = v.back() - p.speed.front();
    for (std::size_t i = 1; i < p.speed.size(); ++i) {
      const double t = tau * static_cast<double>(i);
      const double fade = blend_s > 0.0 ? std::max(0.0, 1.0 - t / blend_s) : 0.0;
      v.push_back(std::max(0.0, p.speed[i] + offset * fade));
    }
  }
  std::ostringstream ids;
  for (std::size_t j = 0; j < parts.size(); ++j) ids << (j ? "+" : "") << parts[j].id;
  return LeaderProfile::FromSpeeds(id, source + "[" + ids.str() + "]", tau, std::move(v));
}

}  // namespace ecodrive
