#include "lib/evaluate/evaluation_cases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/core/checksum.h"
#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/evaluate/recorded_follower.h"
#include "lib/run/atomic_file.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

std::string BaseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string DataPath(const std::string& data_dir, const std::string& rel) {
  if (!rel.empty() && rel.front() == '/') return rel;
  return data_dir + "/" + rel;
}

/// Identifies what a calibration table was computed from (a changed input invalidates it).
std::string CalibrationKey(const std::string& pairs_file, const IdmConfig& idm, const IdmCalibrationOptions& o) {
  std::ostringstream k;
  // The content hash, not name and size: an edit of the same length must invalidate it too.
  char content[24];
  std::snprintf(content, sizeof content, "%016llx", static_cast<unsigned long long>(Fnv1a64(ReadFileBytes(pairs_file))));
  k << std::setprecision(17) << "file=" << BaseName(pairs_file) << " fnv1a64=" << content << " idm=" << idm.max_accel << "," << idm.exponent << ","
    << idm.desired_speed << "," << idm.min_gap << "," << idm.comfortable_decel << "," << idm.gap_guard
    << " search=" << o.t_min << "," << o.t_max << "," << o.grid_points << "," << o.tolerance
    << " accept=" << o.accept_min << "," << o.accept_max;
  return k.str();
}

/// Last line of a calibration table: its row count and the hash of everything above, so a
/// truncated or edited table is never read as a valid (smaller) one.
std::string CalibrationTrailer(const std::string& body, std::size_t rows) {
  char t[80];
  std::snprintf(t, sizeof t, "# rows=%zu fnv1a64=%016llx\n", rows, static_cast<unsigned long long>(Fnv1a64(body)));
  return t;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string FormatT(double T) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << T;
  return s.str();
}

/// Steps of a case on `profile`: eval.episode_steps (0: the profile's length), never beyond
/// the recorded profile when `cap` is set.
int CaseSteps(const EvalConfig& e, const LeaderProfile& profile, bool cap) {
  const int own = std::max(1, profile.size() - 1);
  if (e.episode_steps <= 0) return own;
  return cap ? std::min(e.episode_steps, own) : e.episode_steps;
}

/// World seed of the case at position `i` of the full case list (before eval.max_cases
/// picks a subset), so a subset reproduces the full evaluation's rows of its drivers.
std::uint64_t CaseSeed(const EvalConfig& e, int i) {
  return static_cast<std::uint64_t>(e.seed) + static_cast<std::uint64_t>(i);
}

}  // namespace

