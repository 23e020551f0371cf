#pragma once
/// @file The tables of a finished sweep over its seeds (mean ± sample std over the seeds):
///  - OUT/aggregate_eval.csv: per evaluate entry, controller and d0, the seeds' mean holistic
///    kJ/km (from each job's summary.csv), the reduction below `rmpc` at the same d0 (paired
///    per seed), and summed collisions, violations and fallbacks;
///  - OUT/aggregate_train.csv: per train run, the mean return and holistic kJ/km of the last
///    10 % of the episodes (metrics.csv) and summed collisions and violations;
///  - OUT/aggregate.md: both as "mean ± std" tables.
/// Only deterministic columns are read, so the tables equal between equal sweeps.

#include <filesystem>

#include "lib/sweep/sweep_spec.h"

namespace ecodrive {

void WriteSweepAggregate(const SweepSpec& spec, const std::filesystem::path& out_dir);

}  // namespace ecodrive
