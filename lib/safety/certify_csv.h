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
};

/// Reads `in` (named `name` in messages) with header columns x1,x2,u_rl and optionally
/// ap_0..ap_{M−1} (M ≤ N, in this order; missing predictions are 0), certifies every row
/// independently (fresh TubeMpcState), and writes the columns
///   row,x1,x2,u_rl,u_safe,status,qp,xbar0_1,xbar0_2,ubar0,cost,iterations,fast_path,solve_us
/// to `out`. An empty u_rl cell means the pure RMPC. A state the QP cannot certify (e.g.
/// outside X) gets status "infeasible". Malformed input — unknown/missing/duplicate
/// columns, a wrong number of cells, a non-numeric or non-finite number — throws
/// std::runtime_error naming the file, row (1-based, header = row 1) and column.
CertifyCsvSummary CertifyCsv(const TubeMpc& mpc, std::istream& in, const std::string& name, std::ostream& out);

}  // namespace ecodrive
