#include "lib/world/leader_loaders.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <sstream>

#include "lib/world/random.h"

namespace ecodrive {
namespace {

int IntegerField(const CsvTable& t, std::size_t r, std::size_t c) {
  const double x = t.rows[r][c];
  if (x != std::floor(x) || std::abs(x) > 1e9)
    throw DataError(t.Where(r, c) + "expected an integer, got " + std::to_string(x));
  return static_cast<int>(x);
}

/// Groups rows by the integer key in column `key_col`; a key's rows must be contiguous
/// and its times (column `time_col`) strictly increasing.
std::vector<std::pair<int, std::vector<std::size_t>>> GroupRows(const CsvTable& t, std::size_t key_col,
                                                                std::size_t time_col) {
  std::vector<std::pair<int, std::vector<std::size_t>>> groups;
  std::map<int, bool> seen;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const int key = IntegerField(t, r, key_col);
    if (groups.empty() || groups.back().first != key) {
      if (seen[key])
        throw DataError(t.Where(r, key_col) + "expected the rows of " + t.columns[key_col] + " " +
                        std::to_string(key) + " to be contiguous");
      seen[key] = true;
      groups.push_back({key, {}});
    } else {
      const std::size_t prev = groups.back().second.back();
      if (!(t.rows[r][time_col] > t.rows[prev][time_col]))
        throw DataError(t.Where(r, time_col) + "expected times increasing within " + t.columns[key_col] +
                        " " + std::to_string(key));
    }
    groups.back().second.push_back(r);
  }
  return groups;
}

void CheckSpeed(const CsvTable& t, std::size_t r, std::size_t c) {
  if (t.rows[r][c] < -0.5 || t.rows[r][c] > 80.0)
    throw DataError(t.Where(r, c) + "expected a speed in [-0.5, 80] m/s, got " + std::to_string(t.rows[r][c]));
}

// Spikes (e.g. 0 → 75 → 0 m/s in three rows) are no vehicle's motion: reject the row.
void CheckAccelerations(const CsvTable& t, const std::vector<std::size_t>& rows, std::size_t time_col,
                        std::size_t speed_col, double limit) {
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::size_t r = rows[i], q = rows[i - 1];
    const double dt = t.rows[r][time_col] - t.rows[q][time_col];
    const double a = (t.rows[r][speed_col] - t.rows[q][speed_col]) / dt;
    if (std::abs(a) > limit) {
      std::ostringstream m;
      m << t.Where(r, speed_col) << "expected a speed change of at most world.leader.accel_limit = " << limit
        << " m/s² from the previous row (line " << t.lines[q] << "), got " << t.rows[q][speed_col] << " → "
        << t.rows[r][speed_col] << " m/s in " << dt << " s (" << a << " m/s²): a speed spike";
      throw DataError(m.str());
    }
  }
}

// A profile needs two samples to have a duration (one row would be a zero-length event).
void CheckTwoSamples(const CsvTable& t, const std::vector<std::size_t>& rows, std::size_t key_col, const char* what) {
  if (rows.size() < 2) {
    throw DataError(t.Where(rows.front(), key_col) + "expected at least 2 samples per " + what + ", got " +
                    std::to_string(rows.size()));
  }
}

std::vector<double> Column(const CsvTable& t, const std::vector<std::size_t>& rows, std::size_t c) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r : rows) out.push_back(t.rows[r][c]);
  return out;
}

std::string BaseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

