#include "lib/experiment/run_directory.h"

#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/experiment/atomic_file.h"
#include "lib/experiment/checksum.h"

namespace ecodrive {
namespace fs = std::filesystem;

namespace {

// Empty but for a lock file (a trainer that failed before writing anything leaves one).
bool IsEmptyRunDirectory(const fs::path& root) {
  for (const auto& entry : fs::directory_iterator(root)) {
    if (entry.path().filename() != RunLock::kFileName) return false;
  }
  return true;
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
  fs::create_directories(run.checkpoints_dir());
  WriteFileAtomically(run.config_path(), ToYaml(config));
  return run;
}

RunDirectory RunDirectory::Open(const fs::path& root, Access access) {
  RunDirectory run(root);
  if (!fs::is_regular_file(run.config_path())) {
    throw std::runtime_error("cannot resume '" + root.string() + "': no config.yaml in it (not a run directory)");
  }
  if (access == Access::kTrain) run.lock_ = std::make_shared<const RunLock>(root);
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
