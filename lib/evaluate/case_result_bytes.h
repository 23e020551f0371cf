#pragma once
/// @file Exact binary form of evaluation rows, to gather the rows of a sharded evaluation
/// from its ranks: every CaseResult field round-trips bitwise, so the gathered cases.csv and
/// summary.csv equal a single-process run's byte for byte.

#include <string>
#include <utility>
#include <vector>

#include "lib/evaluate/case_result.h"

namespace ecodrive {

/// (job index, row) pairs as bytes.
std::string CaseResultsToBytes(const std::vector<std::pair<std::size_t, CaseResult>>& rows);
/// The inverse; throws binary_io::SerializationError on truncated or malformed bytes.
std::vector<std::pair<std::size_t, CaseResult>> CaseResultsFromBytes(const std::string& bytes);

}  // namespace ecodrive
