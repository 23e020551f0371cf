#pragma once
/// @file What `ecodrive falsify` writes, as text (the command writes each file atomically):
/// every candidate as CSV, a leader profile in the drive-cycle format `evaluate` replays
/// (eval.leader_files), and summary.md (how hard the search looked and what it found).

#include <string>

#include "lib/falsify/falsifier.h"

namespace ecodrive {

/// One row per candidate: index, origin, arm fields, family, the θ (';'-separated), the
/// start state, the robustness columns of CaseRobustness.
std::string CandidatesCsv(const FalsifyOutcome& outcome);

/// `time_s,speed_mps` at τ, 17 significant digits (LoadDriveCycle reads it back exactly on
/// the same grid).
std::string LeaderProfileCsv(const LeaderProfile& profile);

/// The `ecodrive evaluate` overrides that replay candidate c behind its leader file
/// `leader_file` (relative to the data directory, under drive_cycles/): the arm's predictor,
/// noise mode and d0, the start gap and speeds, the episode length.
std::string ReplayOverrides(const Falsifier& falsifier, const FalsifyCandidate& c, const std::string& leader_file);

/// summary.md: the bounds searched, arms, candidates (random / improvement, accepted
/// improvements), wall time, the worst case per claim and per arm, collisions.
std::string SummaryMarkdown(const Falsifier& falsifier, const FalsifyOutcome& outcome, const std::string& command);

}  // namespace ecodrive
