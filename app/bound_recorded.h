#pragma once
/// @file `ecodrive bound CONFIG --recorded FILE --out DIR`: the CAV-only clairvoyant bound
/// behind recorded car-following segments (issue 24's SUMO bound; lib/bound/recorded_problem.h).

#include <string>

#include "lib/config/experiment_config.h"

namespace ecodrive::app {

struct RecordedBoundOptions {
  std::string recorded;       ///< a recorded_leaders_LABEL.csv of `ecodrive cosim`
  std::string out;            ///< a new or empty directory
  double time_gap_max = 0.0;  ///< the band's TG, s; <= 0: the recorded CAVs' mean time gap
  double standstill_allowance = 0.0;  ///< band gap at standstill beyond d0, m
  double band_start_s = 10.0;
  double min_gap_ch = 0.5;
};

/// Per segment: the bound's CAV (Ipopt, CAV-only) and the recorded CAV, both replayed behind the
/// same leader and measured alike. Writes config.yaml, cases.csv (row by row) and summary.md.
void RunRecordedBound(const ExperimentConfig& config, const RecordedBoundOptions& options);

}  // namespace ecodrive::app
