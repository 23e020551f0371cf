#pragma once
/// @file Speed profiles of the preceding vehicle (PV) and the pool the world draws from.

#include <memory>
#include <string>
#include <vector>

namespace ecodrive {

/// A PV speed profile sampled at τ: v(k) = speed[k], a(k) = (v(k+1) − v(k)) / τ, so that
/// the double integrator driven by a(k) reproduces the speeds exactly. Beyond the end the
/// leader keeps its last speed and a = 0. Immutable once built.
struct LeaderProfile {
  int id = 0;              ///< event id / platoon lane / index (see its loader)
  std::string source;      ///< e.g. "ngsim_events:events.csv", "synthetic"
  double tau = 0.5;        ///< sampling interval, s
  std::vector<double> speed;  ///< m/s, ≥ 0
  std::vector<double> accel;  ///< m/s², accel.back() = 0

  /// Builds a profile from speeds at τ and derives the accelerations.
  static LeaderProfile FromSpeeds(int id, std::string source, double tau, std::vector<double> speeds);

  int size() const { return static_cast<int>(speed.size()); }
  double duration() const { return tau * static_cast<double>(speed.size() > 0 ? speed.size() - 1 : 0); }
  /// v(k); the last speed for k ≥ size().
  double Speed(int k) const { return k < size() ? speed[static_cast<std::size_t>(k)] : speed.back(); }
  /// a(k); 0 for k ≥ size() − 1.
  double Accel(int k) const { return k < size() ? accel[static_cast<std::size_t>(k)] : 0.0; }
};

/// Linear interpolation of samples (times strictly increasing, any spacing) onto the
/// grid t0, t0 + τ, …, up to the last time (inclusive within 1e-9 s).
std::vector<double> ResampleLinear(const std::vector<double>& times, const std::vector<double>& values,
                                   double tau);

/// The part [start, start + length] (s) of a profile (length 0: to the end). Throws when
/// the window starts beyond the profile.
LeaderProfile WindowProfile(const LeaderProfile& profile, double start, double length);

/// Concatenates profiles into one (id `id`): the speeds of part j+1 get the offset
/// (v_end(j) − v_start(j+1))·max(0, 1 − t/blend_s) over its first blend_s seconds (t from
/// the part's start), so the speed is continuous at each junction and unchanged after
/// the blend; speeds are clamped at 0. The first sample of part j+1 replaces the last of j.
/// A seam whose blend would make the leader accelerate or brake harder than `accel_bound`
/// (m/s²) where the part itself does not is blended longer (blend_s + multiples of τ); if
/// no blend within the part's duration suffices, throws std::invalid_argument naming the
/// seam's profile ids and the speed difference.
LeaderProfile StitchProfiles(const std::vector<LeaderProfile>& parts, double blend_s, int id,
                             double accel_bound);

/// An immutable pool of profiles, shared between all envs of a world.
struct LeaderPool {
  std::vector<LeaderProfile> profiles;

  int size() const { return static_cast<int>(profiles.size()); }
  /// Index of the profile with this id; throws (listing what exists) when absent.
  int IndexOfId(int id) const;
};

using LeaderPoolPtr = std::shared_ptr<const LeaderPool>;

}  // namespace ecodrive
