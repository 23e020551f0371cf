// Tests of the evaluation (cases, metrics, Table IV summary, report script) against hand
// calculations and invariants recomputed independently from the written CSV files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/control/controller_registry.h"
#include "lib/evaluate/evaluation.h"
#include "lib/evaluate/evaluation_cases.h"
#include "lib/evaluate/evaluation_summary.h"
#include "lib/evaluate/recorded_follower.h"
#include "lib/train/trainer.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

namespace fs = std::filesystem;

/// A CSV file as header + rows of strings (an independent reader, no project code).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double Num(std::size_t row, const std::string& name) const { return std::stod(rows[row][Col(name)]); }
  const std::string& Str(std::size_t row, const std::string& name) const { return rows[row][Col(name)]; }
};

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

Table ReadTable(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  Table t;
  std::string line;
  while (std::getline(in, line) && !line.empty() && line[0] == '#') {
  }
  t.header = SplitLine(line);
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(SplitLine(line));
  return t;
}

fs::path TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("ecodrive_eval_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

ExperimentConfig QuickConfig() {
  ExperimentConfig c =
      LoadExperimentConfig(std::string(ECODRIVE_SOURCE_DIR) + "/configs/quick_eval.yaml");
  c.data_dir = ECODRIVE_SHARED_DATA;
  return c;
}

TEST(EvaluationCases, EvenlySpacedSubset) {
  EXPECT_EQ(EvenlySpacedSubset(10, 3), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(EvenlySpacedSubset(3, 5), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(EvenlySpacedSubset(4, 0), (std::vector<int>{0, 1, 2, 3}));
}

TEST(EvaluationCases, StitchIsContinuousAndFadesOut) {
  const auto a = LeaderProfile::FromSpeeds(1, "a", 0.5, {10, 10, 10});
  const auto b = LeaderProfile::FromSpeeds(2, "b", 0.5, {6, 6, 6, 6, 6});
  const auto s = StitchProfiles({a, b}, 1.0, 7, 4.5);  // |a| = 4 m/s² stays within 4.5
  // Offset 10 − 6 = 4 fades over 1 s: t = 0.5 s → 6 + 4·0.5 = 8, t ≥ 1 s → 6 (by hand).
  EXPECT_EQ(s.speed, (std::vector<double>{10, 10, 10, 8, 6, 6, 6}));
  EXPECT_EQ(s.id, 7);
  EXPECT_DOUBLE_EQ(s.accel[2], (8.0 - 10.0) / 0.5);
}

TEST(EvaluationCases, CalibrationCacheRoundTripsExactly) {
  const fs::path dir = TempDir("cache");
  fs::create_directories(dir);
  IdmCalibrationResult r;
  r.event_id = 42;
  r.time_headway = 1.0 / 3.0;
  r.fit_rmse = std::sqrt(2.0);
  r.n_samples = 150;
  r.in_range = false;
  r.at_search_bound = true;
  r.duration_s = 15.0;
  r.mean_follower_speed = 7.25;
  WriteCalibrationCsv({r}, "key one", (dir / "c.csv").string());
  std::vector<IdmCalibrationResult> back;
  ASSERT_TRUE(ReadCalibrationCsv((dir / "c.csv").string(), "key one", &back));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].event_id, 42);
  EXPECT_EQ(back[0].time_headway, r.time_headway);  // bit for bit
  EXPECT_EQ(back[0].fit_rmse, r.fit_rmse);
  EXPECT_FALSE(back[0].in_range);
  EXPECT_TRUE(back[0].at_search_bound);
  EXPECT_FALSE(ReadCalibrationCsv((dir / "c.csv").string(), "another key", &back));
  EXPECT_FALSE(ReadCalibrationCsv((dir / "absent.csv").string(), "key one", &back));
  fs::remove_all(dir);
}

// Extra of issue 13: eval.max_cases keeps each case's seed, so a subset reproduces rows.
TEST(EvaluationCases, SubsetKeepsTheSeedsOfTheFullEvaluation) {
  ExperimentConfig c = QuickConfig();
  c.eval.protocol = EvalProtocol::kLeaders;
  c.eval.leader_files = {"drive_cycles/udds.csv", "drive_cycles/hwfet.csv"};
  c.eval.leader_time_headways = {1.0, 1.5, 2.0};
  c.eval.max_cases = 0;  // all
  const EvaluationCaseSet all = BuildEvaluationCases(c, "", nullptr);
  ASSERT_EQ(all.cases.size(), 6u);
  c.eval.max_cases = 2;
  const EvaluationCaseSet subset = BuildEvaluationCases(c, "", nullptr);
  ASSERT_EQ(subset.cases.size(), 2u);
  for (const EvaluationCase& s : subset.cases) {
    const auto same = std::find_if(all.cases.begin(), all.cases.end(), [&](const EvaluationCase& a) { return a.name == s.name; });
    ASSERT_NE(same, all.cases.end()) << s.name;
    EXPECT_EQ(s.seed, same->seed) << s.name;
  }
  EXPECT_NE(subset.cases[1].seed, static_cast<std::uint64_t>(c.eval.seed) + 1);  // not renumbered
}

// D17 / D4: bad input fails before the output directory exists, or removes the one it made.
TEST(Evaluation, BadInputLeavesNoOutputDirectory) {
  const fs::path out = TempDir("bad_input");
  EvaluationOptions o;
  o.out_dir = out.string();
  ExperimentConfig missing_data = QuickConfig();
  missing_data.eval.calibration_file = "ngsim_i80_events/no_such_events.csv";
  EXPECT_ANY_THROW(RunEvaluation(missing_data, o));
  EXPECT_FALSE(fs::exists(out));
  ExperimentConfig noisy = QuickConfig();  // controllers idm, rmpc
  noisy.world.disturbance.measurement_bound_s = 100.0;
  EXPECT_THROW(RunEvaluation(noisy, o), ConfigError);
  EXPECT_FALSE(fs::exists(out));
  o.policies = {"rmpc_rl=/no/such/policy.pt"};
  ExperimentConfig with_policy = QuickConfig();
  with_policy.eval.controllers = {"rmpc", "rmpc_rl"};
  EXPECT_ANY_THROW(RunEvaluation(with_policy, o));
  EXPECT_FALSE(fs::exists(out));
}

// D5: a cache cut after some rows, or with an edited row, is stale, not a smaller table.
TEST(EvaluationCases, TruncatedOrEditedCalibrationCacheIsStale) {
  const fs::path dir = TempDir("cache_cut");
  fs::create_directories(dir);
  std::vector<IdmCalibrationResult> rows(3);
  for (int i = 0; i < 3; ++i) rows[i].event_id = 10 + i;
  const std::string path = (dir / "c.csv").string();
  WriteCalibrationCsv(rows, "k", path);
  std::vector<IdmCalibrationResult> back;
  ASSERT_TRUE(ReadCalibrationCsv(path, "k", &back));
  EXPECT_EQ(back.size(), 3u);
  const std::string full = ReadFileBytes(path);
  // Cut after the second row (at a line end: still well-formed CSV).
  std::size_t cut = 0;
  for (int newlines = 0; newlines < 4; ++cut) newlines += full[cut] == '\n';
  WriteFileAtomically(path, full.substr(0, cut));
  EXPECT_FALSE(ReadCalibrationCsv(path, "k", &back));
  EXPECT_TRUE(back.empty());
  // The same length, one digit changed.
  std::string edited = full;
  edited[edited.find("\n11,") + 1] = '9';
  WriteFileAtomically(path, edited);
  EXPECT_FALSE(ReadCalibrationCsv(path, "k", &back));
  fs::remove_all(dir);
}

// D5: the cache key follows the data file's content, not its name and size.
TEST(EvaluationCases, CalibrationCacheFollowsTheDataContent) {
  const fs::path dir = TempDir("cache_content");
  fs::create_directories(dir);
  const std::string events = std::string(ECODRIVE_SHARED_DATA) + "/ngsim_i80_events/events.csv";
  if (!fs::exists(events)) GTEST_SKIP() << "no " << events;
  std::string bytes = ReadFileBytes(events);
  const std::string copy = (dir / "events.csv").string(), cache = (dir / "calibration.csv").string();
  WriteFileAtomically(copy, bytes);
  IdmCalibrationOptions options;
  std::ostringstream log1, log2, log3;
  const auto first = CalibrateOrLoad(copy, IdmConfig{}, options, cache, &log1);
  EXPECT_NE(log1.str().find("fitted"), std::string::npos) << log1.str();
  CalibrateOrLoad(copy, IdmConfig{}, options, cache, &log2);
  EXPECT_NE(log2.str().find("read from"), std::string::npos) << log2.str();
  // Edit one digit of the data (same size): the cache is no longer used.
  const std::size_t digit = bytes.find('\n') + 1 + std::string("0,0,0.0,").size();  // first spacing_m
  ASSERT_TRUE(bytes[digit] >= '0' && bytes[digit] <= '8') << bytes.substr(0, digit + 4);
  bytes[digit] = static_cast<char>(bytes[digit] + 1);
  WriteFileAtomically(copy, bytes);
  CalibrateOrLoad(copy, IdmConfig{}, options, cache, &log3);
  EXPECT_NE(log3.str().find("calibrating again"), std::string::npos) << log3.str();
  EXPECT_NE(log3.str().find("fitted"), std::string::npos) << log3.str();
  fs::remove_all(dir);
}

TEST(EvaluationCases, PaperProtocolUsesOneLeaderAndCalibratedDrivers) {
  ExperimentConfig c = QuickConfig();
  c.eval.max_cases = 0;
  const EvaluationCaseSet set = BuildEvaluationCases(c, "");
  ASSERT_EQ(set.pool->size(), 1);
  EXPECT_EQ(set.pool->profiles[0].size(), 301);  // 150 s at τ = 0.5 s, both ends included
  EXPECT_EQ(static_cast<int>(set.cases.size()), set.calibrated_in_range);
  EXPECT_GT(set.calibrated_in_range, 100);  // most of the 403 NGSIM drivers
  std::set<std::uint64_t> seeds;
  for (const auto& k : set.cases) {
    EXPECT_GE(k.time_headway, 0.5);
    EXPECT_LE(k.time_headway, 3.0);
    EXPECT_EQ(k.profile_index, 0);
    EXPECT_EQ(k.steps, 40);
    seeds.insert(k.seed);
  }
  EXPECT_EQ(seeds.size(), set.cases.size());  // a seed per case
}

TEST(EvaluationCases, PerEventCasesNeverRunBeyondTheirLeader) {
  ExperimentConfig c = QuickConfig();
  c.eval.protocol = EvalProtocol::kPerEvent;
  c.eval.episode_steps = 0;
  c.eval.max_cases = 5;
  const EvaluationCaseSet set = BuildEvaluationCases(c, "");
  ASSERT_EQ(set.cases.size(), 5u);
  for (const auto& k : set.cases) {
    const LeaderProfile& p = set.pool->profiles[static_cast<std::size_t>(k.profile_index)];
    EXPECT_EQ(p.id, k.event_id);
    EXPECT_EQ(k.steps, p.size() - 1);
  }
}

TEST(EvaluationCases, PerEventSplitAndRecordedFollowerStart) {
  // The test split keeps only ids ≡ 4 (mod 5); the recorded-follower start takes the
  // record's first gap and speed, read here from the file independently.
  ExperimentConfig c = QuickConfig();
  c.eval.protocol = EvalProtocol::kPerEvent;
  c.eval.episode_steps = 0;
  c.eval.max_cases = 0;
  c.eval.event_split.modulus = 5;
  c.eval.event_split.residues = {4};
  c.eval.start = EvalStart::kRecordedFollower;
  const EvaluationCaseSet set = BuildEvaluationCases(c, "");
  ASSERT_GT(set.cases.size(), 10u);
  std::map<int, CarFollowingPair> pairs;
  for (auto& p : LoadNgsimEventPairs(std::string(ECODRIVE_SHARED_DATA) + "/" + c.eval.calibration_file)) pairs[p.event_id] = p;
  for (const auto& k : set.cases) {
    EXPECT_EQ(k.event_id % 5, 4);
    const CarFollowingPair& p = pairs.at(k.event_id);
    EXPECT_EQ(k.gap_pc0, p.gap_m.front());
    EXPECT_EQ(k.speed_c0, p.v_follower.front());
    EXPECT_TRUE(std::isfinite(k.recorded_follower_kj_per_km));
  }
  // The world starts the CAV there.
  const EvaluationCase& k = set.cases.front();
  ExperimentConfig w = c;
  w.world.episode_steps = k.steps;
  WorldOptions wo;
  VecWorld world(w.world, set.pool, wo);
  EnvResetOptions ro;
  ro.profile_index = k.profile_index;
  ro.gap_pc = k.gap_pc0;
  ro.speed_c = k.speed_c0;
  world.ResetEnv(0, ro);
  EXPECT_DOUBLE_EQ(world.State(0).s_p - world.State(0).s_c, k.gap_pc0);
  EXPECT_DOUBLE_EQ(world.State(0).v_c, k.speed_c0);
  // Without a split every event is kept.
  c.eval.event_split = IdSplit{};
  c.eval.start = EvalStart::kGapPc;
  const EvaluationCaseSet all = BuildEvaluationCases(c, "");
  EXPECT_GT(all.cases.size(), 3 * set.cases.size());
  EXPECT_TRUE(std::isnan(all.cases.front().gap_pc0));
}

TEST(EvaluationSpecs, ParsesLabelsFactoriesScenariosAndPolicies) {
  ExperimentConfig c;
  c.eval.controllers = {"idm", "rmpc", "b:rmpc_rl:B"};
  const auto s = ParseControllerSpecs(c, {"b=/tmp/p.pt"});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].scenario, WorldScenario::kA);
  EXPECT_EQ(s[1].factory, "rmpc");
  EXPECT_EQ(s[1].scenario, WorldScenario::kC);
  EXPECT_EQ(s[2].factory, "rmpc_rl");
  EXPECT_EQ(s[2].scenario, WorldScenario::kB);
  EXPECT_EQ(s[2].policy, "/tmp/p.pt");
  EXPECT_THROW(ParseControllerSpecs(c, {"nobody=/tmp/p.pt"}), ConfigError);
  EXPECT_THROW(ParseControllerSpecs(c), ConfigError);  // b (rmpc_rl) has no policy
  c.eval.controllers = {"rmpc", "rmpc"};
  EXPECT_THROW(ParseControllerSpecs(c), ConfigError);
  c.eval.controllers = {"x:rmpc:D"};
  EXPECT_THROW(ParseControllerSpecs(c), ConfigError);
  c.eval.controllers = {"x:no_such_controller"};
  EXPECT_THROW(ParseControllerSpecs(c), ConfigError);
}

