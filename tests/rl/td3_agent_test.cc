// Td3Agent: one update against a hand-computed target and Adam step, twelve updates against
// autograd with torch::optim::Adam, delayed policy update,
// soft target rate, exploration schedule, reproducibility, exact save/load, a small task.

#include "lib/rl/td3_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "lib/rl/tensor_io.h"
#include "tests/rl/test_util.h"

namespace ecodrive {
namespace {

using testing_rl::CopyActor;
using testing_rl::CopyCritic;
using testing_rl::Flatten;

/// A batch of B physical observations around the config's offsets, actions in ±3 m/s².
ReplayBatch MakeBatch(int b, int d, std::uint64_t seed) {
  torch::manual_seed(seed);  // test data only; the agent never uses the torch RNG
  const std::vector<float> off = {20, 20, 0, 10, 10}, sc = {20, 20, 5, 10, 10};
  torch::Tensor o = torch::tensor(off).narrow(0, 0, d), s = torch::tensor(sc).narrow(0, 0, d);
  ReplayBatch batch;
  batch.obs = o + s * torch::randn({b, d});
  batch.next_obs = o + s * torch::randn({b, d});
  batch.action = torch::rand({b, 1}) * 6.0 - 3.0;
  batch.reward = torch::randn({b, 1});
  batch.done = torch::zeros({b, 1});
  batch.done[1][0] = 1.0f;
  return batch;
}

double Metric(const std::vector<MetricRecord>& m, const std::string& name) {
  for (const auto& r : m) {
    if (r.name == name) return r.value;
  }
  ADD_FAILURE() << "metric " << name << " missing";
  return NAN;
}

bool HasMetric(const std::vector<MetricRecord>& m, const std::string& name) {
  return std::any_of(m.begin(), m.end(), [&](const MetricRecord& r) { return r.name == name; });
}

/// Expected parameters after Adam's first step: θ − lr · g / (|g| + ε) (m̂ = g, v̂ = g²).
torch::Tensor FirstAdamStep(const torch::Tensor& theta, const torch::Tensor& g, double lr) {
  const torch::Tensor gd = g.to(torch::kFloat64);
  return theta.to(torch::kFloat64) - lr * gd / (gd.abs() + 1e-8);
}

torch::Tensor Grads(const torch::nn::Module& m) {
  std::vector<torch::Tensor> parts;
  for (const auto& p : m.parameters()) parts.push_back(p.grad().reshape({-1}));
  return torch::cat(parts);
}

class Td3UpdateTest : public ::testing::TestWithParam<int> {};

TEST_P(Td3UpdateTest, UpdatesMatchHandComputedTd3Step) {
  const int d = GetParam();
  Td3Config c;
  c.hidden = {32, 16};
  c.target_noise = 0.0;  // deterministic target so y can be recomputed independently
  Td3Agent agent(c, d, 42);
  const ReplayBatch batch = MakeBatch(6, d, 1);
  const ObservationNormalizer& norm = agent.normalizer();
  const torch::Tensor sn = (batch.obs - norm.OffsetTensor()) / norm.ScaleTensor();
  const torch::Tensor sn_next = (batch.next_obs - norm.OffsetTensor()) / norm.ScaleTensor();

  // --- update 1: critic step only (policy_delay = 2).
  Actor actor_t = CopyActor(agent.actor_target());
  TwinCritic critic_t = CopyCritic(agent.critic_target());
  TwinCritic critic0 = CopyCritic(agent.critic());
  Actor actor0 = CopyActor(agent.actor());
  torch::Tensor y;
  {
    torch::NoGradGuard g;
    const torch::Tensor a_next = actor_t->forward(sn_next).action.clamp(-3.0, 3.0);
    const TwinCriticOutput qt = critic_t->forward(sn_next, a_next);
    y = batch.reward + 0.9 * (1.0 - batch.done) * torch::min(qt.q1, qt.q2);
  }
  const TwinCriticOutput q = critic0->forward(sn, batch.action);
  const torch::Tensor loss = (q.q1 - y).pow(2).mean() + (q.q2 - y).pow(2).mean();
  loss.backward();
  const torch::Tensor expected_critic = FirstAdamStep(Flatten(*critic0), Grads(*critic0), c.critic_lr);
  const torch::Tensor target_actor_before = Flatten(*agent.actor_target());

  const auto m1 = agent.Update(batch);
  EXPECT_NEAR(Metric(m1, "critic_loss"), loss.item<double>(), 1e-5 * (1 + loss.item<double>()));
  EXPECT_NEAR(Metric(m1, "target_mean"), y.mean().item<double>(), 1e-5);
  EXPECT_NEAR(Metric(m1, "q_mean"), 0.5 * (q.q1.mean() + q.q2.mean()).item<double>(), 1e-5);
  EXPECT_FALSE(HasMetric(m1, "actor_loss"));
  const torch::Tensor critic1 = Flatten(*agent.critic()).to(torch::kFloat64);
  EXPECT_LT((critic1 - expected_critic).abs().max().item<double>(), 5e-8);
  EXPECT_GT((critic1 - Flatten(*critic0).to(torch::kFloat64)).abs().max().item<double>(), 1.9e-5);
  EXPECT_TRUE(torch::equal(Flatten(*agent.actor()), Flatten(*actor0)));
  EXPECT_TRUE(torch::equal(Flatten(*agent.actor_target()), target_actor_before));
  EXPECT_TRUE(torch::equal(Flatten(*agent.critic_target()), Flatten(*critic_t)));
  EXPECT_EQ(agent.update_count(), 1);

  // --- update 2: critic step, then actor step with the updated critic, then targets.
  const auto m2 = agent.Update(batch);
  ASSERT_TRUE(HasMetric(m2, "actor_loss"));
  TwinCritic critic2 = CopyCritic(agent.critic());
  const torch::Tensor actor_loss = -critic2->forward(sn, actor0->forward(sn).action).q1.mean();
  actor_loss.backward();
  EXPECT_NEAR(Metric(m2, "actor_loss"), actor_loss.item<double>(), 1e-5 * (1 + std::abs(actor_loss.item<double>())));
  const torch::Tensor expected_actor = FirstAdamStep(Flatten(*actor0), Grads(*actor0), c.actor_lr);
  EXPECT_LT((Flatten(*agent.actor()).to(torch::kFloat64) - expected_actor).abs().max().item<double>(), 5e-8);
  EXPECT_EQ(agent.actor_optimizer().step_count(), 1);
  EXPECT_EQ(agent.critic_optimizer().step_count(), 2);
}

/// Twelve updates on changing batches against an independent TD3 in autograd with
/// torch::optim::Adam (Adam's first step is ≈ θ − lr·sign(g) and blind to the gradient's
/// magnitude; later steps weigh each gradient against the earlier ones through m and v).
TEST_P(Td3UpdateTest, TwelveUpdatesMatchAutogradWithTorchOptimAdam) {
  const int d = GetParam();
  Td3Config c;
  c.hidden = {32, 16};
  c.target_noise = 0.0;
  c.actor_lr = 1e-3;  // large steps, so that a wrong gradient would move far from the reference
  c.critic_lr = 2e-3;
  Td3Agent agent(c, d, 7);
  const ObservationNormalizer& norm = agent.normalizer();
  Actor actor = CopyActor(agent.actor()), actor_t = CopyActor(agent.actor_target());
  TwinCritic critic = CopyCritic(agent.critic()), critic_t = CopyCritic(agent.critic_target());
  torch::optim::Adam actor_opt(actor->parameters(), torch::optim::AdamOptions(c.actor_lr));
  torch::optim::Adam critic_opt(critic->parameters(), torch::optim::AdamOptions(c.critic_lr));
  const torch::Tensor actor_start = Flatten(*actor), critic_start = Flatten(*critic);
  auto max_diff = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
  };
  for (int t = 1; t <= 12; ++t) {
    const ReplayBatch batch = MakeBatch(8, d, 100 + t);
    const torch::Tensor sn = (batch.obs - norm.OffsetTensor()) / norm.ScaleTensor();
    const torch::Tensor sn_next = (batch.next_obs - norm.OffsetTensor()) / norm.ScaleTensor();
    torch::Tensor y;
    {
      torch::NoGradGuard g;
      const TwinCriticOutput qt = critic_t->forward(sn_next, actor_t->forward(sn_next).action.clamp(-3.0, 3.0));
      y = batch.reward + c.gamma * (1.0 - batch.done) * torch::min(qt.q1, qt.q2);
    }
    critic_opt.zero_grad();
    const TwinCriticOutput q = critic->forward(sn, batch.action);
    ((q.q1 - y).pow(2).mean() + (q.q2 - y).pow(2).mean()).backward();
    critic_opt.step();
    if (t % c.policy_delay == 0) {
      actor_opt.zero_grad();
      (-critic->forward(sn, actor->forward(sn).action).q1.mean()).backward();
      actor_opt.step();
      torch::NoGradGuard g;
      for (auto [target, online] : {std::pair<torch::nn::Module*, torch::nn::Module*>{actor_t.get(), actor.get()},
                                    {critic_t.get(), critic.get()}}) {
        auto tp = target->parameters();
        auto op = online->parameters();
        for (std::size_t i = 0; i < tp.size(); ++i) tp[i].add_(c.target_rate * (op[i] - tp[i]));
      }
    }
    agent.Update(batch);
    EXPECT_LT(max_diff(Flatten(*agent.critic()), Flatten(*critic)), 2e-5) << "update " << t;
    EXPECT_LT(max_diff(Flatten(*agent.actor()), Flatten(*actor)), 2e-5) << "update " << t;
    EXPECT_LT(max_diff(Flatten(*agent.critic_target()), Flatten(*critic_t)), 2e-5) << "update " << t;
    EXPECT_LT(max_diff(Flatten(*agent.actor_target()), Flatten(*actor_t)), 2e-5) << "update " << t;
  }
  // The parameters moved far beyond the tolerance (12 and 6 Adam steps of about lr each).
  EXPECT_GT(max_diff(Flatten(*actor), actor_start), 3e-3);
  EXPECT_GT(max_diff(Flatten(*critic), critic_start), 1e-2);
  EXPECT_EQ(agent.actor_optimizer().step_count(), 6);
  EXPECT_EQ(agent.critic_optimizer().step_count(), 12);
}

INSTANTIATE_TEST_SUITE_P(ObsDims, Td3UpdateTest, ::testing::Values(5, 3));

TEST(Td3AgentTest, TargetsMoveByExactlyTau) {
  Td3Config c;
  c.hidden = {32, 16};
  c.actor_lr = c.critic_lr = 0.05;  // large steps so τ (θ − θ') is well above float resolution
  c.policy_delay = 1;
  Td3Agent agent(c, 5, 3);
  const ReplayBatch batch = MakeBatch(8, 5, 2);
  for (int k = 0; k < 3; ++k) agent.Update(batch);
  const torch::Tensor at0 = Flatten(*agent.actor_target()).to(torch::kFloat64);
  const torch::Tensor ct0 = Flatten(*agent.critic_target()).to(torch::kFloat64);
  agent.Update(batch);
  const torch::Tensor a1 = Flatten(*agent.actor()).to(torch::kFloat64);
  const torch::Tensor c1 = Flatten(*agent.critic()).to(torch::kFloat64);
  const torch::Tensor at1 = Flatten(*agent.actor_target()).to(torch::kFloat64);
  const torch::Tensor ct1 = Flatten(*agent.critic_target()).to(torch::kFloat64);
  EXPECT_GT((a1 - at0).abs().max().item<double>(), 0.05);
  EXPECT_LT((at1 - at0 - 0.005 * (a1 - at0)).abs().max().item<double>(), 1e-7);
  EXPECT_LT((ct1 - ct0 - 0.005 * (c1 - ct0)).abs().max().item<double>(), 1e-7);
}

TEST(Td3AgentTest, TargetPolicyNoiseIsClipped) {
  // σ = 10 with clip 0 must give exactly the noise-free update; with clip 0.1 it must not.
  Td3Config base;
  base.hidden = {32, 16};
  base.target_noise = 0.0;
  Td3Config clipped_to_zero = base, clipped = base;
  clipped_to_zero.target_noise = 10.0;
  clipped_to_zero.target_noise_clip = 0.0;
  clipped.target_noise = 10.0;
  clipped.target_noise_clip = 0.1;
  Td3Agent a(base, 5, 8), b(clipped_to_zero, 5, 8), c(clipped, 5, 8);
  const ReplayBatch batch = MakeBatch(16, 5, 4);
  const double ya = Metric(a.Update(batch), "target_mean");
  const double yb = Metric(b.Update(batch), "target_mean");
  const double yc = Metric(c.Update(batch), "target_mean");
  EXPECT_EQ(ya, yb);
  EXPECT_TRUE(torch::equal(Flatten(*a.critic()), Flatten(*b.critic())));
  EXPECT_NE(ya, yc);
  // |ε| ≤ 0.1 moves each Q' by at most 0.1 · max |∂Q'/∂a|; far below what unclipped σ = 10 would.
  EXPECT_LT(std::abs(ya - yc), 0.05);
}

TEST(Td3AgentTest, ExplorationScheduleAndClipping) {
  Td3Config c;
  c.exploration_initial = 2.0;
  c.exploration_decay = 0.9992;
  Td3Agent agent(c, 5, 4);
  EXPECT_DOUBLE_EQ(agent.ExplorationStd(0), 2.0);
  EXPECT_NEAR(agent.ExplorationStd(1000), 2.0 * std::exp(1000 * std::log(0.9992)), 1e-12);
  std::vector<float> obs(5 * 4000, 10.0f), det(4000), noisy(4000);
  agent.Act(obs.data(), 4000, det.data());
  agent.ActWithExploration(obs.data(), 4000, 0, noisy.data());
  double sum = 0, sum2 = 0;
  int clipped = 0;
  for (int i = 0; i < 4000; ++i) {
    EXPECT_LE(std::abs(noisy[i]), 3.0f);
    clipped += std::abs(noisy[i]) == 3.0f;
    const double e = noisy[i] - det[i];
    sum += e;
    sum2 += e * e;
  }
  EXPECT_GT(clipped, 0);  // σ = 2 around |π| < 3 must hit the bound sometimes
  // Far from the bound (σ small), the noise has the scheduled standard deviation.
  std::vector<float> noisy2(4000);
  agent.ActWithExploration(obs.data(), 4000, 5000, noisy2.data());  // σ = 2·0.9992^5000 ≈ 0.0366
  sum = sum2 = 0;
  for (int i = 0; i < 4000; ++i) {
    const double e = noisy2[i] - det[i];
    sum += e;
    sum2 += e * e;
  }
  const double sigma = agent.ExplorationStd(5000);
  EXPECT_NEAR(std::sqrt(sum2 / 4000), sigma, 0.05 * sigma);
  EXPECT_NEAR(sum / 4000, 0.0, 5 * sigma / std::sqrt(4000.0));
  const torch::Tensor t = agent.Act(torch::full({4000, 5}, 10.0f));
  for (int i = 0; i < 4000; i += 997) EXPECT_EQ(t[i][0].item<float>(), det[i]);
}

void Fill(Td3Agent& agent, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::vector<float> s(5), s2(5);
  for (int t = 0; t < n; ++t) {
    for (int k = 0; k < 5; ++k) {
      s[k] = 10.0f + 5.0f * g(rng);
      s2[k] = 10.0f + 5.0f * g(rng);
    }
    agent.Observe(s.data(), std::clamp(g(rng), -3.0f, 3.0f), g(rng), s2.data(), t % 17 == 0);
  }
}

void ExpectSameState(const Td3Agent& a, const Td3Agent& b) {
  EXPECT_TRUE(torch::equal(Flatten(*a.actor()), Flatten(*b.actor())));
  EXPECT_TRUE(torch::equal(Flatten(*a.critic()), Flatten(*b.critic())));
  EXPECT_TRUE(torch::equal(Flatten(*a.actor_target()), Flatten(*b.actor_target())));
  EXPECT_TRUE(torch::equal(Flatten(*a.critic_target()), Flatten(*b.critic_target())));
  EXPECT_TRUE(torch::equal(a.actor_optimizer().exp_avg_sq(), b.actor_optimizer().exp_avg_sq()));
  EXPECT_TRUE(torch::equal(a.critic_optimizer().exp_avg(), b.critic_optimizer().exp_avg()));
  EXPECT_EQ(a.update_count(), b.update_count());
}

TEST(Td3AgentTest, SameSeedIsBitwiseReproducibleAndSeedsDiffer) {
  Td3Config c;
  Td3Agent a(c, 5, 11), b(c, 5, 11), other(c, 5, 12);
  EXPECT_FALSE(torch::equal(Flatten(*a.actor()), Flatten(*other.actor())));
  Fill(a, 100, 1);
  Fill(b, 100, 1);
  for (int k = 0; k < 9; ++k) {
    a.Update();
    b.Update();
  }
  ExpectSameState(a, b);
}

// The second update thread only moves critic Q2's passes, its Adam slice and the critic's soft
// target update to another core: every element is computed by the same operations, so the
// run is bitwise that of one thread (including the actor steps and the targets).
TEST(Td3AgentTest, TwoUpdateThreadsAreBitwiseOneThread) {
  Td3Config one, two;
  one.update_threads = 1;
  two.update_threads = 2;
  Td3Agent a(one, 5, 31), b(two, 5, 31);
  Fill(a, 300, 3);
  Fill(b, 300, 3);
  std::vector<torch::Tensor> critic_start;
  for (const auto& w : b.critic()->weights()) critic_start.push_back(w.detach().clone());
  const torch::Tensor actor_start = Flatten(*b.actor());
  for (int k = 0; k < 11; ++k) {
    const auto ma = a.Update(), mb = b.Update();
    ASSERT_EQ(ma.size(), mb.size());
    for (std::size_t i = 0; i < ma.size(); ++i) EXPECT_EQ(ma[i].value, mb[i].value) << ma[i].name;
  }
  ExpectSameState(a, b);
  EXPECT_TRUE(torch::equal(a.critic_optimizer().exp_avg_sq(), b.critic_optimizer().exp_avg_sq()));
  // Every layer of both critics and the actor moved, so a lane that skipped its half would show.
  for (std::size_t l = 0; l < critic_start.size(); ++l) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_GT((b.critic()->weights()[l][k] - critic_start[l][k]).abs().max().item<double>(), 0.0) << l << k;
    }
  }
  EXPECT_GT((Flatten(*b.actor()) - actor_start).abs().max().item<double>(), 0.0);
}

