#pragma once
/// @file TD3 (Fujimoto et al. 2018) with the paper's hyperparameters (SPEC §8, Table III):
/// twin critics, target policy smoothing, delayed policy updates, soft target updates.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "lib/config/td3_config.h"
#include "lib/rl/actor.h"
#include "lib/rl/flat_adam.h"
#include "lib/rl/flat_parameters.h"
#include "lib/rl/observation_normalizer.h"
#include "lib/rl/replay_buffer.h"
#include "lib/rl/side_thread.h"
#include "lib/rl/twin_critic.h"

namespace ecodrive {

/// One training metric for the logger.
struct MetricRecord {
  std::string name;
  double value;
};

/// The TD3 learner: networks, targets, optimisers, replay memory and its own random streams.
///
/// Per Update (batch of B transitions from the replay buffer, observations normalised):
///   ε_i ~ clip(N(0, target_noise²), ±target_noise_clip),
///   a'_i = clip(π'(s'_i) + ε_i, ±action_max),
///   y_i = r_i + γ (1 − done_i) min_k Q'_k(s'_i, a'_i),
///   L_Q = Σ_k (1/B) Σ_i (Q_k(s_i, a_i) − y_i)²            (Adam, critic_lr);
/// every `policy_delay`-th update additionally
///   L_π = −(1/B) Σ_i Q_1(s_i, π(s_i))                       (Adam, actor_lr),
///   θ' ← θ' + τ (θ − θ') for the actor and both critics.
/// Gradients are computed by hand-written backward passes (checked against autograd in the
/// tests), which removes autograd's per-op overhead at the paper's batch of 16.
///
/// Randomness: four std::mt19937_64 streams derived from `seed` — weight init (used only in
/// the constructor), exploration noise, target-policy noise, replay sampling. No torch global
/// RNG is used, so equal seeds give bitwise equal runs; Save/Load restores all of them.
/// With td3.update_threads = 2 the agent owns a side thread that runs critic Q2's half of each
/// update (results are bitwise those of one thread). Not thread-safe; one agent per thread.
class Td3Agent {
 public:
  /// @param obs_dim 5 (scenario C) or 3 (scenario B)
  /// @param seed seeds all random streams (e.g. from the run config)
  /// @throws std::invalid_argument for an unsupported obs_dim or inconsistent config.
  Td3Agent(const Td3Config& config, int obs_dim, std::uint64_t seed);
  ~Td3Agent();
  Td3Agent(const Td3Agent&) = delete;
  Td3Agent& operator=(const Td3Agent&) = delete;

  // ---- acting ---------------------------------------------------------------------------
  /// Deterministic policy u_L = π(normalise(obs)) for `count` physical observations
  /// (row-major count × obs_dim floats, SPEC §7 order) into `actions` (count floats, m/s²).
  void Act(const float* obs, int count, float* actions);
  /// Same for a [E, obs_dim] tensor; returns [E, 1].
  torch::Tensor Act(const torch::Tensor& obs);
  /// σ_i = exploration_initial · exploration_decay^episode (m/s²).
  double ExplorationStd(int episode) const;
  /// Act plus independent Gaussian noise N(0, σ_episode²) per action (exploration stream),
  /// clipped to [−action_max, action_max].
  void ActWithExploration(const float* obs, int count, int episode, float* actions);

  // ---- learning -------------------------------------------------------------------------
  /// Stores a transition (physical observations, u_L in m/s²) in the replay buffer.
  void Observe(const float* obs, float action, float reward, const float* next_obs, bool done);
  /// True once the buffer holds at least `warmup_transitions` transitions.
  bool CanUpdate() const;
  /// One TD3 update on a minibatch of `batch_size` sampled uniformly (replay stream).
  /// Returns {"critic_loss", L_Q}, {"q_mean", mean of Q1 and Q2 over the batch}, {"target_mean", mean y},
  /// and, on policy updates, {"actor_loss", L_π}. @throws std::logic_error if the buffer is empty.
  std::vector<MetricRecord> Update();
  /// The same update on a given batch (physical observations; any batch size), e.g. for tests.
  std::vector<MetricRecord> Update(const ReplayBatch& batch);

  // ---- checkpointing --------------------------------------------------------------------
  /// Writes every mutable piece: online and target networks, both Adam states, the update
  /// counter, the three live RNG streams and the replay buffer. Shape data (obs_dim, hidden)
  /// is written too and checked on Load.
  void Save(std::ostream& os) const;
  /// Restores a Save()d state into this agent (constructed with the same config and obs_dim;
  /// the seed does not matter). @throws CheckpointError on truncation, corruption or a shape
  /// mismatch; the agent is then in an unspecified state and must not be used.
  void Load(std::istream& is);

  // ---- access ---------------------------------------------------------------------------
  const Td3Config& config() const { return config_; }
  int obs_dim() const { return normalizer_.obs_dim(); }
  const ObservationNormalizer& normalizer() const { return normalizer_; }
  /// The online networks (parameters alias flat buffers; do not replace them).
  const Actor& actor() const { return actor_; }
  const TwinCritic& critic() const { return critic_; }
  const Actor& actor_target() const { return actor_target_; }
  const TwinCritic& critic_target() const { return critic_target_; }
  const FlatAdam& actor_optimizer() const { return actor_adam_; }
  const FlatAdam& critic_optimizer() const { return critic_adam_; }
  const ReplayBuffer& replay() const { return replay_; }
  ReplayBuffer& mutable_replay() { return replay_; }
  /// A copy of the online actor's parameters, flat float32 in parameters() order (e.g. the
  /// best validated policy of a run).
  std::vector<float> ActorParameters() const;
  /// True when every parameter of the online and target networks is finite (a diverged
  /// update, e.g. from a huge learning rate, leaves NaN or ±inf weights).
  bool ParametersFinite() const;
  /// CPU time of the update's side thread so far, seconds (0 with update_threads = 1).
  double SideThreadCpuSeconds() const { return side_ ? side_->CpuSeconds() : 0.0; }
  /// True when the next Update also steps the actor (and the targets): every policy_delay-th.
  bool NextUpdateIsPolicyUpdate() const { return (update_count_ + 1) % config_.policy_delay == 0; }
  /// Number of Update calls so far (critic steps); actor steps = update_count / policy_delay.
  int64_t update_count() const { return update_count_; }

 private:
  struct Workspace;
  std::vector<MetricRecord> UpdateFromWorkspace(int batch);

  Td3Config config_;
  ObservationNormalizer normalizer_;
  Actor actor_, actor_target_;
  TwinCritic critic_, critic_target_;
  std::unique_ptr<FlatParameters> actor_flat_, actor_target_flat_, critic_flat_, critic_target_flat_;
  FlatAdam actor_adam_, critic_adam_;
  ReplayBuffer replay_;
  std::mt19937_64 exploration_rng_, target_noise_rng_, replay_rng_;
  int64_t update_count_ = 0;
  std::unique_ptr<Workspace> ws_;
  /// Critic k's element ranges in critic_flat_ (TwinCritic::ParameterRanges), for Adam by lane.
  std::vector<std::pair<int64_t, int64_t>> critic_ranges_[2];
  std::unique_ptr<SideThread> side_;  ///< null with update_threads = 1
};

}  // namespace ecodrive