TEST(EvaluationMetrics, HandMadeTrace) {
  ExperimentConfig c;
  c.world.scenario = WorldScenario::kC;
  c.world.dynamics.tau = 0.5;
  EpisodeTrace tr;
  auto row = [](double x1, double x2, double s_p, double v_p, double s_c, double v_c, double u, std::optional<CertificationStatus> st) {
    TrajectoryRow r;
    r.x1 = x1;
    r.x2 = x2;
    r.s_p = s_p;
    r.v_p = v_p;
    r.s_c = s_c;
    r.v_c = v_c;
    r.u_c = u;
    r.status = st;
    r.u_rl = std::numeric_limits<double>::quiet_NaN();  // no RL action
    r.s_h = s_c - 10.0;
    r.P_c_W = 1000.0;
    r.P_h_W = 500.0;
    return r;
  };
  tr.rows.push_back(row(0.0, 0.0, 20, 10, 0, 12, 0.0, CertificationStatus::kCertified));  // closing 2 m/s at 20 m: TTC 10 s
  tr.rows.push_back(row(-2.5, 0.0, 25, 10, 6, 14, 3.5, CertificationStatus::kFallbackShiftedPlan));  // x ∉ X, u ∉ U; TTC 19/4
  tr.rows.push_back(row(1.0, 6.0, 30, 10, 13, 8, -1.0, CertificationStatus::kCertified));  // x2 > 5; opening
  tr.rows[2].u_rl = 0.0;
  tr.rows[2].u_cmd = -1.0;  // |u − u_RL| = 1 on the one step with an RL action
  tr.summary.kj_per_km_c = 1.0;
  tr.summary.distance_c_m = 20.0;
  tr.summary.distance_h_m = 18.0;
  CaseMetricContext ctx;
  ctx.config = &c;
  ctx.transient_s = 0.5;  // drops row 0
  const PhysicalState final_state{35, 10, 35.5, 8, 5, 8};  // PV–CAV gap −0.5 m: a collision at k = N
  const CaseResult r = ComputeCaseMetrics(tr, Eigen::Vector2d(0.0, 0.0), final_state, {}, ctx);
  EXPECT_EQ(r.collisions, 1);
  EXPECT_DOUBLE_EQ(r.min_gap_pc, -0.5);
  EXPECT_DOUBLE_EQ(r.min_gap_ch, 10.0);  // rows: s_c − s_h = 10; final 35.5 − 5
  // x(1) only: x(2) has x2 = 6, inside the safe formulation's X (no x2_max); x(3) = x_final is inside
  EXPECT_EQ(r.state_violations, 1);
  EXPECT_EQ(r.input_violations, 1);
  EXPECT_EQ(r.constraint_violations(), 2);
  c.mpc.x2_max_hard = true;  // the paper's X counts x2 > 5 too
  EXPECT_EQ(ComputeCaseMetrics(tr, Eigen::Vector2d(0.0, 0.0), final_state, {}, ctx).state_violations, 2);
  EXPECT_EQ(r.fallbacks, 1);
  EXPECT_DOUBLE_EQ(r.min_ttc, 19.0 / 4.0);
  EXPECT_DOUBLE_EQ(r.mean_abs_rl_correction, 1.0);
  EXPECT_DOUBLE_EQ(r.p95_abs_rl_correction, 1.0);
  EXPECT_DOUBLE_EQ(r.frac_rl_correction_above, 1.0);
  // Steady part (k ≥ 1): CAV 2 steps × 1000 W × 0.5 s over 20 − (6 − 0) m; HDV 2 × 500 × 0.5 J
  // over 18 − (−4 − (−10)) m.
  EXPECT_DOUBLE_EQ(r.cav_kj_per_km_steady, 1000.0 / 14.0);
  EXPECT_DOUBLE_EQ(r.hdv_kj_per_km_steady, 500.0 / 12.0);
  // Kinetic-neutral, K(v) = p01 v + p11 v²/2 + p21 v³/3 of SPEC §4: the CAV enters the steady
  // part at 14 m/s (row 1) and ends at 8, the HDV at 0 and 8: K(8) = 89426.496 J, K(14) = 261670.752 J.
  EXPECT_NEAR(r.cav_kj_per_km_steady_kinetic_neutral, (1000.0 - (89426.496 - 261670.752)) / 14.0, 1e-9);
  EXPECT_NEAR(r.hdv_kj_per_km_steady_kinetic_neutral, (500.0 - 89426.496) / 12.0, 1e-9);
  EXPECT_NEAR(r.holistic_kj_per_km_steady_kinetic_neutral,
              r.cav_kj_per_km_steady_kinetic_neutral + r.hdv_kj_per_km_steady_kinetic_neutral, 1e-12);
}

