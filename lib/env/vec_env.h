#pragma once
/// @file The world, optionally certified, as one vectorised RL environment with gymnasium's
/// VectorEnv step conventions and flat per-quantity output arrays (what the Python
/// `ecodrive.VecEnv` wraps without copying; no LibTorch).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

/// gymnasium ≥ 1.0's auto-reset modes.
enum class AutoresetMode {
  /// Default of gymnasium ≥ 1.0: the step that ends an episode returns its final
  /// observation; the NEXT step ignores that env's action, resets it and returns the reset
  /// observation with reward 0 and terminated = truncated = false.
  kNextStep,
  /// The step that ends an episode resets the env at once and returns the reset observation;
  /// the final one is in `final_obs`. This is the C++ trainer's loop, step for step.
  kSameStep,
};

/// How a VecEnv is built (besides the config).
struct VecEnvOptions {
  int num_envs = 1;
  std::uint64_t seed = 1;  ///< seeds the leader pool and the env streams, as config.seed does in training
  bool certified = true;   ///< certify every action with the tube MPC (train.algorithm rmpc_rl)
  /// A PV–CAV collision ends the episode with reward.collision_penalty (the trainer does this
  /// for the unfiltered rl baseline).
  bool terminate_on_collision = false;
  AutoresetMode autoreset = AutoresetMode::kNextStep;
};

/// One output array of the environment: `width` values per env, row-major [E × width].
struct VecEnvField {
  enum class Type { kFloat64, kInt32, kBool };
  std::string name;
  std::string doc;  ///< meaning and unit
  Type type = Type::kFloat64;
  int width = 1;
  void* data = nullptr;  ///< owned by the VecEnv, stable for its lifetime, rewritten by every Reset/Step
};

/// E envs of the PV → CAV → HDV world (VecWorld) and, when certified, the trainer's
/// certification stage. Step k of env e:
///  1. certified: u_s = certify(u_rl[e]) from x(k), ā_p(·|k) and the env's plan/warm start,
///     else u_s = u_rl[e] (the world does not clip; the stop clamp still applies);
///  2. the world steps with u_s; the tube monitor checks the realised disturbance;
///  3. auto-reset as AutoresetMode says (per-env episode sequences are the trainer's: an env
///     held for its reset step draws nothing from its random stream).
/// Results depend only on (config, options): the same seed gives the C++ trainer's world.
class VecEnv {
 public:
  /// Throws ConfigError (scenario A has no CAV to control) or what the leader loader throws.
  VecEnv(const ExperimentConfig& config, const VecEnvOptions& options);
  ~VecEnv();
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  int num_envs() const { return options_.num_envs; }
  int observation_dim() const { return obs_dim_; }
  const ExperimentConfig& config() const { return config_; }
  const VecEnvOptions& options() const { return options_; }
  /// The world (read-only): valid after the first Reset.
  const VecWorld& world() const;

  /// Starts new episodes of every env. `seed` (if given) rebuilds the envs as if constructed
  /// with it; the first Reset uses the constructor's seed. Without `per_env`, envs reset as
  /// in training; with it (size E), env e resets with per_env[e]. Writes obs and zeroes the
  /// step fields.
  void Reset(std::optional<std::uint64_t> seed = std::nullopt,
             const std::vector<EnvResetOptions>* per_env = nullptr);

  /// One vectorised step with the E actions u_rl (m/s²). Throws std::invalid_argument naming
  /// the env for a non-finite action (nothing has stepped then), std::logic_error before Reset.
  void Step(const double* u_rl);

  /// Returned observations [E × dim] (SPEC §7 order, m and m/s), and the other outputs.
  const double* obs() const { return obs_.data(); }
  /// Every output array: obs, reward, terminated, truncated (in this order), then the info fields.
  const std::vector<VecEnvField>& fields() const { return fields_; }

  /// Car-following states x(k) = [x1 (m), x2 (m/s)] of every env, out[e × 2 + i].
  void CarFollowingStates(double* out) const;
  /// ā_p(0..horizon−1 | k) of every env (the certifier's predictions), out[e × horizon + i].
  void LeaderPredictions(int horizon, double* out) const;

 private:
  void BuildWorld(std::uint64_t seed);
  void ClearStepFields();
  void DefineFields();

  ExperimentConfig config_;
  VecEnvOptions options_;
  int obs_dim_ = 0;
  std::uint64_t pool_seed_ = 0;
  LeaderPoolPtr pool_;
  std::unique_ptr<VecWorld> world_;
  std::unique_ptr<ClosedLoopStep> loop_;  ///< certify → step → record
  std::vector<std::uint8_t> stepping_;  ///< 0: env held this step (next-step reset)
  std::vector<std::uint8_t> needs_reset_;

  // Output arrays (VecEnvField points into them).
  std::vector<double> obs_, final_obs_, reward_;
  std::vector<std::uint8_t> terminated_, truncated_, reset_, collision_, collision_ch_, violation_, tube_flag_,
      fallback_, intervention_, episode_done_;
  std::vector<double> u_rl_, u_safe_, u_applied_, r_c_, r_h_, r_t_, r_s_, power_c_, power_h_, T_hat_, T_true_, a_p_,
      a_h_, gap_pc_, gap_ch_, x_before_, x_after_, solve_ms_;
  std::vector<std::int32_t> k_, status_, qp_, plan_age_;
  // Statistics of the episode that ended on this call (NaN / 0 elsewhere).
  std::vector<double> ep_return_, ep_energy_c_, ep_energy_h_, ep_kjkm_c_, ep_kjkm_h_, ep_holistic_, ep_min_gap_pc_,
      ep_min_gap_ch_, ep_T_error_;
  std::vector<std::int32_t> ep_steps_, ep_collisions_, ep_profile_id_;
  std::vector<VecEnvField> fields_;
};

/// The names of CertificationStatus in enum order (ToString of each), as the VecEnv's
/// status codes and the `ecodrive certify` CLI use them.
std::vector<std::string> CertificationStatusNames();
/// The names of QpOutcome in enum order.
std::vector<std::string> QpOutcomeNames();

}  // namespace ecodrive