std::vector<int> EvenlySpacedSubset(int n, int m) {
  std::vector<int> idx;
  if (m <= 0 || m >= n) {
    for (int i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (int i = 0; i < m; ++i)
    idx.push_back(static_cast<int>(static_cast<long long>(i) * n / m));
  return idx;
}

void WriteCalibrationCsv(const std::vector<IdmCalibrationResult>& results, const std::string& key,
                         const std::string& path) {
  std::ostringstream o;
  o << "# " << key << "\n";
  o << "event_id,time_headway,fit_rmse,n_samples,in_range,at_search_bound,duration_s,mean_follower_speed\n";
  auto exact = [](double v) { return FormatNumber(v, kExactNumber); };
  for (const auto& r : results)
    o << JoinCsvLine({std::to_string(r.event_id), exact(r.time_headway), exact(r.fit_rmse), std::to_string(r.n_samples),
                      r.in_range ? "1" : "0", r.at_search_bound ? "1" : "0", exact(r.duration_s),
                      exact(r.mean_follower_speed)});
  const std::string body = o.str();
  WriteFileAtomically(path, body + CalibrationTrailer(body, results.size()));
}

bool ReadCalibrationCsv(const std::string& path, const std::string& key, std::vector<IdmCalibrationResult>* out) {
  out->clear();
  if (!std::filesystem::exists(path)) return false;
  const std::string text = ReadFileBytes(path);
  if (text.rfind("# " + key + "\n", 0) != 0) return false;
  // The trailer must match the rows above it (a cut-off or edited cache is stale).
  const std::size_t trailer = text.rfind("# rows=");
  if (trailer == std::string::npos || trailer == 0) return false;
  const std::string body = text.substr(0, trailer);
  std::istringstream in(body);
  std::string line;
  std::getline(in, line);
  if (!std::getline(in, line)) throw std::runtime_error(path + ":2: missing header");
  int row = 2;
  std::vector<IdmCalibrationResult> results;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::istringstream s(line);
    IdmCalibrationResult r;
    char c[7];
    int in_range = 0, at_bound = 0;
    s >> r.event_id >> c[0] >> r.time_headway >> c[1] >> r.fit_rmse >> c[2] >> r.n_samples >> c[3] >> in_range >>
        c[4] >> at_bound >> c[5] >> r.duration_s >> c[6] >> r.mean_follower_speed;
    if (!s) throw std::runtime_error(path + ":" + std::to_string(row) + ": malformed calibration row");
    r.in_range = in_range != 0;
    r.at_search_bound = at_bound != 0;
    results.push_back(r);
  }
  if (text.substr(trailer) != CalibrationTrailer(body, results.size())) return false;
  *out = std::move(results);
  return true;
}

std::vector<IdmCalibrationResult> CalibrateOrLoad(const std::string& pairs_file, const IdmConfig& idm,
                                                  const IdmCalibrationOptions& options,
                                                  const std::string& cache_path, std::ostream* log) {
  const std::string key = CalibrationKey(pairs_file, idm, options);
  std::vector<IdmCalibrationResult> results;
  if (!cache_path.empty() && ReadCalibrationCsv(cache_path, key, &results)) {
    if (log) *log << "calibration: " << results.size() << " drivers read from " << cache_path << "\n";
    return results;
  }
  if (log && !cache_path.empty() && std::filesystem::exists(cache_path)) {
    *log << "calibration: " << cache_path << " was made from other data or settings, or is incomplete; calibrating again\n";
  }
  const auto pairs = LoadNgsimEventPairs(pairs_file);
  results = CalibrateIdmCases(pairs, IdmModel(idm), options);
  if (log) *log << "calibration: " << results.size() << " drivers fitted from " << pairs_file << "\n";
  if (!cache_path.empty()) WriteCalibrationCsv(results, key, cache_path);
  return results;
}

EvaluationCaseSet BuildEvaluationCases(const ExperimentConfig& config, const std::string& cache_dir,
                                       std::ostream* log) {
  const EvalConfig& e = config.eval;
  const double tau = config.world.dynamics.tau;
  const std::string data_dir = ResolveDataDir(config);
  EvaluationCaseSet set;
  set.protocol = e.protocol;
  auto pool = std::make_shared<LeaderPool>();

  std::vector<IdmCalibrationResult> accepted;
  if (e.protocol == EvalProtocol::kPaper || e.protocol == EvalProtocol::kPerEvent) {
    IdmCalibrationOptions opt;
    opt.accept_min = e.time_headway_min;
    opt.accept_max = e.time_headway_max;
    opt.threads = e.threads;
    const std::string cache = cache_dir.empty() ? std::string() : cache_dir + "/calibration.csv";
    set.calibration = CalibrateOrLoad(DataPath(data_dir, e.calibration_file), config.world.idm, opt, cache, log);
    for (const auto& r : set.calibration)
      if (r.time_headway >= e.time_headway_min && r.time_headway <= e.time_headway_max) accepted.push_back(r);
    set.calibrated_in_range = static_cast<int>(accepted.size());
  }

  if (e.protocol == EvalProtocol::kPaper) {
    LeaderPool loaded = LoadLeaderPool(e.leader, data_dir, tau, static_cast<std::uint64_t>(config.seed));
    LeaderProfile leader =
        loaded.profiles[static_cast<std::size_t>(e.leader_id < 0 ? 0 : loaded.IndexOfId(e.leader_id))];
    const int leader_id = leader.id;
    std::ostringstream d;
    d << leader.source << ", window [" << e.leader.window_start << ", "
      << e.leader.window_start + leader.duration() << "] s, " << leader.size() << " samples at tau = " << tau
      << " s, mean speed ";
    double sv = 0.0;
    for (double v : leader.speed) sv += v;
    d << std::fixed << std::setprecision(2) << sv / std::max(1, leader.size()) << " m/s";
    set.leader_description = d.str();
    pool->profiles.push_back(std::move(leader));
    for (int i : EvenlySpacedSubset(static_cast<int>(accepted.size()), e.max_cases)) {
      const auto& r = accepted[static_cast<std::size_t>(i)];
      EvaluationCase c;
      c.name = "driver_" + std::to_string(r.event_id);
      c.leader = e.leader.stitch ? "stitched_" + ChoiceText(e.leader.source)
                                 : ChoiceText(e.leader.source) + "_" + std::to_string(leader_id);
      c.event_id = r.event_id;
      c.profile_index = 0;
      c.time_headway = r.time_headway;
      c.fit_rmse = r.fit_rmse;
      c.steps = CaseSteps(e, pool->profiles[0], false);
      c.seed = CaseSeed(e, i);
      set.cases.push_back(c);
    }
  } else if (e.protocol == EvalProtocol::kPerEvent) {
    LeaderConfig lc;
    lc.source = LeaderSource::kNgsimEvents;
    lc.file = e.calibration_file;
    pool->profiles = LoadLeaderPool(lc, data_dir, tau, 0).profiles;
    set.leader_description = "each NGSIM event's own recorded leader (" + e.calibration_file + ")";
    if (e.event_split.modulus > 0) {
      std::ostringstream d;
      d << "; only events with event_id mod " << e.event_split.modulus << " in {";
      for (std::size_t k = 0; k < e.event_split.residues.size(); ++k) d << (k ? ", " : "") << e.event_split.residues[k];
      d << "}";
      set.leader_description += d.str();
      accepted.erase(std::remove_if(accepted.begin(), accepted.end(),
                                    [&](const auto& r) { return !e.event_split.Keeps(r.event_id); }),
                     accepted.end());
    }
    const LeaderPool& p = *pool;
    std::map<int, CarFollowingPair> pairs;  // the recorded followers
    for (auto& pair : LoadNgsimEventPairs(DataPath(data_dir, e.calibration_file))) pairs[pair.event_id] = std::move(pair);
    const EnergyModel energy(config.world.energy);
    for (int i : EvenlySpacedSubset(static_cast<int>(accepted.size()), e.max_cases)) {
      const auto& r = accepted[static_cast<std::size_t>(i)];
      EvaluationCase c;
      c.name = "event_" + std::to_string(r.event_id);
      c.leader = c.name;
      c.event_id = r.event_id;
      c.profile_index = p.IndexOfId(r.event_id);
      c.time_headway = r.time_headway;
      c.fit_rmse = r.fit_rmse;
      c.steps = CaseSteps(e, p.profiles[static_cast<std::size_t>(c.profile_index)], true);
      c.seed = CaseSeed(e, i);
      const auto follower = pairs.find(r.event_id);
      if (follower != pairs.end()) {
        const RecordedFollower rf = MeasureRecordedFollower(follower->second, energy, tau, c.steps, e.transient_s);
        c.recorded_follower_kj_per_km = rf.kj_per_km;
        c.recorded_follower_kj_per_km_steady = rf.kj_per_km_steady;
        c.recorded_follower_kj_per_km_steady_kinetic_neutral = rf.kj_per_km_steady_kinetic_neutral;
        if (e.start == EvalStart::kRecordedFollower) {
          c.gap_pc0 = rf.gap0_m;
          c.speed_c0 = rf.speed0;
        }
      }
      set.cases.push_back(c);
    }
  } else {  // leaders
    std::vector<EvaluationCase> all;
    std::ostringstream d;
    for (const auto& file : e.leader_files) {
      LeaderConfig lc;
      lc.source = LeaderSourceOfPath(file);
      lc.file = file;
      lc.window_start = e.leader_window_start;
      lc.window_length = e.leader_window_length;
      LeaderPool loaded = LoadLeaderPool(lc, data_dir, tau, 0);
      d << (d.tellp() > 0 ? ", " : "") << file << " (" << loaded.size() << " profile"
        << (loaded.size() == 1 ? "" : "s") << ")";
      for (auto& prof : loaded.profiles) {
        const int index = pool->size();
        const std::string base = Stem(file) + (loaded.size() > 1 ? "_" + std::to_string(prof.id) : "");
        pool->profiles.push_back(std::move(prof));
        for (double T : e.leader_time_headways) {
          EvaluationCase c;
          c.name = base + "_T" + FormatT(T);
          c.leader = base;
          c.profile_index = index;
          c.time_headway = T;
          c.fit_rmse = std::numeric_limits<double>::quiet_NaN();
          c.steps = CaseSteps(e, pool->profiles[static_cast<std::size_t>(index)], true);
          all.push_back(c);
        }
      }
    }
    set.leader_description = d.str();
    for (int i : EvenlySpacedSubset(static_cast<int>(all.size()), e.max_cases)) {
      set.cases.push_back(all[i]);
      set.cases.back().seed = CaseSeed(e, i);
    }
  }
  for (std::size_t i = 0; i < set.cases.size(); ++i) set.cases[i].index = static_cast<int>(i);
  set.pool = pool;
  if (set.cases.empty()) throw std::runtime_error("eval: no cases (protocol " + ChoiceText(e.protocol) + ")");
  return set;
}

}  // namespace ecodrive
