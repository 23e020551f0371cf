#include "lib/run/checkpoint_store.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "lib/run/atomic_file.h"

namespace ecodrive {
namespace fs = std::filesystem;

std::optional<std::int64_t> CheckpointEpisodeFromName(const std::string& filename) {
  const std::string prefix = "ckpt-", suffix = ".bin";
  if (filename.size() <= prefix.size() + suffix.size()) return std::nullopt;
  if (filename.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  if (filename.compare(filename.size() - suffix.size(), suffix.size(), suffix) != 0) return std::nullopt;
  const std::string digits = filename.substr(prefix.size(), filename.size() - prefix.size() - suffix.size());
  if (digits.empty() || digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoll(digits);
}

CheckpointStore::CheckpointStore(fs::path dir, int keep) : dir_(std::move(dir)), keep_(keep) {
  if (keep_ < 1) throw std::invalid_argument("CheckpointStore: keep must be >= 1");
  fs::create_directories(dir_);
}

std::vector<fs::path> CheckpointStore::List() const {
  std::vector<std::pair<std::int64_t, fs::path>> found;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (!entry.is_regular_file()) continue;
    if (auto ep = CheckpointEpisodeFromName(entry.path().filename().string())) {
      found.emplace_back(*ep, entry.path());
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

fs::path CheckpointStore::Write(const Checkpoint& checkpoint) const {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt-%08lld.bin", static_cast<long long>(checkpoint.episode));
  const fs::path path = dir_ / name;
  WriteFileAtomically(path, SerializeCheckpoint(checkpoint));
  // Prune only after the new file is durable: at every instant a valid checkpoint exists.
  const auto all = List();
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep_) < all.size(); ++i) {
    std::error_code ec;
    fs::remove(all[i], ec);
  }
  return path;
}

CheckpointStore::LoadResult CheckpointStore::LoadNewestValid(std::uint64_t expected_config_hash) const {
  LoadResult result;
  // Temporaries of writes a killed process never finished (WriteFileAtomically's *.tmp.<pid>).
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (entry.path().filename().string().find(".bin.tmp.") != std::string::npos) {
      std::error_code ec;
      fs::remove(entry.path(), ec);
    }
  }
  const auto all = List();
  std::vector<std::string> skipped;  // "checkpoint X is <status>" waiting for the "; using Y"
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    ParsedCheckpoint parsed;
    try {
      parsed = ParseCheckpoint(ReadFileBytes(*it));
    } catch (const std::runtime_error&) {
      parsed.status = CheckpointStatus::kTruncated;
    }
    if (parsed.status != CheckpointStatus::kOk) {
      skipped.push_back("checkpoint " + it->filename().string() + " is " + ToString(parsed.status));
      std::error_code ec;
      fs::rename(*it, it->string() + ".corrupt", ec);
      PruneCorrupt();
      continue;
    }
    if (parsed.checkpoint.config_hash != expected_config_hash) {
      std::ostringstream msg;
      msg << "checkpoint " << it->string() << " was written for a different config (hash "
          << std::hex << parsed.checkpoint.config_hash << ", config.yaml gives " << expected_config_hash
          << "); refusing to resume. A run's config.yaml must stay byte for byte as the run wrote it (an "
             "edited comment or blank counts): undo the edit to resume, or start a new run with the edited config";
      throw std::runtime_error(msg.str());
    }
    for (const auto& s : skipped) result.messages.push_back(s + "; using " + it->filename().string());
    result.checkpoint = std::move(parsed.checkpoint);
    result.path = *it;
    return result;
  }
  for (const auto& s : skipped) result.messages.push_back(s + "; no valid checkpoint left");
  return result;
}

void CheckpointStore::PruneCorrupt() const {
  const std::string suffix = ".corrupt";
  std::vector<std::pair<std::int64_t, fs::path>> corrupt;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    if (auto ep = CheckpointEpisodeFromName(name.substr(0, name.size() - suffix.size()))) {
      corrupt.emplace_back(*ep, entry.path());
    }
  }
  std::sort(corrupt.begin(), corrupt.end());
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep_) < corrupt.size(); ++i) {
    std::error_code ec;
    fs::remove(corrupt[i].second, ec);
  }
}

void CheckpointStore::RemoveNewerThan(std::int64_t episode) const {
  for (const auto& p : List()) {
    if (CheckpointEpisodeFromName(p.filename().string()).value_or(-1) > episode) {
      std::error_code ec;
      fs::remove(p, ec);
    }
  }
}

}  // namespace ecodrive