/// Motor power of SPEC §4 (written out here independently of lib/world/energy).
double SpecPower(double v, double a) {
  return 110.3 + 422.9 * v - 0.0279 * v * v + 0.3557 * v * v * v + 1213 * a + 2484 * v * a + 1.374 * v * v * a +
         2911 * a * a + 25.19 * v * a * a;
}

TEST(RecordedFollower, EnergyOfTheRecordThroughTheSpecModel) {
  // 0.1 s record: 10 s at 10 m/s, then 0.5 m/s² for 10 s (to 15 m/s). At τ = 0.5 the
  // resampled speeds are exact, a = 0 for k < 20 and 0.5 after; distance per step is the
  // trapezoid. The steady part (transient 5 s) starts at k0 = 10.
  CarFollowingPair pair;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    pair.t_s.push_back(t);
    pair.v_follower.push_back(t <= 10.0 ? 10.0 : 10.0 + 0.5 * (t - 10.0));
    pair.v_leader.push_back(12.0);
    pair.gap_m.push_back(i == 0 ? 17.5 : 20.0);
  }
  const double tau = 0.5;
  double e_all = 0.0, d_all = 0.0, e_st = 0.0, d_st = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double v0 = k <= 20 ? 10.0 : 10.0 + 0.5 * tau * (k - 20), v1 = k + 1 <= 20 ? 10.0 : 10.0 + 0.5 * tau * (k - 19);
    const double a = k < 20 ? 0.0 : 0.5;
    e_all += SpecPower(v0, a) * tau;
    d_all += 0.5 * (v0 + v1) * tau;
    if (k >= 10) {
      e_st += SpecPower(v0, a) * tau;
      d_st += 0.5 * (v0 + v1) * tau;
    }
  }
  const RecordedFollower r = MeasureRecordedFollower(pair, EnergyModel(), tau, 40, 5.0);
  EXPECT_DOUBLE_EQ(r.gap0_m, 17.5);
  EXPECT_DOUBLE_EQ(r.speed0, 10.0);
  EXPECT_NEAR(r.kj_per_km, e_all / d_all, 1e-9 * e_all / d_all);
  EXPECT_NEAR(r.kj_per_km_steady, e_st / d_st, 1e-9 * e_st / d_st);
  // Kinetic-neutral: the steady part enters at 10 m/s (k0 = 10) and ends at 15 m/s (k = 40);
  // K(v) = 1213 v + 2484 v²/2 + 1.374 v³/3 (the a-terms of SPEC §4): K(15) = 299190.75 J,
  // K(10) = 136788 J.
  EXPECT_NEAR(r.kj_per_km_steady_kinetic_neutral, (e_st - (299190.75 - 136788.0)) / d_st, 1e-9 * e_st / d_st);
  // Fewer steps than the record: only those; a transient longer than the case: NaN.
  const RecordedFollower first = MeasureRecordedFollower(pair, EnergyModel(), tau, 10, 20.0);
  EXPECT_NEAR(first.kj_per_km, SpecPower(10.0, 0.0) / 10.0, 1e-9);
  EXPECT_TRUE(std::isnan(first.kj_per_km_steady));
  EXPECT_TRUE(std::isnan(first.kj_per_km_steady_kinetic_neutral));
}

class EvaluationEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = QuickConfig();
    dir_ = TempDir("e2e");
    EvaluationOptions o;
    o.out_dir = dir_.string();
    result_ = RunEvaluation(config_, o);
    summary_ = SummariseCases(result_.rows, result_.controllers, result_.standstill_distances);
    WriteSummaryCsv(summary_, (dir_ / "summary.csv").string());
    WriteSummaryMarkdown(result_, summary_, config_, (dir_ / "summary.md").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static ExperimentConfig config_;
  static fs::path dir_;
  static EvaluationResult result_;
  static std::vector<ControllerSummary> summary_;
};
ExperimentConfig EvaluationEndToEnd::config_;
fs::path EvaluationEndToEnd::dir_;
EvaluationResult EvaluationEndToEnd::result_;
std::vector<ControllerSummary> EvaluationEndToEnd::summary_;

TEST_F(EvaluationEndToEnd, OneRowPerCaseControllerAndD0) {
  const Table t = ReadTable(dir_ / "cases.csv");
  EXPECT_EQ(t.rows.size(), 3u * 2u * 2u);  // 3 cases × {idm, rmpc} × d0 ∈ {0, 3}
  std::map<std::string, std::set<std::string>> seeds_per_case;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.rows[i].size(), t.header.size());
    seeds_per_case[t.Str(i, "case")].insert(t.Str(i, "seed"));
    EXPECT_EQ(t.Num(i, "steps"), 40);
  }
  EXPECT_EQ(seeds_per_case.size(), 3u);
  for (const auto& [c, seeds] : seeds_per_case) EXPECT_EQ(seeds.size(), 1u) << "case " << c;  // paired
}

TEST_F(EvaluationEndToEnd, RmpcRespectsConstraintsAndEnergiesAdd) {
  const Table t = ReadTable(dir_ / "cases.csv");
  int rmpc_rows = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.Str(i, "controller") == "rmpc") {
      ++rmpc_rows;
      EXPECT_EQ(t.Num(i, "constraint_violations"), 0) << "row " << i;
      EXPECT_EQ(t.Str(i, "scenario"), "C");
      EXPECT_NEAR(t.Num(i, "holistic_kj_per_km"), t.Num(i, "cav_kj_per_km") + t.Num(i, "hdv_kj_per_km"), 1e-6);
    } else {
      EXPECT_EQ(t.Str(i, "scenario"), "A");
      EXPECT_TRUE(std::isnan(t.Num(i, "cav_kj_per_km")));
      EXPECT_NEAR(t.Num(i, "holistic_kj_per_km"), t.Num(i, "hdv_kj_per_km"), 1e-9);
      // An IDM driver behind a smooth real leader keeps a positive gap (PV–HDV in A).
      EXPECT_EQ(t.Num(i, "collisions"), 0) << "row " << i;
      EXPECT_GT(t.Num(i, "min_gap_pc_m"), 0.0) << "row " << i;
    }
  }
  EXPECT_EQ(rmpc_rows, 6);
}

