// Decision time of one tube-MPC certification at N = 50 on one core, in thread CPU time
// (robust on a shared machine) and wall time. Rows:
//  * closed loop: the states of a real closed-loop run behind an EPA drive cycle (UDDS, US06)
//    with the SPEC §3 noise (noisy PV predictions, measurement noise) and an RL-like action
//    proxy pulling towards the constraints, with the CAV's speed (so the default's stop row and
//    brake-savable bound act); warm = one env's rows in order, each warm-started
//    from the previous step (the real use), cold = every row from an empty active set;
//  * infeasible: closing at 3.5–4.5 m/s at x1 ∈ [−1.5, 2.5] m behind a braking preview
//    (ā = −1…−3 m/s² for 10 steps): inside X̄ ⊕ Z, so the solver must decide, mostly
//    infeasible (certificate) — cold;
//  * hard: states uniform over X̄ ⊕ Z ∩ {x1 ≤ 60 m} with previews of ±3 m/s² plus noise and
//    u_L at ±3, many active rows — cold.
// mpc.solver = active_set unless named Ipopt; Ipopt (the reference) on every 10th row.
//
//   build/bin/certify_benchmark --benchmark_counters_tabular=true
//
// Counters: cpu_p50_us / cpu_p99_us / cpu_max_us (thread CPU time per certification),
// p50_us / p99_us / max_us (wall), certified / infeasible / not_solved (shares of the QP
// outcomes), it_p50 / it_max (active-set changes), ipopt = share that ran Ipopt, max_du = max |u_safe −
// u_safe(Ipopt)| over the compared rows (Ipopt tol 1e-8), status_mismatch = rows certified by
// one solver only, ipopt_timeout / ipopt_inexact = Ipopt over max_cpu_time / its point
// violating G z ≤ h (not accepted).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/safety/certifier.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

std::vector<double> ReadDriveCycle(const std::string& file, double tau) {
  std::ifstream f(std::string(ECODRIVE_SHARED_DATA) + "/drive_cycles/" + file);
  if (!f) throw std::runtime_error("cannot read drive cycle " + file);
  std::string line;
  std::getline(f, line);  // time_s,speed_mps
  std::vector<double> t, v;
  while (std::getline(f, line)) {
    std::istringstream s(line);
    double a, b;
    char comma;
    if (s >> a >> comma >> b) {
      t.push_back(a);
      v.push_back(b);
    }
  }
  std::vector<double> out;  // linear interpolation at step τ
  for (double x = t.front(); x <= t.back(); x += tau) {
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    const std::size_t j = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - t.begin(), 1), t.size() - 1);
    const double w = (x - t[j - 1]) / (t[j] - t[j - 1]);
    out.push_back(std::max(0.0, v[j - 1] + w * (v[j] - v[j - 1])));
  }
  return out;
}

const TubeMpc& Mpc(bool fast) {
  static const TubeMpc fast_mpc(MpcConfig{}, DynamicsConfig{});
  static const TubeMpc ipopt_mpc = [] {
    MpcConfig c;
    c.solver = MpcSolver::kIpopt;
    return TubeMpc(c, DynamicsConfig{});
  }();
  return fast ? fast_mpc : ipopt_mpc;
}

// Requests of one closed-loop run (certified by the fast-path certifier) behind `cycle`.
const std::vector<CertifyRequest>& Recorded(const std::string& cycle) {
  static std::map<std::string, std::vector<CertifyRequest>> cache;
  auto it = cache.find(cycle);
  if (it != cache.end()) return it->second;
  const TubeMpc& mpc = Mpc(true);
  const DynamicsConfig dyn;
  const double tau = dyn.tau, h = dyn.headway;
  const int N = mpc.horizon();
  const std::vector<double> vp = ReadDriveCycle(cycle, tau);
  std::vector<double> ap(vp.size(), 0.0);
  for (std::size_t k = 0; k + 1 < vp.size(); ++k) ap[k] = (vp[k + 1] - vp[k]) / tau;
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> pred(0.0, 0.1);
  std::uniform_real_distribution<double> ds(-0.05, 0.05), dv(-0.1, 0.1);
  // PV exactly on the cycle; the CAV executes u with small noise and never reverses.
  double s_p = 15.0, v_c = vp[0], s_c = 0.0;
  auto state_of = [&](std::size_t k) {
    return Eigen::Vector2d(s_p - s_c - h * v_c - dyn.standstill_distance, vp[k] - v_c);
  };
  Eigen::Vector2d x = state_of(0);
  TubeMpcState state;
  TubeMpcWorkspace ws;
  std::vector<CertifyRequest> reqs;
  for (std::size_t k = 0; k + 1 < vp.size(); ++k) {
    CertifyRequest r;
    r.x = x;
    r.v_c = v_c;  // the stop row, the brake-savable bound and the backup all need it
    r.u_rl = std::clamp(0.5 * x(0) + 0.8 * x(1) + 1.5 * std::sin(0.05 * k), -3.0, 3.0);
    r.predicted_ap.resize(N);
    for (int i = 0; i < N; ++i) {
      const double a = k + i < ap.size() ? ap[k + i] : 0.0;
      r.predicted_ap(i) = k + i < ap.size() ? a + std::clamp(pred(rng), -0.2, 0.2) : 0.0;
    }
    const CertifyResult res = mpc.Certify(r, state, ws);
    const double u = std::max(res.u_safe, -v_c / tau);  // the CAV never reverses
    s_p += tau * vp[k] + 0.5 * tau * tau * ap[k];
    s_c += tau * v_c + 0.5 * tau * tau * u + ds(rng);
    v_c = std::max(0.0, v_c + tau * u + dv(rng));
    x = state_of(k + 1);
    reqs.push_back(r);
  }
  return cache[cycle] = reqs;
}

