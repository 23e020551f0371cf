#pragma once
/// @file The one closed-loop step of a batch of lanes: observe → act → certify → step the
/// world → record and tally every lane (StepRecord, StepTally). Two ways to act: the caller's
/// u_L for every lane, certified here (training, the validation of a policy, the Python
/// VecEnv), or a Controller per lane, which certifies itself if it is a certified one
/// (RunEpisode: the evaluation, `ecodrive simulate`, the controller contract test). The SUMO
/// agent records its decisions with the same DecisionOf.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"
#include "lib/control/keep_up_guard.h"
#include "lib/loop/certification_stage.h"
#include "lib/loop/step_tally.h"
#include "lib/world/step_world.h"

namespace ecodrive {

/// How the lanes that are not active move in a step.
enum class InactiveLanes {
  kStepWithZero,  ///< the world steps them with u = 0 (the trainer's envs past the episode budget)
  kHold,          ///< the world leaves them untouched (VecEnv's next-step auto-reset)
};

/// The input of `lane`'s controller at its step k, read from the world: observation, x,
/// ā_p(·|k) over `horizon` steps (none for 0), state, T̂. `observation` [observation_dim] and
/// `prediction` [horizon] are the caller's buffers, pointed to by the input.
ControllerInput ObserveLane(const StepWorld& world, int lane, int horizon, double* observation, double* prediction);

/// The decision half of a controller's StepRecord: u_L = out.u_rl, u_s = out.u, the status,
/// the preview flag, certify_ms (the decision time of a certifying controller).
StepRecord DecisionOf(const ControllerOutput& out);

/// The lanes of a world driven through one step at a time; owns the certification stage
/// (per-lane plans and warm starts) when it certifies the callers' actions.
class ClosedLoopStep {
 public:
  /// Lanes acting by the caller's u_L (a learned policy's: config.controllers.policy_keep_up
  /// guards it first). @param certify certify every action with the tube MPC of config.mpc
  /// (else u_s = u_L); X and U are config.mpc's.
  ClosedLoopStep(const ExperimentConfig& config, int lanes, bool certify);
  /// Lanes acting by controllers (no certification stage here); X and U are `constraints`'.
  ClosedLoopStep(const MpcConfig& constraints, int lanes);
  ~ClosedLoopStep();
  ClosedLoopStep(const ClosedLoopStep&) = delete;
  ClosedLoopStep& operator=(const ClosedLoopStep&) = delete;

  bool certifies() const { return certification_ != nullptr; }

  /// One step: for each lane e with active[e] != 0, u_s[e] = certify(guard(u_L[e])) (or
  /// guard(u_L[e]); the record's u_L is the guarded one); the
  /// world steps (inactive lanes as `inactive` says); each active lane's StepRecord is filled
  /// from its decision and transition (X, U, the tube monitor) and added to tallies[e]
  /// (tallies may be nullptr).
  void Step(StepWorld& world, const double* u_L, const std::uint8_t* active, InactiveLanes inactive,
            StepTally* tallies);
  /// One step of the lanes e with controllers[e] != nullptr: ObserveLane, the controller acts
  /// (its u is applied; a decision without its own solve time gets the measured one), the
  /// world steps (the other lanes as `inactive` says), records and tallies as above.
  void Step(StepWorld& world, Controller* const* controllers, InactiveLanes inactive, StepTally* tallies);

  /// What the last Step did (valid for the lanes active in it).
  const StepBatch& batch() const { return batch_; }
  const StepRecord& record(int lane) const { return records_[static_cast<std::size_t>(lane)]; }
  const CertifiedAction& certified(int lane) const { return certified_[static_cast<std::size_t>(lane)]; }
  /// The controller path: what lane `lane`'s controller saw and decided in the last Step.
  const ControllerInput& input(int lane) const { return inputs_[static_cast<std::size_t>(lane)]; }
  ControllerOutput& output(int lane) { return outputs_[static_cast<std::size_t>(lane)]; }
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
  /// Steps the world with u_s_ and completes the records of the active lanes (the decision
  /// part is already in them).
  void Advance(StepWorld& world, const std::uint8_t* active, InactiveLanes inactive, StepTally* tallies);

  MpcConfig mpc_;
  KeepUpGuard guard_;
  std::vector<double> guarded_;  ///< the u_L path's guarded proposals, [lanes]
  std::unique_ptr<CertificationStage> certification_;
  std::vector<CertifiedAction> certified_;
  std::vector<double> u_s_;
  std::vector<StepRecord> records_;
  // The controller path's per-lane inputs, outputs and buffers.
  std::vector<ControllerInput> inputs_;
  std::vector<ControllerOutput> outputs_;
  std::vector<std::vector<double>> observations_, predictions_;
  std::vector<std::uint8_t> active_;
  StepBatch batch_;
  double certify_seconds_ = 0.0;
};

}  // namespace ecodrive
