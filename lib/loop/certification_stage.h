#pragma once
/// @file The trainer's view of the certification layer: certify the E actions of a
/// vectorised step from the world's measured states and predictions (an adapter over the
/// safety room's batch Certifier, so the trainer speaks only world types).

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

/// What certification did to one env's action in one step.
struct CertifiedAction {
  double u_safe = 0.0;      ///< u_s to apply, m/s²
  bool fallback = false;    ///< not the solution of this step's QP (shifted plan / K x)
  double solve_ms = 0.0;    ///< time spent certifying this env's action, ms
  int status = 0;           ///< CertificationStatus as its enum index (0 = certified)
  int qp = 0;               ///< QpOutcome as its enum index (0 = optimal)
  int plan_age = 0;         ///< fallback on the shifted plan: steps since it was certified
  bool preview_beyond_bound = false;  ///< CertifyResult::preview_beyond_bound (A3 broken)
};

/// Certifies batches of RL actions with the tube MPC (SPEC §9), keeping each env's
/// certification state (warm start, last certified plan) across steps and checkpoints.
class CertificationStage {
 public:
  /// Builds the tube MPC offline data from `config.mpc` and the world's dynamics.
  CertificationStage(const ExperimentConfig& config, int num_envs);
  ~CertificationStage();
  CertificationStage(const CertificationStage&) = delete;
  CertificationStage& operator=(const CertificationStage&) = delete;

  /// For each env e with active[e] != 0: x = world.CarFollowingState(e), predictions
  /// ā_p(·|k) over the horizon, certify u_rl[e] → out[e]. Inactive envs get u_safe = 0.
  void Certify(const StepWorld& world, const double* u_rl, const std::uint8_t* active, CertifiedAction* out);

  /// After the world stepped: lets the tube monitor check the realised transition of env e
  /// (x_before, the certified u_s of the last Certify, x_after). Returns true if it flagged
  /// the step (realised w ∉ W).
  bool Monitor(int env, const StepInfo& info);

  /// A new episode started in env `env`: forget its plan and warm start.
  void ResetEnv(int env);

  void Save(std::ostream& out) const;
  void Load(std::istream& in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecodrive
