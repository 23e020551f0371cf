#include "lib/run/run_directory.h"

#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/core/checksum.h"

namespace ecodrive {
namespace fs = std::filesystem;

namespace {

// WriteFileAtomically's "<name>.tmp.<pid>" (a writer killed mid-write leaves one).
bool IsTemporaryName(const std::string& name) {
  const auto tmp = name.rfind(".tmp.");
  return tmp != std::string::npos && tmp + 5 < name.size() &&
         name.find_first_not_of("0123456789", tmp + 5) == std::string::npos;
}

// Empty but for a lock file, temporaries and an empty checkpoints/ (what a trainer killed
// before it wrote config.yaml leaves behind; such a directory holds no run).
bool IsEmptyRunDirectory(const fs::path& root) {
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (name == RunLock::kFileName || IsTemporaryName(name)) continue;
    if (name == "checkpoints" && entry.is_directory() && fs::is_empty(entry.path())) continue;
    return false;
  }
  return true;
}

// Only called under the run's lock, so no live writer owns a temporary.
void RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (IsTemporaryName(entry.path().filename().string())) fs::remove(entry.path(), ec);
  }
}

void RequireEmpty(const fs::path& root) {
  if (!IsEmptyRunDirectory(root)) {
    throw std::runtime_error("run directory '" + root.string() +
                             "' already exists and is not empty; choose another --out, or continue "
                             "it with: ecodrive train --resume " + root.string());
  }
}

}  // namespace

RunDirectory RunDirectory::Create(const fs::path& root, const ExperimentConfig& config) {
  std::error_code ec;
  if (fs::exists(root, ec)) {
    if (!fs::is_directory(root, ec)) {
      throw std::runtime_error("run directory '" + root.string() + "' exists and is not a directory");
    }
    RequireEmpty(root);  // before locking: never leave a lock file in someone else's directory
  }
  fs::create_directories(root);
  RunDirectory run(root);
  run.lock_ = std::make_shared<const RunLock>(root);
  RequireEmpty(root);  // again under the lock: two concurrent `train --out` create one run
  RemoveStaleTemporaries(root);
  // config.yaml first: a kill right after it leaves a resumable run, never a dead end.
  WriteFileAtomically(run.config_path(), ToYaml(config));
  fs::create_directories(run.checkpoints_dir());
  return run;
}

RunDirectory RunDirectory::Open(const fs::path& root, Access access) {
  RunDirectory run(root);
  if (!fs::is_regular_file(run.config_path())) {
    throw std::runtime_error("cannot resume '" + root.string() + "': no config.yaml in it (not a run directory)");
  }
  if (access == Access::kTrain) {
    run.lock_ = std::make_shared<const RunLock>(root);
    RemoveStaleTemporaries(root);
    RemoveStaleTemporaries(run.checkpoints_dir());
  }
  fs::create_directories(run.checkpoints_dir());
  return run;
}

ExperimentConfig RunDirectory::LoadConfig() const { return LoadExperimentConfig(config_path().string()); }

std::uint64_t RunDirectory::ConfigFileHash() const { return Fnv1a64(ReadFileBytes(config_path())); }

std::uint64_t RunConfigHash(const ExperimentConfig& config) {
  ExperimentConfig c = config;
  c.data_dir.clear();
  return Fnv1a64(ToYaml(c));
}

}  // namespace ecodrive
