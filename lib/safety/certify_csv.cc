#include "lib/safety/certify_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ecodrive {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (auto& s : cells) {  // trim blanks
    const auto a = s.find_first_not_of(" \t");
    const auto b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  return cells;
}

[[noreturn]] void Fail(const std::string& name, int row, const std::string& column, const std::string& what) {
  std::ostringstream m;
  m << name << ": row " << row;
  if (!column.empty()) m << ", column " << column;
  m << ": " << what;
  throw std::runtime_error(m.str());
}

double ParseFinite(const std::string& cell, const std::string& name, int row, const std::string& column) {
  if (cell.empty()) Fail(name, row, column, "empty cell (expected a number)");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE) Fail(name, row, column, "'" + cell + "' is not a number");
  if (!std::isfinite(v)) Fail(name, row, column, "'" + cell + "' is not a finite number");
  return v;
}

}  // namespace

CertifyCsvSummary CertifyCsv(const TubeMpc& mpc, std::istream& in, const std::string& name, std::ostream& out) {
  const int N = mpc.horizon();
  std::string line;
  if (!std::getline(in, line)) Fail(name, 1, "", "empty file (expected a header x1,x2,u_rl[,ap_0,...])");
  const std::vector<std::string> header = SplitCsv(line);
  int c_x1 = -1, c_x2 = -1, c_u = -1;
  std::vector<int> c_ap;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) {
    const std::string& h = header[c];
    auto take = [&](int* slot) {
      if (*slot >= 0) Fail(name, 1, h, "duplicate column");
      *slot = c;
    };
    if (h == "x1") {
      take(&c_x1);
    } else if (h == "x2") {
      take(&c_x2);
    } else if (h == "u_rl") {
      take(&c_u);
    } else if (h.rfind("ap_", 0) == 0) {
      const std::string expect = "ap_" + std::to_string(c_ap.size());
      if (h != expect) Fail(name, 1, h, "prediction columns must be ap_0, ap_1, ... in order (expected " + expect + ")");
      if (static_cast<int>(c_ap.size()) >= N) Fail(name, 1, h, "more prediction columns than the horizon N = " + std::to_string(N));
      c_ap.push_back(c);
    } else {
      Fail(name, 1, h, "unknown column (expected x1, x2, u_rl, ap_0..ap_" + std::to_string(N - 1) + ")");
    }
  }
  if (c_x1 < 0) Fail(name, 1, "x1", "missing required column");
  if (c_x2 < 0) Fail(name, 1, "x2", "missing required column");
  if (c_u < 0) Fail(name, 1, "u_rl", "missing required column (cells may be empty: pure RMPC)");

  out << "row,x1,x2,u_rl,u_safe,status,qp,xbar0_1,xbar0_2,ubar0,cost,iterations,fast_path,solve_us\n";
  out << std::setprecision(12);
  CertifyCsvSummary sum;
  TubeMpcWorkspace ws;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size()) {
      Fail(name, row, "", "has " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size()));
    }
    CertifyRequest req;
    req.x = Eigen::Vector2d(ParseFinite(cells[c_x1], name, row, "x1"), ParseFinite(cells[c_x2], name, row, "x2"));
    if (!cells[c_u].empty()) req.u_rl = ParseFinite(cells[c_u], name, row, "u_rl");
    req.predicted_ap.resize(c_ap.size());
    for (std::size_t i = 0; i < c_ap.size(); ++i) req.predicted_ap(i) = ParseFinite(cells[c_ap[i]], name, row, header[c_ap[i]]);
    TubeMpcState state;  // independent certification per row
    const CertifyResult r = mpc.Certify(req, state, ws);
    ++sum.rows;
    if (r.status == CertificationStatus::kCertified) {
      ++sum.certified;
    } else {
      ++sum.not_certified;
    }
    sum.fast_path += r.fast_path ? 1 : 0;
    auto num = [](double v) {
      std::ostringstream s;
      if (std::isfinite(v)) s << std::setprecision(12) << v;
      return s.str();
    };
    out << row - 1 << "," << num(req.x(0)) << "," << num(req.x(1)) << "," << num(r.u_rl) << "," << num(r.u_safe)
        << "," << ToString(r.status) << "," << ToString(r.qp) << "," << num(r.xbar0(0)) << "," << num(r.xbar0(1))
        << "," << num(r.ubar0) << "," << num(r.cost) << "," << r.iterations << "," << (r.fast_path ? 1 : 0) << ","
        << num(r.solve_time_us) << "\n";
  }
  return sum;
}

}  // namespace ecodrive
