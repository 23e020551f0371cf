#include "lib/train/training_checkpoint.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "lib/core/checksum.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/rl/td3_agent.h"
#include "lib/run/metrics_log.h"
#include "lib/train/training_counters.h"
#include "lib/train/validation_tracker.h"
#include "lib/world/leader_profile.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

std::string LeaderDataFingerprint(const LeaderPool& pool) {
  std::string bytes;
  for (const LeaderProfile& p : pool.profiles) {
    bytes += std::to_string(p.id) + "|" + p.source + "|";
    bytes.append(reinterpret_cast<const char*>(&p.tau), sizeof p.tau);
    bytes.append(reinterpret_cast<const char*>(p.speed.data()), p.speed.size() * sizeof(double));
  }
  char text[96];
  std::snprintf(text, sizeof text, "leader profiles %d, fnv1a64 %016llx", pool.size(),
                static_cast<unsigned long long>(Fnv1a64(bytes)));
  return text;
}

Checkpoint SnapshotTraining(const TrainingParts& parts, std::uint64_t config_hash, double wall_time_s) {
  Checkpoint c;
  c.config_hash = config_hash;
  c.episode = parts.counters->episodes_done;
  std::ostringstream agent_bytes, world_bytes;
  parts.agent->Save(agent_bytes);
  parts.world->Save(world_bytes);
  c.Put("agent", agent_bytes.str());
  c.Put("world", world_bytes.str());
  if (parts.loop->certifies()) {
    std::ostringstream cert_bytes;
    parts.loop->Save(cert_bytes);
    c.Put("certifier", cert_bytes.str());
  }
  c.Put("trainer", parts.counters->Bytes(parts.num_envs, wall_time_s));
  c.Put("data", LeaderDataFingerprint(*parts.pool));
  if (parts.validation) c.Put("validation", parts.validation->Bytes());
  c.Put("metrics", parts.metrics->text());
  c.Put("fallbacks", parts.fallbacks->text());
  return c;
}

double RestoreTraining(const Checkpoint& c, const TrainingParts& parts, const ResumeDataCheck& data) {
  // The data must be those the run was trained on (checkpoints before this check have none).
  const std::string now = LeaderDataFingerprint(*parts.pool);
  if (c.Has("data") && c.Get("data") != now && !data.allow_changed_data) {
    throw std::runtime_error("cannot resume " + data.run_dir.string() + ": its leader data changed since the checkpoint (" +
                             c.Get("data") + " then, " + now + " now, from data_dir '" + data.data_dir +
                             "'); restore the files or point --data-dir at the originals, "
                             "or pass --allow-changed-data to continue on the new data");
  }
  {
    std::istringstream in(c.Get("agent"));
    parts.agent->Load(in);
  }
  {
    std::istringstream in(c.Get("world"));
    parts.world->Load(in);
  }
  if (parts.loop->certifies()) {
    std::istringstream in(c.Get("certifier"));
    parts.loop->Load(in);
  }
  const double wall_time_s = parts.counters->LoadBytes(c.Get("trainer"), parts.num_envs);
  if (parts.validation) parts.validation->LoadBytes(c.Get("validation"), *parts.agent);
  parts.metrics->Restore(c.Get("metrics"));
  parts.fallbacks->Restore(c.Get("fallbacks"));
  const std::int64_t episodes_done = parts.counters->episodes_done;
  if (parts.metrics->rows() != episodes_done) {
    throw std::runtime_error("checkpoint is inconsistent: " + std::to_string(parts.metrics->rows()) +
                             " metrics rows for " + std::to_string(episodes_done) + " finished episodes");
  }
  return wall_time_s;
}

}  // namespace ecodrive