TEST(Td3AgentTest, SaveLoadResumesBitwise) {
  Td3Config c;
  Td3Agent a(c, 5, 21);
  Fill(a, 200, 2);
  for (int k = 0; k < 7; ++k) a.Update();  // odd: the next update is a policy update
  std::stringstream ss;
  a.Save(ss);
  const std::string bytes = ss.str();
  Td3Agent b(c, 5, 999);  // a different seed: everything must come from the checkpoint
  b.Load(ss);
  ExpectSameState(a, b);
  std::vector<float> obs(5 * 8, 12.0f), ua(8), ub(8);
  for (int k = 0; k < 5; ++k) {
    Fill(a, 3, 100 + k);
    Fill(b, 3, 100 + k);
    a.Update();
    b.Update();
    a.ActWithExploration(obs.data(), 8, k, ua.data());
    b.ActWithExploration(obs.data(), 8, k, ub.data());
    EXPECT_EQ(ua, ub);
  }
  ExpectSameState(a, b);
  EXPECT_EQ(a.replay().total_added(), b.replay().total_added());

  // Truncated or corrupted checkpoints are rejected.
  Td3Agent c2(c, 5, 1);
  for (std::size_t cut : {std::size_t{10}, bytes.size() / 2, bytes.size() - 1}) {
    std::stringstream t(bytes.substr(0, cut));
    EXPECT_THROW(c2.Load(t), CheckpointError) << cut;
  }
  Td3Agent scenario_b(c, 3, 1);
  std::stringstream again(bytes);
  EXPECT_THROW(scenario_b.Load(again), CheckpointError);
}