TEST_F(EvaluationEndToEnd, SummaryMatchesCasesRecomputedIndependently) {
  const Table cases = ReadTable(dir_ / "cases.csv");
  const Table sum = ReadTable(dir_ / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 4u);  // 2 controllers × 2 d0
  for (std::size_t j = 0; j < sum.rows.size(); ++j) {
    double lo = 1e300, hi = -1e300, total = 0.0;
    int n = 0, collisions = 0;
    for (std::size_t i = 0; i < cases.rows.size(); ++i) {
      if (cases.Str(i, "controller") != sum.Str(j, "controller") || cases.Num(i, "d0_m") != sum.Num(j, "d0_m"))
        continue;
      const double h = cases.Num(i, "holistic_kj_per_km");
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      total += h;
      collisions += static_cast<int>(cases.Num(i, "collisions"));
      ++n;
    }
    ASSERT_EQ(n, 3);
    const double least = sum.Num(j, "least_kj_per_km"), most = sum.Num(j, "most_kj_per_km"),
                 mean = sum.Num(j, "mean_kj_per_km");
    EXPECT_LE(least, mean);
    EXPECT_LE(mean, most);
    EXPECT_NEAR(least, lo, 1e-6 * std::abs(lo));
    EXPECT_NEAR(most, hi, 1e-6 * std::abs(hi));
    EXPECT_NEAR(mean, total / n, 1e-6 * std::abs(mean));
    EXPECT_EQ(sum.Num(j, "collision_steps"), collisions);
  }
  std::ifstream md(dir_ / "summary.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| rmpc | C |"), std::string::npos);
  EXPECT_NE(text.str().find("Initial transient"), std::string::npos);
}

