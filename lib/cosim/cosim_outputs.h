#pragma once
/// @file The files of `ecodrive cosim` (each written atomically): cases.csv (one row per CAV
/// and controller run), events.csv, cut_in_traces.csv, traffic.csv, summary.md and
/// timing.csv (wall and CPU times only there, so that the others are byte-identical for a seed).

#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/cosim/cosim_run.h"

namespace ecodrive::cosim {

void WriteCasesCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
void WriteEventsCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
void WriteCutInTracesCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
void WriteTrafficCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
void WriteTimingCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
/// Per controller: CAVs, collisions, cut-ins and how they were handled, gaps, TTC,
/// violations, fallbacks, interventions, energy, traffic; and what the certificate means here.
std::string SummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config);

/// All of the above into `dir` (created), summary.md included, and with cosim.record_leaders
/// recorded_leaders_LABEL.csv per run (lib/cosim/leader_recording.h).
void WriteCosimOutputs(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config,
                       const std::string& dir);

}  // namespace ecodrive::cosim