// 1-D task: x' = clip(x + 0.25 u, ±2), r = −|x'|, u ∈ [−1, 1], 10 steps per episode.
// The zero policy returns −10 |x0|; driving straight to 0 returns about −1.5 from |x0| = 1.
double Rollout(Td3Agent& agent, float x0) {
  float x = x0, ret = 0;
  for (int t = 0; t < 10; ++t) {
    const float obs[3] = {x, 0.0f, 0.0f};
    float u;
    agent.Act(obs, 1, &u);
    x = std::clamp(x + 0.25f * u, -2.0f, 2.0f);
    ret += -std::abs(x);
  }
  return ret;
}

TEST(Td3AgentLearningTest, DrivesScalarStateToZero) {
  Td3Config c;
  c.hidden = {64, 64};
  c.actor_lr = 1e-3;
  c.critic_lr = 1e-3;
  c.batch_size = 64;
  c.warmup_transitions = 64;
  c.action_max = 1.0;
  c.exploration_initial = 0.5;
  c.exploration_decay = 0.99;
  c.observation_offset = {0, 0, 0, 0, 0};
  c.observation_scale = {1, 1, 1, 1, 1};
  Td3Agent agent(c, 3, 2024);
  std::mt19937_64 env_rng(5);
  std::uniform_real_distribution<float> start(-1.5f, 1.5f);
  for (int episode = 0; episode < 300; ++episode) {
    float x = start(env_rng);
    for (int t = 0; t < 10; ++t) {
      const float obs[3] = {x, 0.0f, 0.0f};
      float u;
      agent.ActWithExploration(obs, 1, episode, &u);
      const float x2 = std::clamp(x + 0.25f * u, -2.0f, 2.0f);
      const float next[3] = {x2, 0.0f, 0.0f};
      agent.Observe(obs, u, -std::abs(x2), next, t == 9);
      if (agent.CanUpdate()) agent.Update();
      x = x2;
    }
  }
  double mean = 0, zero_policy = 0;
  const std::vector<float> starts = {-1.0f, -0.6f, -0.2f, 0.2f, 0.6f, 1.0f};
  for (float x0 : starts) {
    mean += Rollout(agent, x0) / starts.size();
    zero_policy += -10.0 * std::abs(x0) / starts.size();
  }
  // Stated return: ≥ −1.5 on average (zero policy −6.0, straight-to-zero ≈ −0.75).
  EXPECT_GT(mean, -1.5) << "zero policy " << zero_policy;
  RecordProperty("mean_return", std::to_string(mean));
}

}  // namespace
}  // namespace ecodrive