TEST_F(EvaluationEndToEnd, TrajectoryEnergyMatchesTheSpecPolynomial) {
  // The T = 1.2 s case's rmpc trajectory at d0 = 3: CAV kJ/km recomputed from v, u and SPEC §4.
  std::string file;
  for (const auto& e : fs::directory_iterator(dir_ / "trajectories"))
    if (e.path().filename().string().find("__rmpc__d0_3") != std::string::npos) file = e.path().string();
  ASSERT_FALSE(file.empty());
  const Table tr = ReadTable(file);
  ASSERT_EQ(tr.rows.size(), 40u);
  const double tau = 0.5;
  double energy = 0.0;
  for (std::size_t k = 0; k < tr.rows.size(); ++k) energy += SpecPower(tr.Num(k, "v_c"), tr.Num(k, "u_c")) * tau;
  const std::size_t last = tr.rows.size() - 1;
  const double distance = tr.Num(last, "s_c") + tr.Num(last, "v_c") * tau + 0.5 * tr.Num(last, "u_c") * tau * tau -
                          tr.Num(0, "s_c");
  const std::string case_name = fs::path(file).filename().string().substr(0, file.find("__") - 0);
  const Table cases = ReadTable(dir_ / "cases.csv");
  bool found = false;
  for (std::size_t i = 0; i < cases.rows.size(); ++i) {
    if (cases.Str(i, "controller") != "rmpc" || cases.Num(i, "d0_m") != 3.0) continue;
    if (fs::path(file).filename().string().rfind(cases.Str(i, "case_name") + "__", 0) != 0) continue;
    found = true;
    EXPECT_NEAR(cases.Num(i, "cav_kj_per_km"), energy / distance, 1e-6 * std::abs(energy / distance));
    EXPECT_NEAR(cases.Num(i, "time_headway_s"), tr.Num(0, "T_true"), 1e-9);
  }
  EXPECT_TRUE(found);
}

TEST_F(EvaluationEndToEnd, ResultsDoNotDependOnTheThreadCount) {
  ExperimentConfig c = config_;
  c.eval.threads = 1;
  const fs::path dir = TempDir("one_thread");
  EvaluationOptions o;
  o.out_dir = dir.string();
  o.write_trajectories = false;
  const EvaluationResult one = RunEvaluation(c, o);
  ASSERT_EQ(one.rows.size(), result_.rows.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].holistic_kj_per_km, result_.rows[i].holistic_kj_per_km) << i;
    EXPECT_EQ(one.rows[i].min_gap_pc, result_.rows[i].min_gap_pc) << i;
    EXPECT_EQ(one.rows[i].fallbacks, result_.rows[i].fallbacks) << i;
  }
  // The calibration cache written by the first run is reused with identical cases.
  EXPECT_TRUE(fs::exists(dir_ / "calibration.csv"));
  fs::remove_all(dir);
}

TEST_F(EvaluationEndToEnd, ReportScriptRuns) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib";
  const fs::path out = dir_ / "report";
  const std::string cmd = "/usr/bin/python3 " + std::string(ECODRIVE_SOURCE_DIR) + "/scripts/make_report.py --eval " +
                          dir_.string() + " --out " + out.string() + " > " + (dir_ / "report.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir_ / "report.log");
  EXPECT_TRUE(fs::exists(out / "report.md"));
  for (const char* png : {"tube_trajectory.png", "velocity_profiles.png", "holistic_energy_distribution.png",
                          "T_distribution.png", "T_hat.png"})
    EXPECT_TRUE(fs::exists(out / "figures" / png)) << png;
}

ExperimentConfig LoadQuick(const std::string& name) {
  ExperimentConfig c = LoadExperimentConfig(std::string(ECODRIVE_SOURCE_DIR) + "/configs/" + name);
  c.data_dir = ECODRIVE_SHARED_DATA;
  return c;
}

/// Runs `c` into a fresh temporary directory (removed again), with optional policies.
EvaluationResult RunInTemp(const ExperimentConfig& c, const std::string& name,
                           const std::vector<std::string>& policies = {}) {
  const fs::path dir = TempDir(name);
  EvaluationOptions o;
  o.out_dir = dir.string();
  o.policies = policies;
  EvaluationResult r = RunEvaluation(c, o);
  fs::remove_all(dir);
  return r;
}

