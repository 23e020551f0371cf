#include "lib/train/validation_tracker.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/train/policy_export.h"
#include "lib/rl/td3_agent.h"

namespace ecodrive {

ValidationTracker::ValidationTracker(const ExperimentConfig& config, LeaderPoolPtr pool,
                                     const std::filesystem::path& run_root)
    : config_(config),
      run_root_(run_root),
      validator_(config, std::move(pool)),
      log_(run_root / "validation.csv",
           {"episode", "mean_return", "mean_holistic_kj_per_km", "mean_cav_kj_per_km", "mean_hdv_kj_per_km",
            "mean_holistic_kj_per_km_steady", "mean_gap_pc_steady",
            "collisions", "constraint_violations", "fallbacks", "score", "best", "validation_time_s",
            "wall_time_s"}) {}

void ValidationTracker::Start() { log_.Start(); }

bool ValidationTracker::Due(std::int64_t episodes_done) const {
  const int every = config_.train.validation.every_episodes;
  return every > 0 && episodes_done / every > last_validated_episodes_ / every;
}

ValidationResult ValidationTracker::Validate(Td3Agent& agent, std::int64_t episodes_done, double wall_time_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const ValidationResult r =
      validator_.Run([&agent](const float* obs, int count, float* actions) { agent.Act(obs, count, actions); });
  last_validated_episodes_ = episodes_done;
  // A non-finite policy (the certifier replaces its NaN actions by the RMPC) is never the best.
  const double gap_bound = config_.train.validation.max_mean_gap_pc;
  const bool within_gap_bound = gap_bound <= 0.0 || r.mean_gap_pc_steady <= gap_bound;  // NaN: not within
  const bool eligible = episodes_done >= config_.train.validation.start_episode && r.collisions == 0 &&
                        r.constraint_violations == 0 && within_gap_bound && std::isfinite(r.score) &&
                        agent.ParametersFinite();
  const bool best = eligible && (!has_best() || r.score > best_.score);
  if (best) {
    best_.score = r.score;
    best_.episode = episodes_done;
    best_.actor = agent.ActorParameters();
    ExportBest(agent, best_policy_path());
  }
  if (config_.train.validation.keep_policies) {
    char name[40];
    std::snprintf(name, sizeof name, "ep-%08lld.pt", static_cast<long long>(episodes_done));
    std::filesystem::create_directories(run_root_ / "validated");
    ExportTrainedPolicy(agent, config_, run_root_ / "validated" / name);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log_.Append({static_cast<double>(episodes_done), r.mean_return, r.mean_holistic_kj_per_km, r.mean_cav_kj_per_km,
               r.mean_hdv_kj_per_km, r.mean_holistic_kj_per_km_steady, r.mean_gap_pc_steady,
               static_cast<double>(r.collisions), static_cast<double>(r.constraint_violations),
               static_cast<double>(r.fallbacks), r.score, best ? 1.0 : 0.0, seconds, wall_time_s + seconds});
  return r;
}

void ValidationTracker::ExportBest(const Td3Agent& agent, const std::filesystem::path& path) const {
  if (!has_best()) throw std::runtime_error("no validated policy yet (train.validation.every_episodes)");
  ExportTrainedPolicy(agent, best_.actor, config_, path);
}

namespace {

constexpr const char* kSection = "checkpoint section 'validation'";

void PutBest(std::ostream& w, const BestValidatedPolicy& best) {
  binary_io::Write<std::int64_t>(w, best.episode);
  binary_io::Write<double>(w, best.score);
  binary_io::WriteVector(w, best.actor);
}

BestValidatedPolicy GetBest(std::istream& r) {
  BestValidatedPolicy best;
  best.episode = binary_io::Read<std::int64_t>(r, kSection);
  best.score = binary_io::Read<double>(r, kSection);
  best.actor = binary_io::ReadVector<float>(r, kSection);
  if (best.episode >= 0 && best.actor.empty()) {
    throw std::runtime_error(std::string(kSection) + " is inconsistent");
  }
  return best;
}

}  // namespace

BestValidatedPolicy ReadBestValidatedPolicy(const std::string& validation_section) {
  std::istringstream r(validation_section);
  return GetBest(r);
}

std::string ValidationTracker::Bytes() const {
  std::ostringstream w;
  PutBest(w, best_);
  binary_io::Write<std::int64_t>(w, last_validated_episodes_);
  binary_io::WriteString(w, log_.text());
  return w.str();
}

void ValidationTracker::LoadBytes(const std::string& bytes, const Td3Agent& agent) {
  std::istringstream r(bytes);
  best_ = GetBest(r);
  last_validated_episodes_ = binary_io::Read<std::int64_t>(r, kSection);
  log_.Restore(binary_io::ReadString(r, kSection));
  if (!binary_io::AtEnd(r)) throw std::runtime_error(std::string(kSection) + " is inconsistent");
  // best_policy.pt may be newer than the checkpoint (written after it); make it match again.
  if (has_best()) {
    ExportBest(agent, best_policy_path());
  } else {
    std::error_code ec;
    std::filesystem::remove(best_policy_path(), ec);
  }
}

}  // namespace ecodrive
