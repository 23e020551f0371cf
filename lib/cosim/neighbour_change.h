#pragma once
/// @file What a change of a CAV's leader or follower between two steps was (issue 12):
/// decided by vehicle id and bumper-to-bumper gaps only, so it is testable without SUMO.

#include <string>

namespace ecodrive::cosim {

enum class LeaderChange {
  kNone,        ///< same leader (or still none)
  kCutIn,       ///< a vehicle entered between the CAV and where its leader was: the gap drops
  kCutOut,      ///< the leader left the lane or the road: the gap jumps (or the road is free)
  kApproached,  ///< a leader came into the look-ahead from beyond it (no event)
  kLost,        ///< the leader drove out of the look-ahead (no event)
};
std::string ToString(LeaderChange change);

/// Classifies the leader change from (old_id, old_gap) at step k to (new_id, new_gap) at
/// k+1; id "" = none within `lookahead`. A new leader is a cut-in when it is closer than the
/// old leader was (old_gap − margin; no old leader: closer than lookahead − closing − margin,
/// closing = the distance a vehicle standing at the look-ahead edge could have closed in
/// one step, ≥ 0). A new leader farther than old_gap + margin, or none while the old one was
/// inside lookahead − margin, is a cut-out.
LeaderChange ClassifyLeaderChange(const std::string& old_id, double old_gap, const std::string& new_id,
                                  double new_gap, double lookahead, double closing, double margin);

}  // namespace ecodrive::cosim
