#include "lib/cosim/neighbour_change.h"

#include <algorithm>

namespace ecodrive::cosim {

std::string ToString(LeaderChange change) {
  switch (change) {
    case LeaderChange::kNone: return "none";
    case LeaderChange::kCutIn: return "cut_in";
    case LeaderChange::kCutOut: return "cut_out";
    case LeaderChange::kApproached: return "approached";
    case LeaderChange::kLost: return "lost";
  }
  return "unknown";
}

LeaderChange ClassifyLeaderChange(const std::string& old_id, double old_gap, const std::string& new_id,
                                  double new_gap, double lookahead, double closing, double margin) {
  if (old_id == new_id) return LeaderChange::kNone;
  if (new_id.empty()) return old_gap < lookahead - margin ? LeaderChange::kCutOut : LeaderChange::kLost;
  if (old_id.empty())
    return new_gap < lookahead - std::max(0.0, closing) - margin ? LeaderChange::kCutIn : LeaderChange::kApproached;
  if (new_gap < old_gap - margin) return LeaderChange::kCutIn;
  if (new_gap > old_gap + margin) return LeaderChange::kCutOut;
  // A swap at the same gap (e.g. two vehicles side by side changing places): treat as a cut-in,
  // the conservative reading (the controller restarts).
  return LeaderChange::kCutIn;
}

}  // namespace ecodrive::cosim
