// `ecodrive certify` input handling and the sets JSON: bad input gives a clear error naming
// row and column, or an `infeasible` status; never a crash.
#include "lib/safety/certify_csv.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "lib/safety/tube_monitor.h"
#include "lib/safety/tube_sets_json.h"

namespace ecodrive {
namespace {

const TubeMpc& Mpc() {
  static const TubeMpc mpc(MpcConfig{}, DynamicsConfig{});
  return mpc;
}

std::string ErrorOf(const std::string& csv) {
  std::istringstream in(csv);
  std::ostringstream out;
  try {
    CertifyCsv(Mpc(), in, "states.csv", out);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Splits one output line into its cells.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> c;
  std::istringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) c.push_back(cell);
  if (!line.empty() && line.back() == ',') c.push_back("");
  return c;
}

/// CertifyCsv's output for `csv`, line by line as cell lists; the header is lines[0].
std::vector<std::vector<std::string>> OutputLines(const std::string& csv, CertifyCsvSummary* summary = nullptr) {
  std::istringstream in(csv);
  std::ostringstream out;
  const CertifyCsvSummary s = CertifyCsv(Mpc(), in, "states.csv", out);
  if (summary) *summary = s;
  std::istringstream text(out.str());
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(text, line);) lines.push_back(Cells(line));
  return lines;
}

/// The output rows of `csv` as cell lists (header dropped).
std::vector<std::vector<std::string>> OutputRows(const std::string& csv, CertifyCsvSummary* summary = nullptr) {
  auto lines = OutputLines(csv, summary);
  lines.erase(lines.begin());
  return lines;
}

TEST(CertifyCsv, CertifiesRowsAndReportsInfeasibleStates) {
  CertifyCsvSummary s;
  const auto lines = OutputLines("x1,x2,u_rl,ap_0\n5,1,2.5,0.1\n-3,0,,0\n0.2,-0.1,,0\n", &s);
  EXPECT_EQ(s.rows, 3);
  EXPECT_EQ(s.certified, 2);
  ASSERT_EQ(lines.size(), 4u);
  const std::vector<std::string> leading = {"row", "x1", "x2", "u_rl", "u_safe", "status", "qp", "xbar0_1",
                                            "xbar0_2", "ubar0", "cost"};
  EXPECT_EQ(std::vector<std::string>(lines[0].begin(), lines[0].begin() + 11), leading);
  EXPECT_EQ(lines[1][5], "certified");
  EXPECT_EQ(lines[2][6], "infeasible");  // the QP: x1 = −3 < −2 is outside X (status: the brake backup)
  // Pure RMPC at a state inside Z with ā = 0: u_safe = K x.
  const double kx = Mpc().K() * Eigen::Vector2d(0.2, -0.1);
  EXPECT_NEAR(std::stod(lines[3][4]), kx, 1e-9);
}

TEST(CertifyCsv, SpeedColumnEnablesTheStopRowAndTheBrakeBackup) {
  // Row 1: standing, 0.5 m short of the spacing policy, RL asks −3: the stop row keeps u_s ≥ 0.
  // Row 2: no speed given. Row 3: leader braking at −9.6 now, CAV at 1 m/s: brake backup, stops.
  const auto lines = OutputLines("x1,x2,u_rl,v_c,ap_0\n-0.5,0,-3,0,0\n-0.5,0,-3,,0\n0,0,1,1,-9.6\n");
  ASSERT_EQ(lines.size(), 4u);
  const auto &h = lines[0], &a = lines[1], &b = lines[2], &c = lines[3];
  ASSERT_EQ(h.size(), 17u);
  EXPECT_EQ(h[14], "v_c");
  EXPECT_EQ(h[15], "leader_outside_bounds");
  EXPECT_EQ(h[16], "backup_guaranteed");
  ASSERT_EQ(a.size(), h.size());
  EXPECT_EQ(a[5], "certified");
  EXPECT_GE(std::stod(a[4]), -1e-9);
  EXPECT_EQ(a[14], "0");
  EXPECT_EQ(b[14], "");
  EXPECT_LT(std::stod(b[4]), -0.1);  // without the speed the stop row is inactive
  EXPECT_EQ(c[5], "backup_brake");
  EXPECT_EQ(c[15], "1");
  EXPECT_DOUBLE_EQ(std::stod(c[4]), -2.0);  // −v_c/τ: stops, never reverses
}

TEST(CertifyCsv, MalformedInputNamesRowAndColumn) {
  EXPECT_NE(ErrorOf("x1,x2,u_rl\n1,abc,0\n").find("row 1 (line 2), column x2: 'abc' is not a number"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x2,u_rl\n1,0x1p3,0\n").find("is not a number"), std::string::npos);  // no hex
  EXPECT_NE(ErrorOf("x1,x2,u_rl\n1,2,\n\n1,,0\n").find("row 2 (line 4), column x2: empty cell"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x3,u_rl\n1,2,0\n").find("column x3: unknown column"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,u_rl\n1,0\n").find("column x2: missing"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x2,u_rl\n1,2\n").find("row 1 (line 2): has 2 cells"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x2,u_rl,ap_1\n1,2,0,0\n").find("expected ap_0"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x2,x2,u_rl\n").find("duplicate"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty file"), std::string::npos);
  EXPECT_NE(ErrorOf("x1,x3,u_rl\n").find("header (line 1), column x3"), std::string::npos);
}

// A spreadsheet export (UTF-8 byte-order mark, CRLF line ends) certifies exactly as the same
// file without them, as the data readers of lib/world accept it.
TEST(CertifyCsv, AcceptsAByteOrderMarkAndCrlfLikeTheDataReaders) {
  const std::string plain = "x1,x2,u_rl,v_c,ap_0\n5,1,2.5,20,0.1\n\n-3,0,,3,0\n";
  const std::string exported = "\xEF\xBB\xBFx1,x2,u_rl,v_c,ap_0\r\n5,1,2.5,20,0.1\r\n\r\n-3,0,,3,0\r\n";
  CertifyCsvSummary a, b;
  auto expected = OutputLines(plain, &a);
  auto got = OutputLines(exported, &b);
  ASSERT_EQ(expected.size(), 3u);
  ASSERT_EQ(expected[0][13], "solve_us");  // a wall time: the one cell that may differ
  for (auto* lines : {&expected, &got}) {
    for (auto& cells : *lines) cells.erase(cells.begin() + 13);
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(b.rows, a.rows);
  EXPECT_EQ(b.certified, a.certified);
  // The mark belongs before the header only: inside a cell it stays an error.
  EXPECT_NE(ErrorOf("x1,x2,u_rl\n\xEF\xBB\xBF" "1,2,0\n").find("column x1: '"), std::string::npos);
}

// D7: a non-finite number makes its row invalid_input; the rows after it are certified
// exactly as in a file without it; denormals are numbers; row numbers skip blank lines.
TEST(CertifyCsv, NonFiniteRowsAreInvalidInputAndTheFileGoesOn) {
  CertifyCsvSummary sum;
  const auto rows = OutputRows("x1,x2,u_rl,ap_0\n5,1,2.5,0.1\n1,nan,0,0\n\n1,2,inf,0\n1,2,0,-1e999\n5,1,5e-324,0\n", &sum);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(sum.rows, 5);
  EXPECT_EQ(sum.invalid_input, 3);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(rows[i][0], std::to_string(i + 1));  // the row column
  for (int i : {1, 2, 3}) EXPECT_EQ(rows[i][5], "invalid_input") << i;
  EXPECT_EQ(rows[1][2], "nan");
  EXPECT_EQ(rows[2][3], "inf");  // a non-finite u_rl is shown, never empty (= pure RMPC)
  EXPECT_EQ(rows[0][5], "certified");
  // The denormal row equals the same row with u_rl = 0 (both pull towards 0 inside U).
  const auto zero = OutputRows("x1,x2,u_rl,ap_0\n5,1,0,0\n");
  EXPECT_EQ(rows[4][5], "certified");
  EXPECT_EQ(std::stod(rows[4][4]), std::stod(zero[0][4]));
  // Rows after an invalid one are certified as if it were not there.
  const auto alone = OutputRows("x1,x2,u_rl,ap_0\n5,1,2.5,0.1\n");
  EXPECT_EQ(rows[0][4], alone[0][4]);
}

TEST(SetsJson, ContainsTheVerifiedSets) {
  std::ostringstream os;
  WriteTubeSetsJson(Mpc().sets(), 1e-4, os);
  const std::string j = os.str();
  for (const char* key : {"\"K\"", "\"P\"", "\"spectral_radius_A_K\"", "\"Z\"", "\"vertices\"", "\"hrep\"",
                          "\"X_bar\"", "\"U_bar\"", "\"X_f\"", "\"kind\": \"robust\"", "\"bounded\": false", "\"Z_is_rpi\": true", "\"X_f_is_invariant\": true"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key;
  }
}

TEST(TubeMonitor, FlagsDisturbancesOutsideW) {
  const TubeSets& s = Mpc().sets();
  TubeMonitor m(s);
  const Eigen::Vector2d x(1.0, 0.5);
  const double u = 0.7, ap = -0.4;
  const Eigen::Vector2d nominal = s.dynamics.A * x + s.dynamics.Bc * u + s.dynamics.B * ap;
  EXPECT_TRUE(m.Record(x, u, ap, nominal + Eigen::Vector2d(0.29, -0.3)).inside);
  // A constant-speed predictor (ā = 0) while the PV brakes at −3 m/s²: w2 = −1.5 ∉ W.
  const Eigen::Vector2d braking = s.dynamics.A * x + s.dynamics.Bc * u + s.dynamics.B * -3.0;
  const TubeMonitorStep st = m.Record(x, u, 0.0, braking);
  EXPECT_FALSE(st.inside);
  EXPECT_NEAR(st.w(1), -1.5, 1e-12);
  EXPECT_NEAR(st.excess, 1.5 - 0.3, 1e-12);
  EXPECT_EQ(m.steps(), 2);
  EXPECT_EQ(m.violations(), 1);
}

TEST(TubeSets, SpecDisturbanceBoundsFitInW) {
  // SPEC §3: |w1| ≤ b_s + τ b_v + ½τ² n_p, |w2| ≤ b_v + τ n_p, both ≤ c_w = 0.3.
  const DisturbanceConfig d;
  const double tau = DynamicsConfig{}.tau;
  const double w1 = d.measurement_bound_s + tau * d.measurement_bound_v + 0.5 * tau * tau * d.prediction_bound;
  const double w2 = d.measurement_bound_v + tau * d.prediction_bound;
  EXPECT_LE(w1, MpcConfig{}.disturbance_bound + 1e-12);  // 0.2625
  EXPECT_LE(w2, MpcConfig{}.disturbance_bound + 1e-12);  // exactly 0.3 (0.2 + 0.5·0.2)
}

}  // namespace
}  // namespace ecodrive
