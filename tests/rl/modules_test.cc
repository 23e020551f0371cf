// Actor / twin critic shapes and gradients (hand-written backward vs autograd),
// flat parameter aliasing, the fused Adam, and the replay buffer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "lib/rl/actor.h"
#include "lib/rl/flat_adam.h"
#include "lib/rl/flat_parameters.h"
#include "lib/rl/observation_normalizer.h"
#include "lib/rl/replay_buffer.h"
#include "lib/rl/tensor_io.h"
#include "lib/rl/twin_critic.h"
#include "tests/rl/test_util.h"

namespace ecodrive {
namespace {

double MaxAbsDiff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

class ModulesTest : public ::testing::TestWithParam<int> {};  // obs_dim 5 (C) and 3 (B)

TEST_P(ModulesTest, ActorShapesAndBounds) {
  const int d = GetParam();
  Actor actor(d, std::vector<int>{256, 128}, 3.0);
  std::mt19937_64 rng(1);
  actor->ResetParameters(rng);
  EXPECT_EQ(actor->parameters().size(), 6u);
  EXPECT_EQ(actor->layers()[0]->weight.sizes(), (std::vector<int64_t>{256, d}));
  EXPECT_EQ(actor->layers()[1]->weight.sizes(), (std::vector<int64_t>{128, 256}));
  EXPECT_EQ(actor->layers()[2]->weight.sizes(), (std::vector<int64_t>{1, 128}));
  const torch::Tensor x = torch::randn({7, d}) * 100.0;  // saturates tanh
  const torch::Tensor a = actor->forward(x).action;
  EXPECT_EQ(a.sizes(), (std::vector<int64_t>{7, 1}));
  EXPECT_LE(a.abs().max().item<double>(), 3.0);
  // Init bounds U(−1/√fan_in, 1/√fan_in).
  EXPECT_LE(actor->layers()[1]->weight.abs().max().item<double>(), 1.0 / 16.0);
  EXPECT_GT(actor->layers()[1]->weight.abs().max().item<double>(), 0.9 / 16.0);
}

TEST_P(ModulesTest, CriticShapesAndIndependentHeads) {
  const int d = GetParam();
  TwinCritic critic(d, std::vector<int>{256, 128});
  std::mt19937_64 rng(2);
  critic->ResetParameters(rng);
  const torch::Tensor s = torch::randn({5, d});
  const torch::Tensor a = torch::randn({5, 1});
  const TwinCriticOutput q = critic->forward(s, a);
  EXPECT_EQ(q.q1.sizes(), (std::vector<int64_t>{5, 1}));
  EXPECT_EQ(q.q2.sizes(), (std::vector<int64_t>{5, 1}));
  EXPECT_GT(MaxAbsDiff(q.q1, q.q2), 1e-4);  // two differently initialised critics
  // Perturbing critic 2's weights leaves Q1 unchanged.
  {
    torch::NoGradGuard g;
    critic->weights()[1][1].add_(1.0);
  }
  const TwinCriticOutput q2 = critic->forward(s, a);
  EXPECT_TRUE(torch::equal(q.q1, q2.q1));
  EXPECT_GT(MaxAbsDiff(q.q2, q2.q2), 1e-3);
  // Q1 equals an explicit per-critic MLP with the stacked weights of index 0.
  torch::Tensor x = torch::cat({s, a}, 1);
  for (std::size_t l = 0; l < critic->weights().size(); ++l) {
    x = torch::matmul(x, critic->weights()[l][0]) + critic->biases()[l][0];
    if (l + 1 < critic->weights().size()) x = torch::relu(x);
  }
  EXPECT_LT(MaxAbsDiff(x, q2.q1), 1e-5);
}

TEST_P(ModulesTest, ActorHandBackwardMatchesAutograd) {
  const int d = GetParam();
  Actor actor(d, std::vector<int>{256, 128}, 3.0);
  std::mt19937_64 rng(3);
  actor->ResetParameters(rng);
  const torch::Tensor x = torch::randn({16, d});
  const torch::Tensor w = torch::randn({16, 1});  // L = Σ w ⊙ a
  for (auto& p : actor->parameters()) p.mutable_grad() = torch::Tensor();
  (actor->forward(x).action * w).sum().backward();
  std::vector<torch::Tensor> grads;
  for (const auto& p : actor->parameters()) grads.push_back(torch::empty_like(p));
  ActorTape tape;
  {
    torch::NoGradGuard g;
    const torch::Tensor a = actor->ForwardTape(x, tape);
    EXPECT_LT(MaxAbsDiff(a, actor->forward(x).action), 1e-6);
    actor->BackwardTape(tape, w, grads);
  }
  const auto params = actor->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    ASSERT_TRUE(params[i].grad().defined());
    EXPECT_GT(params[i].grad().abs().max().item<double>(), 0.0) << "no gradient reaches parameter " << i;
    EXPECT_LT(MaxAbsDiff(grads[i], params[i].grad()), 1e-5) << "parameter " << i;
  }
}

TEST_P(ModulesTest, CriticHandBackwardMatchesAutograd) {
  const int d = GetParam();
  TwinCritic critic(d, std::vector<int>{256, 128});
  std::mt19937_64 rng(4);
  critic->ResetParameters(rng);
  const torch::Tensor in = torch::randn({16, d + 1});
  const torch::Tensor w = torch::randn({2, 16, 1});
  (critic->ForwardStacked(in) * w).sum().backward();
  std::vector<torch::Tensor> grads;
  for (const auto& p : critic->parameters()) grads.push_back(torch::empty_like(p));
  TwinCriticTape tape;
  {
    torch::NoGradGuard g;
    critic->ForwardTape(in, tape);
    critic->BackwardTape(tape, w, grads);
  }
  const auto params = critic->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    EXPECT_GT(params[i].grad().abs().max().item<double>(), 0.0) << "parameter " << i;
    EXPECT_LT(MaxAbsDiff(grads[i], params[i].grad()), 1e-5) << "parameter " << i;
  }
  // dQ1/da against autograd with respect to the action column.
  torch::Tensor a = in.narrow(1, d, 1).clone().set_requires_grad(true);
  const torch::Tensor w1 = torch::randn({16, 1});
  (critic->forward(in.narrow(1, 0, d), a).q1 * w1).sum().backward();
  CriticInputGradTape t1;
  torch::NoGradGuard g;
  critic->ForwardQ1Tape(in, t1);
  EXPECT_LT(MaxAbsDiff(critic->BackwardQ1ToAction(t1, w1), a.grad()), 1e-5);
}

