#include "lib/cosim/leader_recording.h"

#include <algorithm>
#include <tuple>

#include "lib/core/number_format.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive::cosim {

LeaderRecorder::LeaderRecorder(double tau, double min_duration_s) : tau_(tau), min_duration_s_(min_duration_s) {}

void LeaderRecorder::Observe(const std::string& cav, double t_s, const std::string& leader, double gap_m,
                             double v_cav, double v_leader) {
  auto it = open_.find(cav);
  // Half a step of slack: step times are sums of τ.
  if (it != open_.end() &&
      (it->second.leader != leader || t_s - it->second.samples.back().t_s > 1.5 * tau_)) {
    Close(cav);
    it = open_.end();
  }
  if (leader.empty()) return;
  if (it == open_.end()) it = open_.emplace(cav, RecordedSegment{cav, leader, {}}).first;
  it->second.samples.push_back({t_s, gap_m, v_cav, v_leader});
}

void LeaderRecorder::Finish(const std::string& cav) { Close(cav); }

void LeaderRecorder::Close(const std::string& cav) {
  const auto it = open_.find(cav);
  if (it == open_.end()) return;
  if (it->second.samples.size() >= 2 && it->second.duration_s() >= min_duration_s_ - 1e-9)
    kept_.push_back(std::move(it->second));
  open_.erase(it);
}

std::vector<RecordedSegment> LeaderRecorder::TakeSegments() {
  while (!open_.empty()) Close(open_.begin()->first);
  std::vector<RecordedSegment> out = std::move(kept_);
  kept_.clear();
  std::sort(out.begin(), out.end(), [](const RecordedSegment& a, const RecordedSegment& b) {
    return std::make_tuple(a.samples.front().t_s, a.cav) < std::make_tuple(b.samples.front().t_s, b.cav);
  });
  return out;
}

std::string RecordedLeadersFileName(const std::string& run) {
  return std::string(kRecordedLeadersFilePrefix) + "_" + run + ".csv";
}

std::string RecordedLeadersCsv(const std::string& run, const std::vector<RecordedSegment>& segments) {
  std::string o = "segment,run,cav,leader,k,t_s,gap_m,v_cav_mps,v_leader_mps\n";
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const RecordedSegment& s = segments[i];
    for (std::size_t k = 0; k < s.samples.size(); ++k) {
      const RecordedSample& r = s.samples[k];
      o += std::to_string(i) + "," + run + "," + s.cav + "," + s.leader + "," + std::to_string(k) + "," +
           FormatNumber(r.t_s, kDataNumber) + "," + FormatNumber(r.gap_m, kDataNumber) + "," +
           FormatNumber(r.v_cav, kDataNumber) + "," + FormatNumber(r.v_leader, kDataNumber) + "\n";
    }
  }
  return o;
}

}  // namespace ecodrive::cosim
