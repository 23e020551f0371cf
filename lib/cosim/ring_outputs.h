#pragma once
/// @file The ring road's files of `ecodrive cosim` (scenario `ring`): ring.csv (the wave
/// measures, one row per controller run), ring_trajectories.csv (the time-space diagram's
/// points) and the ring's table in summary.md.

#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/cosim/cosim_run.h"

namespace ecodrive::cosim {

void WriteRingCsv(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config, const std::string& path);
void WriteRingTrajectoriesCsv(const std::vector<CosimRunResult>& runs, const std::string& path);
/// The measures per run and how they are defined.
std::string RingSummaryMarkdown(const std::vector<CosimRunResult>& runs, const ExperimentConfig& config);

}  // namespace ecodrive::cosim