const ControllerSummary& Row(const std::vector<ControllerSummary>& s, const std::string& label, double d0) {
  for (const auto& r : s)
    if (r.controller == label && r.d0 == d0) return r;
  throw std::runtime_error("no summary row " + label);
}

TEST(EvaluationQuickConfigs, DriveCycleWithBothStandstillDistances) {
  const EvaluationResult r = RunInTemp(LoadQuick("quick_eval_cycles.yaml"), "cycles");
  ASSERT_EQ(r.cases.cases.size(), 1u);
  EXPECT_EQ(r.cases.cases[0].steps, 120);  // the first 60 s of NYCC at τ = 0.5 s
  const auto s = SummariseCases(r.rows, r.controllers, r.standstill_distances);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(Row(s, "rmpc", 0.0).constraint_violations, 0);
  EXPECT_EQ(Row(s, "rmpc", 3.0).constraint_violations, 0);
  EXPECT_EQ(Row(s, "rmpc", 3.0).collision_steps, 0);  // the safe d0 keeps the gap positive
  // d0 = 3 m shifts the certified spacing by 3 m: the closest approach grows accordingly.
  EXPECT_GT(Row(s, "rmpc", 3.0).min_gap, Row(s, "rmpc", 0.0).min_gap + 1.0);
}

TEST(EvaluationQuickConfigs, PerEventProtocol) {
  const EvaluationResult r = RunInTemp(LoadQuick("quick_eval_per_event.yaml"), "per_event");
  ASSERT_EQ(r.rows.size(), 4u * 2u);
  std::set<int> events;
  for (const auto& row : r.rows) {
    events.insert(row.event_id);
    EXPECT_LE(row.steps, 60);
    if (row.controller == "rmpc") {
      EXPECT_EQ(row.constraint_violations(), 0) << row.case_name;
    }
  }
  EXPECT_EQ(events.size(), 4u);
}

TEST(EvaluationQuickConfigs, TrainedPolicyThroughTheFactory) {
  // A tiny training run gives a policy; rmpc_rl (certified) and rl (unfiltered) evaluate it.
  ExperimentConfig train = LoadQuick("quick_train.yaml");
  const fs::path run = TempDir("train");
  TrainerOptions to;
  to.run_dir = run;
  {
    Trainer t(train, to);
    ASSERT_EQ(t.Run().outcome, TrainResult::Outcome::kFinished);
  }
  ASSERT_TRUE(fs::exists(run / "policy.pt"));
  ExperimentConfig c = QuickConfig();
  c.eval.controllers = {"rmpc_rl", "rl"};
  c.eval.standstill_distances = {3.0};
  const EvaluationResult r =
      RunInTemp(c, "policy", {"rmpc_rl=" + (run / "policy.pt").string(), "rl=" + (run / "policy.pt").string()});
  ASSERT_EQ(r.rows.size(), 3u * 2u);
  for (const auto& row : r.rows) {
    if (row.controller != "rmpc_rl") continue;
    EXPECT_EQ(row.constraint_violations(), 0) << row.case_name;
    EXPECT_EQ(row.collisions, 0) << row.case_name;
    EXPECT_TRUE(std::isfinite(row.mean_abs_rl_correction));
  }
  fs::remove_all(run);
}

}  // namespace
}  // namespace ecodrive

// Hand-out order: a permutation of the jobs, episode lengths non-increasing, equal lengths
// in job order (checked against a selection by hand: repeatedly the first longest job left).
TEST(EvaluationJobOrder, LongestFirstTiesInJobOrder) {
  const std::vector<int> steps = {300, 950, 300, 120, 950, 1200, 120, 300};
  std::vector<std::size_t> expected;
  std::vector<bool> taken(steps.size(), false);
  for (std::size_t n = 0; n < steps.size(); ++n) {
    std::size_t best = steps.size();
    for (std::size_t i = 0; i < steps.size(); ++i)
      if (!taken[i] && (best == steps.size() || steps[i] > steps[best])) best = i;
    taken[best] = true;
    expected.push_back(best);
  }
  EXPECT_EQ(ecodrive::LongestJobsFirst(steps), expected);
  EXPECT_EQ(ecodrive::LongestJobsFirst(steps), (std::vector<std::size_t>{5, 1, 4, 0, 2, 7, 3, 6}));
  EXPECT_TRUE(ecodrive::LongestJobsFirst({}).empty());
}
