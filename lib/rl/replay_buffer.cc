#include "lib/rl/replay_buffer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "lib/core/binary_io.h"
#include "lib/rl/tensor_io.h"

namespace ecodrive {

ReplayBuffer::ReplayBuffer(int capacity, int obs_dim) : capacity_(capacity), obs_dim_(obs_dim) {
  if (capacity < 1 || obs_dim < 1) throw std::invalid_argument("ReplayBuffer: capacity and obs_dim must be >= 1");
  const auto cap = static_cast<std::size_t>(capacity);
  obs_.assign(cap * obs_dim, 0.0f);
  next_obs_.assign(cap * obs_dim, 0.0f);
  action_.assign(cap, 0.0f);
  reward_.assign(cap, 0.0f);
  done_.assign(cap, 0.0f);
}

void ReplayBuffer::Add(const float* obs, float action, float reward, const float* next_obs, bool done) {
  const auto row = static_cast<std::size_t>(next_) * obs_dim_;
  std::copy(obs, obs + obs_dim_, obs_.begin() + row);
  std::copy(next_obs, next_obs + obs_dim_, next_obs_.begin() + row);
  action_[next_] = action;
  reward_[next_] = reward;
  done_[next_] = done ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++total_added_;
}

void ReplayBuffer::Clear() {
  size_ = 0;
  next_ = 0;
  total_added_ = 0;
}

void ReplayBuffer::SampleIndices(int count, std::mt19937_64& rng, std::vector<int>& out) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::SampleIndices: buffer is empty");
  std::uniform_int_distribution<int> pick(0, size_ - 1);
  out.resize(static_cast<std::size_t>(count));
  for (int& i : out) i = pick(rng);
}

ReplayBatch ReplayBuffer::Sample(int count, std::mt19937_64& rng) const {
  std::vector<int> idx;
  SampleIndices(count, rng, idx);
  ReplayBatch b{torch::empty({count, obs_dim_}), torch::empty({count, 1}), torch::empty({count, 1}),
                torch::empty({count, obs_dim_}), torch::empty({count, 1})};
  float* o = b.obs.data_ptr<float>();
  float* no = b.next_obs.data_ptr<float>();
  for (int k = 0; k < count; ++k) {
    std::copy(obs(idx[k]), obs(idx[k]) + obs_dim_, o + static_cast<std::size_t>(k) * obs_dim_);
    std::copy(next_obs(idx[k]), next_obs(idx[k]) + obs_dim_, no + static_cast<std::size_t>(k) * obs_dim_);
    b.action.data_ptr<float>()[k] = action_[idx[k]];
    b.reward.data_ptr<float>()[k] = reward_[idx[k]];
    b.done.data_ptr<float>()[k] = done_[idx[k]];
  }
  return b;
}

void ReplayBuffer::Save(std::ostream& os) const {
  binary_io::WriteTag(os, "replay");
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(capacity_));
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(obs_dim_));
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(size_));
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(next_));
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(total_added_));
  const auto n = static_cast<std::uint64_t>(size_);
  binary_io::WriteArray(os, obs_.data(), n * obs_dim_);
  binary_io::WriteArray(os, next_obs_.data(), n * obs_dim_);
  binary_io::WriteArray(os, action_.data(), n);
  binary_io::WriteArray(os, reward_.data(), n);
  binary_io::WriteArray(os, done_.data(), n);
}

void ReplayBuffer::Load(std::istream& is) {
  binary_io::ExpectTag(is, "replay");
  const auto capacity = binary_io::Read<std::uint64_t>(is, "replay capacity");
  const auto obs_dim = binary_io::Read<std::uint64_t>(is, "replay obs_dim");
  if (capacity != static_cast<std::uint64_t>(capacity_) || obs_dim != static_cast<std::uint64_t>(obs_dim_)) {
    throw CheckpointError("checkpoint mismatch: replay buffer capacity/obs_dim " + std::to_string(capacity) + "/" +
                          std::to_string(obs_dim) + ", this buffer " + std::to_string(capacity_) + "/" +
                          std::to_string(obs_dim_));
  }
  const auto size = binary_io::Read<std::uint64_t>(is, "replay size");
  const auto next = binary_io::Read<std::uint64_t>(is, "replay cursor");
  const auto total = binary_io::Read<std::uint64_t>(is, "replay total");
  if (size > capacity || next >= capacity || total < size) throw CheckpointError("checkpoint corrupt: replay counters");
  binary_io::ReadArray(is, obs_.data(), size * obs_dim, "replay obs");
  binary_io::ReadArray(is, next_obs_.data(), size * obs_dim, "replay next_obs");
  binary_io::ReadArray(is, action_.data(), size, "replay action");
  binary_io::ReadArray(is, reward_.data(), size, "replay reward");
  binary_io::ReadArray(is, done_.data(), size, "replay done");
  size_ = static_cast<int>(size);
  next_ = static_cast<int>(next);
  total_added_ = static_cast<int64_t>(total);
}

}  // namespace ecodrive