// One observation (acting with E = 1) takes the matrix-vector path of lib/rl/dense_layer.cc;
// it must agree with the module's autograd forward, row by row of a batch.
TEST_P(ModulesTest, SingleRowPassesMatchTheModules) {
  const int d = GetParam();
  Actor actor(d, std::vector<int>{256, 128}, 3.0);
  TwinCritic critic(d, std::vector<int>{256, 128});
  std::mt19937_64 rng(5);
  actor->ResetParameters(rng);
  critic->ResetParameters(rng);
  const torch::Tensor x = torch::randn({4, d + 1});
  torch::NoGradGuard g;
  const torch::Tensor a_ref = actor->forward(x.narrow(1, 0, d).contiguous()).action;
  const torch::Tensor q_ref = critic->ForwardStacked(x);
  EXPECT_GT(MaxAbsDiff(a_ref[0], a_ref[1]), 1e-4);  // rows differ, so a row mix-up would show
  for (int64_t i = 0; i < 4; ++i) {
    ActorTape at;
    TwinCriticTape ct;
    CriticInputGradTape q1t;
    const torch::Tensor row = x.narrow(0, i, 1).contiguous();
    EXPECT_LT(MaxAbsDiff(actor->ForwardTape(row.narrow(1, 0, d).contiguous(), at), a_ref[i]), 1e-6) << i;
    const torch::Tensor q = critic->ForwardTape(row, ct);
    EXPECT_LT(MaxAbsDiff(q[0][0], q_ref[0][i]), 1e-5) << i;
    EXPECT_LT(MaxAbsDiff(q[1][0], q_ref[1][i]), 1e-5) << i;
    EXPECT_LT(MaxAbsDiff(critic->ForwardQ1Tape(row, q1t)[0], q_ref[0][i]), 1e-5) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(ObsDims, ModulesTest, ::testing::Values(5, 3));

TEST(FlatParametersTest, AliasesModuleParametersAndKeepsValues) {
  Actor actor(5, std::vector<int>{8, 4}, 3.0);
  const torch::Tensor before = testing_rl::Flatten(*actor);
  FlatParameters flat(*actor);
  EXPECT_EQ(flat.numel(), 5 * 8 + 8 + 8 * 4 + 4 + 4 + 1);
  EXPECT_TRUE(torch::equal(flat.flat(), before));
  torch::NoGradGuard g;
  flat.flat().fill_(0.25f);
  EXPECT_EQ(actor->layers()[1]->weight[2][3].item<float>(), 0.25f);
  flat.grads()[2].fill_(7.0f);  // fc1.weight gradient view
  EXPECT_EQ(flat.grad_flat()[5 * 8 + 8].item<float>(), 7.0f);
  EXPECT_EQ(flat.grad_flat()[5 * 8 + 7].item<float>(), 0.0f);
}

TEST(FlatAdamTest, FirstStepIsLrTimesSignLikeRatio) {
  // m̂ = g, v̂ = g²  ⇒  Δθ = −lr · g / (|g| + ε).
  const double lr = 1e-3, eps = 1e-8;
  FlatAdam adam(6, AdamOptions{lr, 0.9, 0.999, eps});
  torch::Tensor p = torch::tensor({0.5f, -1.0f, 2.0f, 0.0f, 3.0f, 1.0f});
  const torch::Tensor g = torch::tensor({1.0f, -0.5f, 1e-3f, 0.0f, 2e-8f, -4.0f});
  const torch::Tensor p0 = p.clone();
  adam.Step(p, g);
  for (int i = 0; i < 6; ++i) {
    const double gi = g[i].item<double>();
    const double expected = p0[i].item<double>() - lr * gi / (std::abs(gi) + eps);
    // float32 rounding of θ itself: ≤ 1 ulp ≈ 1.2e-7 · |θ|.
    EXPECT_NEAR(p[i].item<double>(), expected, 2.5e-7 * std::max(1.0, std::abs(expected))) << i;
  }
  EXPECT_EQ(adam.step_count(), 1);
}

TEST(FlatAdamTest, MatchesTorchOptimAdamOverSteps) {
  torch::manual_seed(5);
  torch::Tensor ref = torch::randn({1000}).set_requires_grad(true);
  torch::Tensor mine = ref.detach().clone();
  torch::optim::Adam opt({ref}, torch::optim::AdamOptions(1e-3));
  FlatAdam adam(1000, AdamOptions{1e-3});
  for (int s = 0; s < 20; ++s) {
    const torch::Tensor g = torch::randn({1000});
    ref.mutable_grad() = g.clone();
    opt.step();
    adam.Step(mine, g);
  }
  EXPECT_LT(MaxAbsDiff(mine, ref.detach()), 1e-6);
}

TEST(FlatAdamTest, FusedSoftUpdateMovesTheTargetTowardsTheSteppedParameters) {
  // Over a sub-range, in one pass: θ and the moments exactly as Apply's, and the target as the
  // three tensor operations θ' + τ (θ_new − θ') (each one IEEE operation, so exact too); the
  // target outside the range is untouched.
  torch::manual_seed(9);
  const int64_t n = 1003, begin = 17, end = 990;  // a vector tail at each end
  const double tau = 0.005;
  FlatAdam fused(n, AdamOptions{1e-3}), plain(n, AdamOptions{1e-3});
  torch::Tensor p_fused = torch::randn({n}), target = torch::randn({n});
  torch::Tensor p_plain = p_fused.clone(), target_ref = target.clone();
  const torch::Tensor target0 = target.clone();
  for (int s = 0; s < 3; ++s) {
    const torch::Tensor g = torch::randn({n});
    fused.ApplyAndSoftUpdate(fused.BeginStep(), p_fused, g, target, tau, begin, end);
    plain.Apply(plain.BeginStep(), p_plain, g, begin, end);
    torch::Tensor t = target_ref.narrow(0, begin, end - begin);
    t.copy_(t + static_cast<float>(tau) * (p_plain.narrow(0, begin, end - begin) - t));
  }
  EXPECT_TRUE(torch::equal(p_fused, p_plain));
  EXPECT_TRUE(torch::equal(fused.exp_avg(), plain.exp_avg()));
  EXPECT_TRUE(torch::equal(fused.exp_avg_sq(), plain.exp_avg_sq()));
  EXPECT_TRUE(torch::equal(target, target_ref));
  EXPECT_TRUE(torch::equal(target.narrow(0, 0, begin), target0.narrow(0, 0, begin)));
  EXPECT_TRUE(torch::equal(target.narrow(0, end, n - end), target0.narrow(0, end, n - end)));
  EXPECT_GT(MaxAbsDiff(target.narrow(0, begin, end - begin), target0.narrow(0, begin, end - begin)), 1e-4);
}

TEST(FlatAdamTest, SaveLoadRoundTripAndTruncation) {
  FlatAdam a(10, AdamOptions{1e-2});
  torch::Tensor p = torch::zeros({10});
  a.Step(p, torch::ones({10}));
  a.Step(p, torch::full({10}, -2.0f));
  std::stringstream ss;
  a.Save(ss);
  FlatAdam b(10, AdamOptions{1e-2});
  b.Load(ss);
  EXPECT_EQ(b.step_count(), 2);
  EXPECT_TRUE(torch::equal(a.exp_avg(), b.exp_avg()));
  EXPECT_TRUE(torch::equal(a.exp_avg_sq(), b.exp_avg_sq()));
  const std::string bytes = ss.str();
  std::stringstream cut(bytes.substr(0, bytes.size() - 5));
  EXPECT_THROW(b.Load(cut), CheckpointError);
  FlatAdam wrong(11, AdamOptions{1e-2});
  std::stringstream again(bytes);
  EXPECT_THROW(wrong.Load(again), CheckpointError);
}

TEST(ObservationNormalizerTest, PicksScenarioEntries) {
  Td3Config c;
  c.observation_offset = {1, 2, 3, 4, 5};
  c.observation_scale = {10, 20, 30, 40, 50};
  const ObservationNormalizer n3(c, 3);
  EXPECT_EQ(n3.offset(), (std::vector<float>{1, 3, 4}));
  EXPECT_EQ(n3.scale(), (std::vector<float>{10, 30, 40}));
  const float in[3] = {21.0f, 3.0f, 0.0f};
  float out[3];
  n3.NormalizeRow(in, out);
  EXPECT_FLOAT_EQ(out[0], 2.0f);
  EXPECT_FLOAT_EQ(out[1], 0.0f);
  EXPECT_FLOAT_EQ(out[2], -0.1f);
  EXPECT_THROW(ObservationNormalizer(c, 4), std::invalid_argument);
}

TEST(ReplayBufferTest, RingOverwritesOldest) {
  ReplayBuffer buf(3, 2);
  for (int t = 0; t < 5; ++t) {
    const float s[2] = {float(t), float(10 * t)};
    const float n[2] = {float(t + 1), 0.0f};
    buf.Add(s, 0.1f * t, -float(t), n, t == 4);
  }
  EXPECT_EQ(buf.size(), 3);
  EXPECT_EQ(buf.total_added(), 5);
  // Slots 0,1 hold transitions 3,4; slot 2 holds transition 2.
  EXPECT_EQ(buf.obs(0)[0], 3.0f);
  EXPECT_EQ(buf.obs(1)[1], 40.0f);
  EXPECT_EQ(buf.obs(2)[0], 2.0f);
  EXPECT_EQ(buf.reward(1), -4.0f);
  EXPECT_EQ(buf.done(1), 1.0f);
  EXPECT_EQ(buf.done(0), 0.0f);
  EXPECT_FLOAT_EQ(buf.action(2), 0.2f);
  EXPECT_EQ(buf.next_obs(0)[0], 4.0f);
}

TEST(ReplayBufferTest, SamplingIsUniformAndReproducible) {
  ReplayBuffer buf(8, 1);
  for (int t = 0; t < 8; ++t) {
    const float s = float(t);
    buf.Add(&s, 0, 0, &s, false);
  }
  std::mt19937_64 rng(7), rng2(7);
  std::vector<int> idx, idx2, counts(8, 0);
  const int draws = 80000;
  buf.SampleIndices(draws, rng, idx);
  buf.SampleIndices(draws, rng2, idx2);
  EXPECT_EQ(idx, idx2);
  for (int i : idx) ++counts[i];
  // Each count ~ Binomial(80000, 1/8): mean 10000, sd ≈ 93.5; allow 5 sd.
  for (int c : counts) EXPECT_NEAR(c, 10000, 470);
  const ReplayBatch b = buf.Sample(4, rng);
  EXPECT_EQ(b.obs.sizes(), (std::vector<int64_t>{4, 1}));
  EXPECT_EQ(b.done.sizes(), (std::vector<int64_t>{4, 1}));
  ReplayBuffer empty(4, 1);
  EXPECT_THROW(empty.SampleIndices(1, rng, idx), std::logic_error);
}

TEST(ReplayBufferTest, SaveLoadRoundTrip) {
  ReplayBuffer a(4, 3);
  for (int t = 0; t < 6; ++t) {
    const float s[3] = {float(t), 1.5f, -2.0f};
    const float n[3] = {float(t) + 0.5f, 2.5f, 3.0f};
    a.Add(s, 0.25f * t, 1.0f - t, n, t % 2 == 0);
  }
  std::stringstream ss;
  a.Save(ss);
  ReplayBuffer b(4, 3);
  b.Load(ss);
  EXPECT_EQ(b.size(), 4);
  EXPECT_EQ(b.total_added(), 6);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.obs(i)[k], b.obs(i)[k]);
      EXPECT_EQ(a.next_obs(i)[k], b.next_obs(i)[k]);
    }
    EXPECT_EQ(a.action(i), b.action(i));
    EXPECT_EQ(a.reward(i), b.reward(i));
    EXPECT_EQ(a.done(i), b.done(i));
  }
  // The next Add goes to the same slot in both.
  const float s[3] = {9, 9, 9};
  a.Add(s, 0, 0, s, false);
  b.Add(s, 0, 0, s, false);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.obs(i)[0], b.obs(i)[0]);
  ReplayBuffer other(5, 3);
  std::stringstream again;
  a.Save(again);
  EXPECT_THROW(other.Load(again), CheckpointError);
}

}  // namespace
}  // namespace ecodrive
