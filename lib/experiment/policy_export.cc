#include "lib/experiment/policy_export.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "lib/experiment/run_directory.h"
#include "lib/rl/td3_agent.h"
#include "lib/rl/torchscript_policy.h"

namespace ecodrive {

void ExportTrainedPolicy(const Td3Agent& agent, const ExperimentConfig& config, const std::filesystem::path& path) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(RunConfigHash(config)));
  const PolicyMetadata metadata = MakePolicyMetadata(agent.obs_dim(), config.train.algorithm, hash);
  // Export beside the target, then rename: a reader never sees a half-written policy.
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  ExportPolicy(agent, metadata, tmp.string());
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write policy '" + path.string() + "'");
  }
}

}  // namespace ecodrive