struct Timing {
  std::vector<double> us, cpu_us;  // wall and thread-CPU time per certification
  long fast = 0, ipopt = 0, certified = 0, infeasible = 0, not_solved = 0;
  int it_max = 0;
  std::vector<double> its;  // active-set changes per certification
  void Add(const CertifyResult& r, double wall, double cpu) {
    its.push_back(r.iterations);
    us.push_back(wall);
    cpu_us.push_back(cpu);
    fast += r.fast_path;
    ipopt += r.ipopt_used;
    certified += r.qp == QpOutcome::kOptimal;
    infeasible += r.qp == QpOutcome::kInfeasible;
    not_solved += r.qp == QpOutcome::kNotSolved || r.qp == QpOutcome::kSolverFailure;
    it_max = std::max(it_max, r.iterations);
  }
};

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))];
}

void Report(benchmark::State& st, const Timing& t) {
  const double n = static_cast<double>(t.us.size());
  st.counters["calls"] = n;
  st.counters["cpu_p50_us"] = Percentile(t.cpu_us, 0.5);
  st.counters["cpu_p99_us"] = Percentile(t.cpu_us, 0.99);
  st.counters["cpu_max_us"] = *std::max_element(t.cpu_us.begin(), t.cpu_us.end());
  st.counters["p50_us"] = Percentile(t.us, 0.5);
  st.counters["p99_us"] = Percentile(t.us, 0.99);
  st.counters["max_us"] = *std::max_element(t.us.begin(), t.us.end());
  st.counters["certified"] = t.certified / n;
  st.counters["infeasible"] = t.infeasible / n;
  st.counters["not_solved"] = t.not_solved / n;
  st.counters["it_p50"] = Percentile(t.its, 0.5);
  st.counters["it_max"] = t.it_max;
  st.counters["ipopt"] = t.ipopt / n;
}

double Now() { return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
// CPU time of this thread (robust against other processes on a shared machine).
double CpuNow() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * ts.tv_sec + 1e-3 * ts.tv_nsec;
}

// Certifies `r` and records its times.
CertifyResult Timed(const TubeMpc& mpc, const CertifyRequest& r, TubeMpcState& state, TubeMpcWorkspace& ws, Timing* t) {
  const double t0 = Now(), c0 = CpuNow();
  const CertifyResult res = mpc.Certify(r, state, ws);
  const double c1 = CpuNow(), t1 = Now();
  t->Add(res, t1 - t0, c1 - c0);
  benchmark::DoNotOptimize(res.u_safe);
  return res;
}

// Rows that are not from a closed loop (see the file comment), fixed by the seed.
std::vector<CertifyRequest> SyntheticRows(bool infeasible, int count) {
  const TubeMpc& mpc = Mpc(true);
  const int N = mpc.horizon();
  std::mt19937_64 rng(infeasible ? 77 : 78);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<CertifyRequest> rows;
  while (static_cast<int>(rows.size()) < count) {
    CertifyRequest r;
    r.predicted_ap = Eigen::VectorXd::Zero(N);
    if (infeasible) {
      r.x = Eigen::Vector2d(-1.5 + 4.0 * U(rng), -3.5 - U(rng));
      const double a = -1.0 - 2.0 * U(rng);
      for (int i = 0; i < 10; ++i) r.predicted_ap(i) = a;
      r.u_rl = 3.0;
    } else {
      r.x = Eigen::Vector2d(-2.0 + 62.0 * U(rng), -5.0 + 10.0 * U(rng));
      const double a = (U(rng) < 0.5 ? -3.0 : 3.0) * U(rng);
      for (int i = 0; i < N; ++i) r.predicted_ap(i) = std::clamp(a + noise(rng), -3.0, 3.0);
      r.u_rl = U(rng) < 0.5 ? -3.0 : 3.0;
    }
    if (mpc.InTightenedTubeRegion(r.x)) rows.push_back(r);
  }
  return rows;
}

const char* kCycles[] = {"udds.csv", "us06.csv"};

