// Speed of the TD3 agent (SPEC §8 sizes): one update at batch 16 (paper) and 256 (reference)
// with one and two update threads,
// a straightforward autograd + torch::optim::Adam implementation of the same update for
// comparison, and acting for E = 8 observations.
// OpenBLAS single-threaded, as training runs it:
//   OPENBLAS_NUM_THREADS=1 build/bin/td3_update_benchmark

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "lib/rl/math_threads.h"
#include "lib/rl/td3_agent.h"

namespace ecodrive {
namespace {

void FillReplay(ReplayBuffer& buf, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::vector<float> s(buf.obs_dim()), s2(buf.obs_dim());
  for (int t = 0; t < buf.capacity(); ++t) {
    for (int k = 0; k < buf.obs_dim(); ++k) {
      s[k] = 10.0f + 5.0f * g(rng);
      s2[k] = 10.0f + 5.0f * g(rng);
    }
    buf.Add(s.data(), g(rng), g(rng), s2.data(), t % 300 == 299);
  }
}

/// Args: batch, td3.update_threads. The CPU column is the calling thread's CPU time;
/// side_cpu_us is the side thread's per update (with 2 threads; both include their spin waits).
void BM_Td3Update(benchmark::State& state) {
  Td3Config c;
  c.batch_size = static_cast<int>(state.range(0));
  c.update_threads = static_cast<int>(state.range(1));
  Td3Agent agent(c, 5, 1);
  FillReplay(agent.mutable_replay(), 2);
  const double side0 = agent.SideThreadCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(agent.Update());
  state.counters["side_cpu_us"] =
      1e6 * (agent.SideThreadCpuSeconds() - side0) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Td3Update)
    ->ArgNames({"batch", "threads"})
    ->Args({16, 1})
    ->Args({16, 2})
    ->Args({256, 1})
    ->Args({256, 2})
    ->Unit(benchmark::kMicrosecond);

/// The same TD3 update written the straightforward way (autograd, torch::optim::Adam,
/// per-tensor soft updates) with the same fused twin-critic module, as the "before" figure.
void BM_Td3UpdateAutogradReference(benchmark::State& state) {
  Td3Config c;
  const int b = static_cast<int>(state.range(0));
  const int d = 5;
  torch::manual_seed(0);
  Actor actor(d, c.hidden, c.action_max), actor_t(d, c.hidden, c.action_max);
  TwinCritic critic(d, c.hidden), critic_t(d, c.hidden);
  std::mt19937_64 init(0);
  actor->ResetParameters(init);
  critic->ResetParameters(init);
  {
    torch::NoGradGuard g;
    for (std::size_t i = 0; i < actor->parameters().size(); ++i) actor_t->parameters()[i].copy_(actor->parameters()[i]);
    for (std::size_t i = 0; i < critic->parameters().size(); ++i) critic_t->parameters()[i].copy_(critic->parameters()[i]);
  }
  torch::optim::Adam actor_opt(actor->parameters(), torch::optim::AdamOptions(c.actor_lr));
  torch::optim::Adam critic_opt(critic->parameters(), torch::optim::AdamOptions(c.critic_lr));
  ObservationNormalizer norm(c, d);
  ReplayBuffer buf(c.replay_capacity, d);
  FillReplay(buf, 2);
  std::mt19937_64 rng(3);
  const torch::Tensor off = norm.OffsetTensor(), sc = norm.ScaleTensor();
  int64_t k = 0;
  for (auto _ : state) {
    const ReplayBatch batch = buf.Sample(b, rng);
    const torch::Tensor s = (batch.obs - off) / sc, s2 = (batch.next_obs - off) / sc;
    torch::Tensor y;
    {
      torch::NoGradGuard g;
      const torch::Tensor noise = (torch::randn({b, 1}) * c.target_noise).clamp(-c.target_noise_clip, c.target_noise_clip);
      const torch::Tensor a2 = (actor_t->forward(s2).action + noise).clamp(-c.action_max, c.action_max);
      const TwinCriticOutput qt = critic_t->forward(s2, a2);
      y = batch.reward + c.gamma * (1.0 - batch.done) * torch::min(qt.q1, qt.q2);
    }
    const TwinCriticOutput q = critic->forward(s, batch.action);
    const torch::Tensor loss = torch::mse_loss(q.q1, y) + torch::mse_loss(q.q2, y);
    critic_opt.zero_grad();
    loss.backward();
    critic_opt.step();
    if (++k % c.policy_delay == 0) {
      const torch::Tensor actor_loss = -critic->forward(s, actor->forward(s).action).q1.mean();
      actor_opt.zero_grad();
      actor_loss.backward();
      actor_opt.step();
      torch::NoGradGuard g;
      for (std::size_t i = 0; i < actor->parameters().size(); ++i) {
        actor_t->parameters()[i].mul_(1.0 - c.target_rate).add_(actor->parameters()[i], c.target_rate);
      }
      for (std::size_t i = 0; i < critic->parameters().size(); ++i) {
        critic_t->parameters()[i].mul_(1.0 - c.target_rate).add_(critic->parameters()[i], c.target_rate);
      }
    }
    benchmark::DoNotOptimize(loss.item<float>());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Td3UpdateAutogradReference)->Arg(16)->Arg(256)->Unit(benchmark::kMicrosecond);

std::vector<float> Observations(int e) {
  std::vector<float> obs;
  for (int i = 0; i < e; ++i) obs.insert(obs.end(), {20.0f, 20.0f, 1.6f, 8.5f, 8.0f});
  return obs;
}

/// Td3Agent::Act (hand-written forward under c10::InferenceMode).
void BM_Act(benchmark::State& state) {
  const int e = static_cast<int>(state.range(0));
  Td3Agent agent(Td3Config{}, 5, 1);
  const std::vector<float> obs = Observations(e);
  std::vector<float> u(e);
  for (auto _ : state) {
    agent.Act(obs.data(), e, u.data());
    benchmark::DoNotOptimize(u.data());
  }
}
BENCHMARK(BM_Act)->Arg(1)->Arg(8)->Unit(benchmark::kMicrosecond);

/// Module forward (torch::nn::Linear) with normalisation as tensor ops, NoGradGuard vs InferenceMode.
template <bool kInference>
void BM_ActModule(benchmark::State& state) {
  const int e = static_cast<int>(state.range(0));
  Td3Agent agent(Td3Config{}, 5, 1);
  const std::vector<float> obs = Observations(e);
  const torch::Tensor in = torch::tensor(obs).reshape({e, 5});
  Actor actor = agent.actor();
  const ObservationNormalizer& norm = agent.normalizer();
  for (auto _ : state) {
    if (kInference) {
      c10::InferenceMode guard;
      benchmark::DoNotOptimize(actor->forward(norm.Normalize(in)).action.data_ptr<float>());
    } else {
      torch::NoGradGuard guard;
      benchmark::DoNotOptimize(actor->forward(norm.Normalize(in)).action.data_ptr<float>());
    }
  }
}
BENCHMARK_TEMPLATE(BM_ActModule, false)->Name("BM_ActModuleNoGrad")->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_ActModule, true)->Name("BM_ActModuleInferenceMode")->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ecodrive

int main(int argc, char** argv) {
  ecodrive::LimitMathThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
