#include "lib/train/training_counters.h"

#include <sstream>
#include <stdexcept>

#include "lib/core/binary_io.h"

namespace ecodrive {

std::string TrainingCounters::Bytes(int num_envs, double wall_time_s) const {
  namespace io = binary_io;
  std::ostringstream w;
  io::WriteEngine(w, rng);
  for (std::int64_t v : {episodes_started, episodes_done, transitions, updates, vec_steps, last_checkpoint_episodes,
                         critic_n, actor_n}) {
    io::Write<std::int64_t>(w, v);
  }
  for (double v : {critic_sum, actor_sum, q_sum}) io::Write<double>(w, v);
  io::Write<double>(w, wall_time_s);
  io::Write<std::int32_t>(w, num_envs);
  io::WriteVector(w, active);
  io::WriteVector(w, exploration_index);
  io::WriteVector(w, acc);
  for (const StepTally& t : tallies) t.Save(w);
  return w.str();
}

double TrainingCounters::LoadBytes(const std::string& bytes, int num_envs) {
  namespace io = binary_io;
  constexpr const char* kSection = "checkpoint section 'trainer'";
  std::istringstream r(bytes);
  io::ReadEngine(r, &rng, kSection);
  for (std::int64_t* v : {&episodes_started, &episodes_done, &transitions, &updates, &vec_steps,
                          &last_checkpoint_episodes, &critic_n, &actor_n}) {
    *v = io::Read<std::int64_t>(r, kSection);
  }
  for (double* v : {&critic_sum, &actor_sum, &q_sum}) *v = io::Read<double>(r, kSection);
  const double wall_time_s = io::Read<double>(r, kSection);
  if (io::Read<std::int32_t>(r, kSection) != num_envs) {
    throw std::runtime_error("checkpoint was written with a different train.num_envs");
  }
  io::ReadVector(r, &active, kSection);
  io::ReadVector(r, &exploration_index, kSection);
  io::ReadVector(r, &acc, kSection);
  tallies.assign(num_envs, StepTally{});
  for (StepTally& t : tallies) t.Load(r, kSection);
  if (active.size() != static_cast<std::size_t>(num_envs) || exploration_index.size() != active.size() ||
      acc.size() != active.size() || !io::AtEnd(r)) {
    throw std::runtime_error("checkpoint section 'trainer' is inconsistent");
  }
  return wall_time_s;
}

}  // namespace ecodrive