// Replays the recorded states on one core; warm: one env's states in order, each step
// warm-started from the previous one (the real use); cold: every state on its own.
void ReplayFastPath(benchmark::State& st, bool warm) {
  const auto& reqs = Recorded(kCycles[st.range(0)]);
  const TubeMpc& mpc = Mpc(true);
  Timing t;
  for (auto _ : st) {
    TubeMpcState state;
    TubeMpcWorkspace ws;
    for (const auto& r : reqs) {
      if (!warm) state.Reset();
      Timed(mpc, r, state, ws, &t);
    }
  }
  Report(st, t);
}
void BM_FastPathWarm(benchmark::State& st) { ReplayFastPath(st, true); }
void BM_FastPathCold(benchmark::State& st) { ReplayFastPath(st, false); }

// Infeasible (range 0) and hard (range 1) rows, cold.
void BM_FastPathSynthetic(benchmark::State& st) {
  static const std::vector<CertifyRequest> rows[2] = {SyntheticRows(true, 1000), SyntheticRows(false, 2000)};
  const TubeMpc& mpc = Mpc(true);
  Timing t;
  for (auto _ : st) {
    TubeMpcWorkspace ws;
    for (const auto& r : rows[st.range(0)]) {
      TubeMpcState state;
      Timed(mpc, r, state, ws, &t);
    }
  }
  Report(st, t);
}

// The straightforward solve: Ipopt on the sparse QP from a fresh start, on every 10th
// state; also the largest difference to the fast path's solution of the same state.
void BM_IpoptStraightforward(benchmark::State& st) {
  const auto& reqs = Recorded(kCycles[st.range(0)]);
  const TubeMpc& ip = Mpc(false);
  const TubeMpc& fast = Mpc(true);
  Timing t;
  double max_du = 0, max_dz = 0;
  long compared = 0, disagree_status = 0, timeouts = 0, inexact = 0;
  for (auto _ : st) {
    TubeMpcWorkspace ws, ws2;
    for (std::size_t k = 0; k < reqs.size(); k += 10) {
      const double t0 = Now(), c0 = CpuNow();
      const CertifyResult ri = ip.SolveWithIpopt(reqs[k], ws);
      const double c1 = CpuNow(), t1 = Now();
      t.Add(ri, t1 - t0, c1 - c0);
      TubeMpcState fresh;
      const CertifyResult rf = fast.Certify(reqs[k], fresh, ws2);
      timeouts += ri.message == "Maximum_CpuTime_Exceeded";
      inexact += ri.message.find("primal violation") != std::string::npos;
      if ((ri.status == CertificationStatus::kCertified) != (rf.status == CertificationStatus::kCertified)) {
        ++disagree_status;
        continue;
      }
      if (ri.status != CertificationStatus::kCertified) continue;
      ++compared;
      max_du = std::max(max_du, std::abs(ri.u_safe - rf.u_safe));
      max_dz = std::max({max_dz, (ri.xbar0 - rf.xbar0).cwiseAbs().maxCoeff(),
                         (ri.plan.ubar - rf.plan.ubar).cwiseAbs().maxCoeff()});
    }
  }
  Report(st, t);
  st.counters["max_du"] = max_du;
  st.counters["max_dz"] = max_dz;
  st.counters["compared"] = static_cast<double>(compared);
  st.counters["status_mismatch"] = static_cast<double>(disagree_status);
  st.counters["ipopt_timeout"] = static_cast<double>(timeouts);  // over ipopt.max_cpu_time
  st.counters["ipopt_inexact"] = static_cast<double>(inexact);   // G z ≤ h violated: not accepted
}

// The training call: E envs per batch (range 1: 8 as in training, 64 as in the Python
// API's Certifier benchmark) on range 0 = mpc.threads (each env its own stretch of the
// recorded run, warm-started along it), time per batch.
void BM_CertifierBatch(benchmark::State& st) {
  const auto& reqs = Recorded(kCycles[0]);
  auto mpc = std::shared_ptr<const TubeMpc>(&Mpc(true), [](const TubeMpc*) {});
  const int E = static_cast<int>(st.range(1));
  Certifier cert(mpc, E, static_cast<int>(st.range(0)));
  const std::size_t stride = reqs.size() / E;
  std::vector<CertifyRequest> batch(E);
  std::vector<CertifyResult> out;
  std::size_t k = 0;
  for (auto _ : st) {
    for (int e = 0; e < E; ++e) batch[e] = reqs[e * stride + k % stride];
    cert.CertifyBatch(batch, &out);
    ++k;
  }
  st.counters["fast"] = static_cast<double>(cert.stats().fast_path) / cert.stats().calls;
  st.counters["certs_per_s"] = benchmark::Counter(static_cast<double>(cert.stats().calls), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_IpoptStraightforward)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastPathCold)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastPathWarm)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastPathSynthetic)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CertifierBatch)->Args({1, 8})->Args({2, 8})->Args({1, 64})->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace ecodrive

BENCHMARK_MAIN();
