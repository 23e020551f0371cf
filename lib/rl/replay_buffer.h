#pragma once
/// @file Fixed-capacity ring buffer of transitions (s, a, r, s', done) with uniform sampling.

#include <cstdint>
#include <iosfwd>
#include <random>
#include <vector>

#include <torch/torch.h>

namespace ecodrive {

/// A sampled minibatch as tensors (physical, un-normalised observations).
struct ReplayBatch {
  torch::Tensor obs;       ///< [B, obs_dim]
  torch::Tensor action;    ///< [B, 1] m/s²
  torch::Tensor reward;    ///< [B, 1]
  torch::Tensor next_obs;  ///< [B, obs_dim]
  torch::Tensor done;      ///< [B, 1] 1 = terminal (no bootstrap), 0 otherwise
};

/// Replay memory of `capacity` transitions in flat preallocated float arrays. When full, the
/// oldest transition is overwritten (ring). Observations are stored as passed (physical).
class ReplayBuffer {
 public:
  /// @throws std::invalid_argument if capacity < 1 or obs_dim < 1.
  ReplayBuffer(int capacity, int obs_dim);

  /// Appends one transition; obs and next_obs point to obs_dim floats each.
  void Add(const float* obs, float action, float reward, const float* next_obs, bool done);

  /// Number of stored transitions, ≤ capacity.
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  /// Transitions ever added (including overwritten ones).
  int64_t total_added() const { return total_added_; }
  /// Removes all transitions (keeps the allocation).
  void Clear();

  /// `count` indices drawn independently and uniformly from {0, …, size()−1} with
  /// std::uniform_int_distribution<int> on `rng` (with replacement). @throws if empty.
  void SampleIndices(int count, std::mt19937_64& rng, std::vector<int>& out) const;
  /// Samples `count` transitions (SampleIndices, then gathers them into new tensors).
  ReplayBatch Sample(int count, std::mt19937_64& rng) const;

  /// Row accessors of slot i ∈ [0, size()) (slot order, not age order).
  const float* obs(int i) const { return &obs_[static_cast<std::size_t>(i) * obs_dim_]; }
  const float* next_obs(int i) const { return &next_obs_[static_cast<std::size_t>(i) * obs_dim_]; }
  float action(int i) const { return action_[i]; }
  float reward(int i) const { return reward_[i]; }
  float done(int i) const { return done_[i]; }

  /// Capacity, obs_dim, cursor, counters and the stored rows.
  void Save(std::ostream& os) const;
  /// @throws CheckpointError on truncation or if capacity / obs_dim differ from this buffer's.
  void Load(std::istream& is);

 private:
  int capacity_;
  int obs_dim_;
  int size_ = 0;
  int next_ = 0;  // slot written by the next Add
  int64_t total_added_ = 0;
  std::vector<float> obs_, next_obs_, action_, reward_, done_;
};

}  // namespace ecodrive