namespace {

/// The columns of a file of car-following pairs, one pair per key (NGSIM events, recorded
/// SUMO segments): the same checks and resampling for both.
struct PairLayout {
  const char* key;
  const char* gap;
  const char* gap_word;  ///< the gap, in messages
  const char* v_follower;
  const char* source;  ///< the profiles' source prefix
  const char* what;    ///< one pair, in messages
};
constexpr PairLayout kNgsimEventLayout{"event_id", "spacing_m", "spacing", "v_follower_mps", "ngsim_events", "event"};
constexpr PairLayout kRecordedLayout{"segment", "gap_m", "gap", "v_cav_mps", "recorded", "segment"};

std::vector<LeaderProfile> LoadPairLeaders(const std::string& path, double tau, double accel_limit,
                                           const PairLayout& layout) {
  const CsvTable t = ReadNumericCsv(path, {layout.key, "t_s", "v_leader_mps"});
  std::vector<LeaderProfile> out;
  for (const auto& [id, rows] : GroupRows(t, 0, 1)) {
    CheckTwoSamples(t, rows, 0, layout.what);
    for (std::size_t r : rows) CheckSpeed(t, r, 2);
    CheckAccelerations(t, rows, 1, 2, accel_limit);
    out.push_back(LeaderProfile::FromSpeeds(id, std::string(layout.source) + ":" + BaseName(path), tau,
                                            ResampleLinear(Column(t, rows, 1), Column(t, rows, 2), tau)));
  }
  return out;
}

std::vector<CarFollowingPair> LoadPairs(const std::string& path, const PairLayout& layout) {
  const CsvTable t = ReadNumericCsv(path, {layout.key, "t_s", layout.gap, layout.v_follower, "v_leader_mps"});
  std::vector<CarFollowingPair> out;
  for (const auto& [id, rows] : GroupRows(t, 0, 1)) {
    CheckTwoSamples(t, rows, 0, layout.what);
    for (std::size_t r : rows) {
      CheckSpeed(t, r, 3);
      CheckSpeed(t, r, 4);
      if (t.rows[r][2] < 0.0) {
        throw DataError(t.Where(r, 2) + "expected a " + layout.gap_word + " >= 0 m, got " + std::to_string(t.rows[r][2]));
      }
    }
    CarFollowingPair p;
    p.event_id = id;
    p.t_s = Column(t, rows, 1);
    p.gap_m = Column(t, rows, 2);
    p.v_follower = Column(t, rows, 3);
    p.v_leader = Column(t, rows, 4);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::vector<LeaderProfile> LoadNgsimEventLeaders(const std::string& path, double tau, double accel_limit) {
  return LoadPairLeaders(path, tau, accel_limit, kNgsimEventLayout);
}

std::vector<CarFollowingPair> LoadNgsimEventPairs(const std::string& path) { return LoadPairs(path, kNgsimEventLayout); }

std::vector<LeaderProfile> LoadRecordedLeaders(const std::string& path, double tau, double accel_limit) {
  return LoadPairLeaders(path, tau, accel_limit, kRecordedLayout);
}

std::vector<CarFollowingPair> LoadRecordedPairs(const std::string& path) { return LoadPairs(path, kRecordedLayout); }

std::vector<PlatoonLane> LoadNgsimPlatoons(const std::string& path, double tau, double accel_limit) {
  const CsvTable t = ReadNumericCsv(path, {"platoon_lane", "pos_from_rear", "t_s", "v_mps", "space_headway_m"});
  // Key = lane * 1000 + pos so that GroupRows checks contiguity of each vehicle.
  CsvTable keyed = t;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const int lane = IntegerField(t, r, 0);
    const int pos = IntegerField(t, r, 1);
    if (pos < 0 || pos >= 1000) throw DataError(t.Where(r, 1) + "expected a position in [0, 999]");
    keyed.rows[r][0] = lane * 1000.0 + pos;
  }
  std::map<int, PlatoonLane> lanes;
  for (const auto& [key, rows] : GroupRows(keyed, 0, 2)) {
    for (std::size_t r : rows) CheckSpeed(t, r, 3);
    CheckAccelerations(t, rows, 2, 3, accel_limit);
    const int lane = static_cast<int>(std::floor(key / 1000.0));
    PlatoonVehicle v;
    v.pos_from_rear = key - 1000 * lane;
    const auto times = Column(t, rows, 2);
    v.speed = ResampleLinear(times, Column(t, rows, 3), tau);
    v.space_headway = ResampleLinear(times, Column(t, rows, 4), tau);
    lanes[lane].lane = lane;
    lanes[lane].vehicles.push_back(std::move(v));
  }
  std::vector<PlatoonLane> out;
  for (auto& [lane, l] : lanes) {
    std::sort(l.vehicles.begin(), l.vehicles.end(),
              [](const PlatoonVehicle& a, const PlatoonVehicle& b) { return a.pos_from_rear < b.pos_from_rear; });
    std::size_t n = l.vehicles.front().speed.size();
    for (const auto& v : l.vehicles) n = std::min(n, v.speed.size());
    for (auto& v : l.vehicles) {
      v.speed.resize(n);
      v.space_headway.resize(n);
    }
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<LeaderProfile> LoadNgsimPlatoonLeaders(const std::string& path, double tau, double accel_limit) {
  std::vector<LeaderProfile> out;
  for (const auto& lane : LoadNgsimPlatoons(path, tau, accel_limit))
    out.push_back(LeaderProfile::FromSpeeds(lane.lane, "ngsim_platoons:" + BaseName(path), tau,
                                            lane.vehicles.back().speed));
  return out;
}

LeaderProfile LoadDriveCycle(const std::string& path, double tau, int id, double accel_limit) {
  const CsvTable t = ReadNumericCsv(path, {"time_s", "speed_mps"});
  std::vector<std::size_t> rows(t.rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r] = r;
    CheckSpeed(t, r, 1);
    if (r > 0 && !(t.rows[r][0] > t.rows[r - 1][0]))
      throw DataError(t.Where(r, 0) + "expected strictly increasing times");
  }
  CheckTwoSamples(t, rows, 0, "drive cycle");
  CheckAccelerations(t, rows, 0, 1, accel_limit);
  return LeaderProfile::FromSpeeds(id, "drive_cycle:" + BaseName(path), tau,
                                   ResampleLinear(Column(t, rows, 0), Column(t, rows, 1), tau));
}

LeaderProfile GenerateSyntheticLeader(const SyntheticLeaderConfig& c, double tau, std::uint64_t seed,
                                      int id) {
  SplitMix64 rng(StreamSeed(seed, 0x5157ULL + static_cast<std::uint64_t>(id)));
  const auto n = static_cast<std::size_t>(std::floor(c.duration / tau + 1e-9)) + 1;
  std::vector<double> v(n);
  double speed = std::min(c.initial_speed, c.max_speed), accel = 0.0;
  const double gain = 0.4;            // 1/s: first-order approach to the target speed
  const double dj = c.max_jerk * tau;  // largest change of acceleration per step
  enum class Mode { kTrack, kStopping, kHold } mode = Mode::kTrack;
  double target = speed, phase_left = 0.0, hold_left = 0.0;
  auto choose_phase = [&](bool allow_stop) {
    if (allow_stop && Uniform01(rng) < c.stop_probability) {
      mode = Mode::kStopping;
      target = -0.5;  // aims just below 0 so that the vehicle really stops
      return;
    }
    mode = Mode::kTrack;
    const double r = Uniform01(rng);
    if (!allow_stop) target = UniformReal(rng, 0.4 * c.max_speed, c.max_speed);  // drive off
    else if (r < 0.3) target = speed;                                            // cruise
    else if (r < 0.65) target = UniformReal(rng, speed, c.max_speed);              // accelerate
    else target = UniformReal(rng, 0.3 * speed, speed);                            // brake
    target = std::min(std::max(target, 0.0), c.max_speed);
    phase_left = UniformReal(rng, 8.0, 25.0);
  };
  for (std::size_t k = 0; k < n; ++k) {
    v[k] = speed;
    if (mode == Mode::kHold) {
      hold_left -= tau;
      if (hold_left > 0.0) continue;
      choose_phase(false);
    } else if (mode == Mode::kTrack && phase_left <= 0.0) {
      choose_phase(true);
    }
    phase_left -= tau;
    const double desired = std::max(-c.max_decel, std::min(c.max_accel, gain * (target - speed)));
    accel += std::max(-dj, std::min(dj, desired - accel));
    double next = speed + tau * accel;
    if (next <= 0.0) {  // standstill within this step: brake exactly to 0
      next = 0.0;
      accel = 0.0;
      if (mode == Mode::kStopping) {
        mode = Mode::kHold;
        hold_left = UniformReal(rng, 2.0, 8.0);
      }
    } else if (next > c.max_speed) {
      next = c.max_speed;
      accel = 0.0;
    }
    speed = next;
  }
  return LeaderProfile::FromSpeeds(id, "synthetic", tau, std::move(v));
}

std::string LeaderFilePath(const LeaderConfig& c, const std::string& data_dir) {
  if (c.source == LeaderSource::kSynthetic || c.source == LeaderSource::kPool) return {};
  if (c.source == LeaderSource::kRecorded && c.file.empty())
    throw std::invalid_argument("world.leader.file: source 'recorded' has no standard file (name a " +
                                std::string(kRecordedLeadersFilePrefix) + "*.csv of `ecodrive cosim`)");
  std::string rel = c.file;
  if (rel.empty()) {
    if (c.source == LeaderSource::kNgsimEvents)
      rel = "ngsim_i80_events/events.csv";
    else if (c.source == LeaderSource::kNgsimPlatoons)
      rel = "ngsim_i80_platoons/platoons.csv";
    else rel = "drive_cycles/udds.csv";
  }
  // Absolute, or relative to the working directory when written so (a file committed with
  // the project, e.g. ./results/traffic/leaders/…), else relative to the data directory.
  if (rel.front() == '/' || rel.rfind("./", 0) == 0 || rel.rfind("../", 0) == 0) return rel;
  return data_dir + "/" + rel;
}

LeaderSource LeaderSourceOfPath(const std::string& rel) {
  // A recorded file may be written anywhere (a run directory): its file name decides, first.
  if (BaseName(rel).find(kRecordedLeadersFilePrefix) != std::string::npos) return LeaderSource::kRecorded;
  if (rel.find("drive_cycles") != std::string::npos) return LeaderSource::kDriveCycle;
  if (rel.find("platoons") != std::string::npos) return LeaderSource::kNgsimPlatoons;
  if (rel.find("events") != std::string::npos) return LeaderSource::kNgsimEvents;
  throw std::invalid_argument("cannot tell the leader source of '" + rel +
                              "' (expected a path under drive_cycles/, ngsim_i80_platoons/ or ngsim_i80_events/, or a file named *" +
                              kRecordedLeadersFilePrefix + "*.csv)");
}

namespace {

/// Consecutive pieces of `length` s of `p` from `start` (a shorter rest is dropped).
std::vector<LeaderProfile> Pieces(const LeaderProfile& p, double start, double length) {
  std::vector<LeaderProfile> out;
  for (double t = start; t + length <= p.duration() + 1e-9; t += length) out.push_back(WindowProfile(p, t, length));
  return out;
}

LeaderPool LoadMixedPool(const LeaderConfig& c, const std::string& data_dir, double tau, std::uint64_t seed) {
  const double L = c.window_length;
  std::vector<LeaderProfile> parts;
  auto add = [&](std::vector<LeaderProfile> pieces, const std::string& what) {
    for (std::size_t j = 0; j < pieces.size(); ++j) {
      pieces[j].source = what + " part " + std::to_string(j);
      parts.push_back(std::move(pieces[j]));
    }
  };
  for (const std::string& file : c.pool_files) {
    LeaderConfig one;
    one.source = LeaderSourceOfPath(file);
    one.file = file;
    one.split = c.split;
    LeaderPool loaded = LoadLeaderPool(one, data_dir, tau, seed);
    const std::string name = std::filesystem::path(file).filename().string();
    if (one.source == LeaderSource::kRecorded) {
      // SUMO segments last 60–110 s (one trip of the highway): consecutive ones are stitched
      // until the group lasts L s, then cut into pieces of L s like a cycle (a segment of at
      // least L s alone is only cut).
      std::vector<LeaderProfile> group;
      double length = 0.0;
      std::string ids;
      for (std::size_t j = 0; j < loaded.profiles.size(); ++j) {
        length += loaded.profiles[j].duration();
        ids += (ids.empty() ? "" : ",") + std::to_string(loaded.profiles[j].id);
        group.push_back(std::move(loaded.profiles[j]));
        if (length + 1e-9 < L) continue;
        const LeaderProfile joined =
            group.size() == 1 ? group.front() : StitchProfiles(group, c.stitch_blend, 0, c.stitch_accel_bound);
        add(Pieces(joined, c.window_start, L), "recorded:" + name + " segments " + ids);
        group.clear();
        ids.clear();
        length = 0.0;
      }
    } else if (one.source == LeaderSource::kNgsimEvents) {
      // Events are 15–50 s: stitch consecutive ones until a group lasts L s.
      std::vector<LeaderProfile> group, stitched;
      double length = 0.0;
      std::string ids;
      for (LeaderProfile& e : loaded.profiles) {
        length += e.duration();
        ids += (ids.empty() ? "" : ",") + std::to_string(e.id);
        group.push_back(std::move(e));
        if (length + 1e-9 < L) continue;
        LeaderProfile s = WindowProfile(StitchProfiles(group, c.stitch_blend, 0, c.stitch_accel_bound), 0.0, L);
        s.source = "ngsim_events:" + name + " events " + ids;
        parts.push_back(std::move(s));
        group.clear();
        ids.clear();
        length = 0.0;
      }
    } else {
      for (const LeaderProfile& p : loaded.profiles)
        add(Pieces(p, c.window_start, L),
            ChoiceText(one.source) + ":" + name + (loaded.size() > 1 ? " " + std::to_string(p.id) : ""));
    }
  }
  for (int i = 0; i < c.pool_synthetic; ++i)
    add(Pieces(GenerateSyntheticLeader(c.synthetic, tau, seed, i), c.window_start, L), "synthetic " + std::to_string(i));
  if (parts.empty()) throw std::invalid_argument("world.leader: source 'pool' gave no profile of window_length " + std::to_string(L) + " s");
  LeaderPool pool;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    parts[i].id = static_cast<int>(i);
    pool.profiles.push_back(std::move(parts[i]));
  }
  return pool;
}

}  // namespace

LeaderPool LoadLeaderPool(const LeaderConfig& c, const std::string& data_dir, double tau,
                          std::uint64_t seed) {
  if (c.source == LeaderSource::kPool) return LoadMixedPool(c, data_dir, tau, seed);
  std::vector<LeaderProfile> all;
  const std::string path = LeaderFilePath(c, data_dir);
  if (c.source == LeaderSource::kSynthetic) {
    for (int i = 0; i < c.pool_size; ++i) all.push_back(GenerateSyntheticLeader(c.synthetic, tau, seed, i));
  } else if (c.source == LeaderSource::kNgsimEvents) {
    all = LoadNgsimEventLeaders(path, tau, c.accel_limit);
    all.erase(std::remove_if(all.begin(), all.end(), [&](const LeaderProfile& p) { return !c.split.Keeps(p.id); }),
              all.end());
  } else if (c.source == LeaderSource::kNgsimPlatoons) {
    all = LoadNgsimPlatoonLeaders(path, tau, c.accel_limit);
  } else if (c.source == LeaderSource::kDriveCycle) {
    all.push_back(LoadDriveCycle(path, tau, 0, c.accel_limit));
  } else if (c.source == LeaderSource::kRecorded) {
    all = LoadRecordedLeaders(path, tau, c.accel_limit);
  } else {
    throw std::invalid_argument("world.leader.source: unknown source '" + ChoiceText(c.source) + "'");
  }
  LeaderPool pool;
  if (c.ids.empty()) {
    pool.profiles = std::move(all);
  } else {
    LeaderPool everything{std::move(all)};
    for (int id : c.ids) pool.profiles.push_back(everything.profiles[static_cast<std::size_t>(everything.IndexOfId(id))]);
  }
  if (c.stitch && pool.profiles.size() > 1) {
    const int id = pool.profiles.front().id;
    pool.profiles = {StitchProfiles(pool.profiles, c.stitch_blend, id, c.stitch_accel_bound)};
  }
  for (auto& p : pool.profiles) p = WindowProfile(p, c.window_start, c.window_length);
  return pool;
}

}  // namespace ecodrive
