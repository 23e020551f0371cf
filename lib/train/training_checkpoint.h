#pragma once
/// @file What a training run's checkpoint holds, section by section, and how it goes back
/// into the run: the agent (networks, optimiser, replay buffer, RNG), the worlds, the
/// certifiers, the loop's counters, the data's fingerprint, validation and the logs.

#include <cstdint>
#include <filesystem>
#include <string>

#include "lib/run/checkpoint.h"

namespace ecodrive {

class Td3Agent;
class VecWorld;
class ClosedLoopStep;
class ValidationTracker;
class MetricsLog;
struct LeaderPool;
struct TrainingCounters;

/// The parts of a run a checkpoint holds (the trainer's own; none owned here).
struct TrainingParts {
  Td3Agent* agent = nullptr;
  VecWorld* world = nullptr;
  ClosedLoopStep* loop = nullptr;
  ValidationTracker* validation = nullptr;  ///< nullptr: train.validation off
  MetricsLog* metrics = nullptr;            ///< metrics.csv
  MetricsLog* fallbacks = nullptr;          ///< fallbacks.csv
  TrainingCounters* counters = nullptr;
  const LeaderPool* pool = nullptr;         ///< the leaders the run trains on
  int num_envs = 1;
};

/// What the run's data are, as a checkpoint records them: the FNV-1a hash of every leader
/// profile (id, source, τ, speeds) and their count.
std::string LeaderDataFingerprint(const LeaderPool& pool);

/// A checkpoint of the run now (`wall_time_s` seconds into it).
Checkpoint SnapshotTraining(const TrainingParts& parts, std::uint64_t config_hash, double wall_time_s);

/// How a resume treats leader data that changed since the checkpoint.
struct ResumeDataCheck {
  std::filesystem::path run_dir;  ///< named in the message
  std::string data_dir;           ///< the resolved data_dir, named in the message
  bool allow_changed_data = false;
};

/// Restores every part from `checkpoint` and returns the run's wall time at it. Throws
/// std::runtime_error when the data changed (unless allowed), the number of envs differs or
/// the sections do not agree with each other.
double RestoreTraining(const Checkpoint& checkpoint, const TrainingParts& parts, const ResumeDataCheck& data);

}  // namespace ecodrive
