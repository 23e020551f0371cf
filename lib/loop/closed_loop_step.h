#pragma once
/// @file The one closed-loop step of a batch of lanes: act (the caller's u_L) → certify →
/// step the world → record and tally every lane (StepRecord, StepTally). Training, the
/// validation of a policy and the Python VecEnv all step through it.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/loop/certification_stage.h"
#include "lib/loop/step_tally.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

/// How the lanes that are not active move in a step.
enum class InactiveLanes {
  kStepWithZero,  ///< the world steps them with u = 0 (the trainer's envs past the episode budget)
  kHold,          ///< the world leaves them untouched (VecEnv's next-step auto-reset)
};

/// The lanes of a VecWorld driven through one step at a time; owns the certification
/// stage (per-lane plans and warm starts) when it certifies.
class ClosedLoopStep {
 public:
  /// @param certify certify every action with the tube MPC of config.mpc (else u_s = u_L)
  ClosedLoopStep(const ExperimentConfig& config, int lanes, bool certify);
  ~ClosedLoopStep();
  ClosedLoopStep(const ClosedLoopStep&) = delete;
  ClosedLoopStep& operator=(const ClosedLoopStep&) = delete;

  bool certifies() const { return certification_ != nullptr; }

  /// One step: for each lane e with active[e] != 0, u_s[e] = certify(u_L[e]) (or u_L[e]); the
  /// world steps (inactive lanes as `inactive` says); each active lane's StepRecord is filled
  /// from its decision and transition (X, U, the tube monitor) and added to tallies[e]
  /// (tallies may be nullptr).
  void Step(VecWorld& world, const double* u_L, const std::uint8_t* active, InactiveLanes inactive,
            StepTally* tallies);

  /// What the last Step did (valid for the lanes active in it).
  const StepBatch& batch() const { return batch_; }
  const StepRecord& record(int lane) const { return records_[static_cast<std::size_t>(lane)]; }
  const CertifiedAction& certified(int lane) const { return certified_[static_cast<std::size_t>(lane)]; }
  /// The inputs sent to the world by the last Step, [lanes] (0 for an inactive lane).
  const std::vector<double>& u_s() const { return u_s_; }
  /// Wall time the last Step spent certifying, s.
  double certify_seconds() const { return certify_seconds_; }

  /// A new episode starts in lane `lane`: forget its plan and warm start.
  void ResetLane(int lane);

  /// The certification state (nothing when uncertified).
  void Save(std::ostream& out) const;
  void Load(std::istream& in);

 private:
  MpcConfig mpc_;
  std::unique_ptr<CertificationStage> certification_;
  std::vector<CertifiedAction> certified_;
  std::vector<double> u_s_;
  std::vector<StepRecord> records_;
  StepBatch batch_;
  double certify_seconds_ = 0.0;
};

}  // namespace ecodrive
