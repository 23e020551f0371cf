#pragma once
/// @file Batch certification of the rows of a CSV file (what `ecodrive certify` does).

#include <iosfwd>
#include <string>

#include "lib/safety/tube_mpc.h"

namespace ecodrive {

/// Counts over the rows of one file.
struct CertifyCsvSummary {
  int rows = 0;
  int certified = 0;
  int not_certified = 0;
  int fast_path = 0;
  int invalid_input = 0;  ///< rows with a non-finite number (status invalid_input)
};

/// Reads `in` (named `name` in messages) with header columns x1,x2,u_rl and optionally v_c
/// (the CAV's speed, m/s: enables the stop row, the standstill-aware preview and the brake
/// backup's guarantee check) and ap_0..ap_{M−1} (M ≤ N, in this order; missing predictions
/// are 0), certifies every row independently (fresh TubeMpcState), and writes the columns
///   row,x1,x2,u_rl,u_safe,status,qp,xbar0_1,xbar0_2,ubar0,cost,iterations,fast_path,solve_us,
///   v_c,leader_outside_bounds,backup_guaranteed
/// to `out`. `row` counts the data rows from 1 (blank lines are skipped and not counted).
/// An empty u_rl cell means the pure RMPC, an empty v_c an unknown speed. A state the QP
/// cannot certify (e.g. outside X) gets the backup's status (backup_brake by default,
/// infeasible with mpc.backup = linear_feedback); a row with a non-finite number (nan, inf, or an overflow such
/// as 1e999) gets status "invalid_input" with the value written as nan/inf/-inf, and the
/// file goes on. Denormals are ordinary numbers. Malformed input — unknown/missing/duplicate
/// columns, a wrong number of cells, a cell that is no number — throws std::runtime_error
/// naming the file, "row R (line L)" (R as in the output's `row` column) or "header
/// (line 1)", and the column; `out` then holds a partial result the caller must discard.
CertifyCsvSummary CertifyCsv(const TubeMpc& mpc, std::istream& in, const std::string& name, std::ostream& out);

}  // namespace ecodrive
