#include "lib/experiment/run_directory.h"

#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/experiment/atomic_file.h"
#include "lib/experiment/checksum.h"

namespace ecodrive {
namespace fs = std::filesystem;

RunDirectory RunDirectory::Create(const fs::path& root, const ExperimentConfig& config) {
  std::error_code ec;
  if (fs::exists(root, ec)) {
    if (!fs::is_directory(root, ec)) {
      throw std::runtime_error("run directory '" + root.string() + "' exists and is not a directory");
    }
    if (!fs::is_empty(root, ec)) {
      throw std::runtime_error("run directory '" + root.string() +
                               "' already exists and is not empty; choose another --out, or continue "
                               "it with: ecodrive train --resume " + root.string());
    }
  }
  fs::create_directories(root);
  RunDirectory run(root);
  fs::create_directories(run.checkpoints_dir());
  WriteFileAtomically(run.config_path(), ToYaml(config));
  return run;
}

RunDirectory RunDirectory::Open(const fs::path& root) {
  RunDirectory run(root);
  if (!fs::is_regular_file(run.config_path())) {
    throw std::runtime_error("cannot resume '" + root.string() + "': no config.yaml in it (not a run directory)");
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
