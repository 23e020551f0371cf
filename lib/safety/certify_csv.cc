#include "lib/safety/certify_csv.h"

#include <cmath>
#include <iomanip>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/core/number_text.h"

namespace ecodrive {
namespace {

// `where` is "header (line 1)" or "row R (line L)": R is the output's `row` column.
[[noreturn]] void Fail(const std::string& name, const std::string& where, const std::string& column,
                       const std::string& what) {
  std::ostringstream m;
  m << name << ": " << where;
  if (!column.empty()) m << ", column " << column;
  m << ": " << what;
  throw std::runtime_error(m.str());
}

const std::string kHeader = "header (line 1)";

// A number, possibly non-finite (nan, inf, or beyond ±1.8e308): such a row is certified
// as invalid_input, not an error. Text that is no number is malformed input.
double ParseCell(const std::string& cell, const std::string& name, const std::string& where, const std::string& column) {
  if (cell.empty()) Fail(name, where, column, "empty cell (expected a number)");
  const std::optional<double> v = number_text::ParseReal(cell);
  if (!v) Fail(name, where, column, "'" + cell + "' is not a number");
  return *v;
}

// Finite values with 12 digits; a non-finite input as nan / inf / -inf (never empty, which
// would read as "pure RMPC" in the u_rl column).
std::string Cell(double v) { return FormatNumber(v, kLogNumber); }

// Outputs that do not exist for this row (no plan, pure RMPC's u_rl) are empty.
std::string OptionalCell(double v) { return std::isfinite(v) ? Cell(v) : std::string(); }

}  // namespace

CertifyCsvSummary CertifyCsv(const TubeMpc& mpc, std::istream& in, const std::string& name, std::ostream& out) {
  const int N = mpc.horizon();
  std::string line;
  if (!std::getline(in, line)) Fail(name, kHeader, "", "empty file (expected a header x1,x2,u_rl[,ap_0,...])");
  StripCarriageReturn(line);
  StripByteOrderMark(line);
  const std::vector<std::string> header = SplitCsvLine(line);
  int c_x1 = -1, c_x2 = -1, c_u = -1, c_v = -1;
  std::vector<int> c_ap;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) {
    const std::string& h = header[c];
    auto take = [&](int* slot) {
      if (*slot >= 0) Fail(name, kHeader, h, "duplicate column");
      *slot = c;
    };
    if (h == "x1") {
      take(&c_x1);
    } else if (h == "x2") {
      take(&c_x2);
    } else if (h == "u_rl") {
      take(&c_u);
    } else if (h == "v_c") {
      take(&c_v);
    } else if (h.rfind("ap_", 0) == 0) {
      const std::string expect = "ap_" + std::to_string(c_ap.size());
      if (h != expect) Fail(name, kHeader, h, "prediction columns must be ap_0, ap_1, ... in order (expected " + expect + ")");
      if (static_cast<int>(c_ap.size()) >= N) Fail(name, kHeader, h, "more prediction columns than the horizon N = " + std::to_string(N));
      c_ap.push_back(c);
    } else {
      Fail(name, kHeader, h, "unknown column (expected x1, x2, u_rl, v_c, ap_0..ap_" + std::to_string(N - 1) + ")");
    }
  }
  if (c_x1 < 0) Fail(name, kHeader, "x1", "missing required column");
  if (c_x2 < 0) Fail(name, kHeader, "x2", "missing required column");
  if (c_u < 0) Fail(name, kHeader, "u_rl", "missing required column (cells may be empty: pure RMPC)");

  out << "row,x1,x2,u_rl,u_safe,status,qp,xbar0_1,xbar0_2,ubar0,cost,iterations,fast_path,solve_us,v_c,"
         "leader_outside_bounds,backup_guaranteed\n";
  CertifyCsvSummary sum;
  TubeMpcWorkspace ws;
  int line_number = 1, row = 0;
  while (std::getline(in, line)) {
    ++line_number;
    StripCarriageReturn(line);
    if (IsBlankLine(line)) continue;  // blank line: no row
    ++row;
    const std::string where = "row " + std::to_string(row) + " (line " + std::to_string(line_number) + ")";
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != header.size()) {
      Fail(name, where, "", "has " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size()));
    }
    CertifyRequest req;
    req.x = Eigen::Vector2d(ParseCell(cells[c_x1], name, where, "x1"), ParseCell(cells[c_x2], name, where, "x2"));
    if (!cells[c_u].empty()) req.u_rl = ParseCell(cells[c_u], name, where, "u_rl");
    if (c_v >= 0 && !cells[c_v].empty()) req.v_c = ParseCell(cells[c_v], name, where, "v_c");
    req.predicted_ap.resize(c_ap.size());
    for (std::size_t i = 0; i < c_ap.size(); ++i) req.predicted_ap(i) = ParseCell(cells[c_ap[i]], name, where, header[c_ap[i]]);
    TubeMpcState state;  // independent certification per row
    const CertifyResult r = mpc.Certify(req, state, ws);  // non-finite input: invalid_input
    ++sum.rows;
    if (r.status == CertificationStatus::kCertified) {
      ++sum.certified;
    } else {
      ++sum.not_certified;
    }
    sum.fast_path += r.fast_path ? 1 : 0;
    sum.invalid_input += r.status == CertificationStatus::kInvalidInput ? 1 : 0;
    out << row << "," << Cell(req.x(0)) << "," << Cell(req.x(1)) << "," << (req.u_rl ? Cell(*req.u_rl) : "") << ","
        << OptionalCell(r.u_safe) << "," << ToString(r.status) << "," << ToString(r.qp) << ","
        << OptionalCell(r.xbar0(0)) << "," << OptionalCell(r.xbar0(1)) << "," << OptionalCell(r.ubar0) << ","
        << OptionalCell(r.cost) << "," << r.iterations << "," << (r.fast_path ? 1 : 0) << ","
        << OptionalCell(r.solve_time_us) << "," << (req.v_c ? Cell(*req.v_c) : "") << ","
        << (r.leader_outside_bounds ? 1 : 0) << "," << (r.backup_guaranteed ? 1 : 0) << "\n";
  }
  return sum;
}

}  // namespace ecodrive
