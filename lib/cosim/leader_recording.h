#pragma once
/// @file The leaders the CAVs of a run drove behind (cosim.record_leaders, issue 24): per CAV,
/// every stretch of at least cosim.record_leaders_min_s behind one and the same leader
/// vehicle (a car-following pair), written as a leader file that world.leader reads (source
/// `recorded`, LoadRecordedLeaders), e.g. to train on SUMO's highway-speed humans or to
/// compute the bound behind them.

#include <map>
#include <string>
#include <vector>

namespace ecodrive::cosim {

/// One step of a CAV behind its leader (after SUMO's step).
struct RecordedSample {
  double t_s = 0.0;
  double gap_m = 0.0;     ///< bumper to bumper, m
  double v_cav = 0.0;     ///< m/s
  double v_leader = 0.0;  ///< m/s
};

/// One CAV behind one leader over consecutive steps.
struct RecordedSegment {
  std::string cav, leader;
  std::vector<RecordedSample> samples;
  double duration_s() const { return samples.empty() ? 0.0 : samples.back().t_s - samples.front().t_s; }
};

class LeaderRecorder {
 public:
  /// `tau`: the step; segments shorter than `min_duration_s` are dropped.
  LeaderRecorder(double tau, double min_duration_s);

  /// CAV `cav` at step time t_s behind `leader` ("" = none within the look-ahead). A new
  /// leader, no leader or a missed step closes the CAV's open segment.
  void Observe(const std::string& cav, double t_s, const std::string& leader, double gap_m, double v_cav,
               double v_leader);
  /// The CAV left the network (or the run ended): its open segment is closed.
  void Finish(const std::string& cav);
  /// Every kept segment, by start time then CAV id; the open ones are closed first.
  std::vector<RecordedSegment> TakeSegments();

 private:
  void Close(const std::string& cav);

  double tau_, min_duration_s_;
  std::map<std::string, RecordedSegment> open_;
  std::vector<RecordedSegment> kept_;
};

/// recorded_leaders_RUN.csv (lib/world/leader_loaders.h kRecordedLeadersFilePrefix).
std::string RecordedLeadersFileName(const std::string& run);

/// The file: `segment,run,cav,leader,k,t_s,gap_m,v_cav_mps,v_leader_mps`, segments numbered
/// 0, 1, … in the given order, k = 0, 1, … within each.
std::string RecordedLeadersCsv(const std::string& run, const std::vector<RecordedSegment>& segments);

}  // namespace ecodrive::cosim
