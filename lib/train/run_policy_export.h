#pragma once
/// @file `ecodrive export`: the policy of a run directory or of one of its checkpoints, as a
/// TorchScript file (policy_export.h writes it).

#include <filesystem>

namespace ecodrive {

/// `ecodrive export`: the policy of a run directory (its newest valid checkpoint) or of one
/// checkpoint file (RUN_DIR/checkpoints/ckpt-*.bin; the config is RUN_DIR/config.yaml).
/// `best`: the best validated policy up to that checkpoint (train.validation) instead of the
/// actor at the checkpoint. Throws std::runtime_error with a clear message if there is no
/// valid checkpoint, or no validated policy for `best`.
/// @return the checkpoint file used
std::filesystem::path ExportPolicyFromRun(const std::filesystem::path& run_or_checkpoint,
                                          const std::filesystem::path& out, bool best = false);

}  // namespace ecodrive
