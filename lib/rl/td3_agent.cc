#include "lib/rl/td3_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lib/rl/tensor_io.h"

namespace ecodrive {
namespace {

constexpr std::uint64_t kFormatVersion = 1;

std::mt19937_64 MakeStream(std::uint64_t seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), stream, 0x7d3u};
  return std::mt19937_64(seq);
}

int64_t NumParameters(const torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

const Td3Config& Checked(const Td3Config& c) {
  if (c.hidden.empty()) throw std::invalid_argument("td3.hidden: at least one hidden layer");
  if (c.batch_size < 1 || c.replay_capacity < 1 || c.policy_delay < 1) {
    throw std::invalid_argument("td3: batch_size, replay_capacity and policy_delay must be >= 1");
  }
  if (c.update_threads != 1 && c.update_threads != 2) throw std::invalid_argument("td3.update_threads: 1 or 2");
  return c;
}

}  // namespace

/// Preallocated minibatch tensors and tapes; rebuilt only when the batch size changes.
struct Td3Agent::Workspace {
  int batch = -1;
  torch::Tensor obs_n, next_obs_n;           // [B, d] normalised
  torch::Tensor critic_in, target_in, pi_in;  // [B, d + 1] = [obs_n, a]
  torch::Tensor grad_q;                       // [2, B, 1]
  torch::Tensor grad_q1;                      // [B, 1], constant −1/B
  std::vector<float> reward, done, target;
  std::vector<int> idx;
  ActorTape actor_tape, target_actor_tape, act_tape;
  TwinCriticTape critic_tape, target_critic_tape;
  CriticInputGradTape q1_tape;
  torch::Tensor act_in;  // [E, d]

  void Resize(int b, int d) {
    if (b == batch) return;
    batch = b;
    obs_n = torch::empty({b, d});
    next_obs_n = torch::empty({b, d});
    critic_in = torch::empty({b, d + 1});
    target_in = torch::empty({b, d + 1});
    pi_in = torch::empty({b, d + 1});
    grad_q = torch::empty({2, b, 1});
    grad_q1 = torch::full({b, 1}, -1.0f / static_cast<float>(b));
    reward.assign(b, 0.0f);
    done.assign(b, 0.0f);
    target.assign(b, 0.0f);
  }

  /// Writes transitions of the minibatch (physical observations) into the network inputs, with
  /// the tensors' data pointers taken once per minibatch (each data_ptr is a library call).
  class RowWriter {
   public:
    RowWriter(Workspace& w, const ObservationNormalizer& norm)
        : norm_(norm),
          d_(norm.obs_dim()),
          obs_n_(w.obs_n.data_ptr<float>()),
          next_obs_n_(w.next_obs_n.data_ptr<float>()),
          critic_in_(w.critic_in.data_ptr<float>()),
          pi_in_(w.pi_in.data_ptr<float>()),
          target_in_(w.target_in.data_ptr<float>()),
          reward_(w.reward.data()),
          done_(w.done.data()) {}

    /// Transition k.
    void Set(int k, const float* obs, const float* next, float action, float r, float d_flag) const {
      float* on = obs_n_ + k * d_;
      float* nn = next_obs_n_ + k * d_;
      norm_.NormalizeRow(obs, on);
      norm_.NormalizeRow(next, nn);
      std::copy(on, on + d_, critic_in_ + k * (d_ + 1));
      std::copy(on, on + d_, pi_in_ + k * (d_ + 1));
      std::copy(nn, nn + d_, target_in_ + k * (d_ + 1));
      critic_in_[k * (d_ + 1) + d_] = action;
      reward_[k] = r;
      done_[k] = d_flag;
    }

   private:
    const ObservationNormalizer& norm_;
    int d_;
    float *obs_n_, *next_obs_n_, *critic_in_, *pi_in_, *target_in_, *reward_, *done_;
  };
};

Td3Agent::Td3Agent(const Td3Config& config, int obs_dim, std::uint64_t seed)
    : config_(Checked(config)),
      normalizer_(config_, obs_dim),
      actor_(obs_dim, config_.hidden, config_.action_max),
      actor_target_(obs_dim, config_.hidden, config_.action_max),
      critic_(obs_dim, config_.hidden),
      critic_target_(obs_dim, config_.hidden),
      actor_adam_(NumParameters(*actor_), AdamOptions{config_.actor_lr}),
      critic_adam_(NumParameters(*critic_), AdamOptions{config_.critic_lr}),
      replay_(config_.replay_capacity, obs_dim),
      exploration_rng_(MakeStream(seed, 1)),
      target_noise_rng_(MakeStream(seed, 2)),
      replay_rng_(MakeStream(seed, 3)),
      ws_(std::make_unique<Workspace>()) {
  std::mt19937_64 init_rng = MakeStream(seed, 0);
  actor_->ResetParameters(init_rng);
  critic_->ResetParameters(init_rng);
  actor_flat_ = std::make_unique<FlatParameters>(*actor_);
  critic_flat_ = std::make_unique<FlatParameters>(*critic_);
  actor_target_flat_ = std::make_unique<FlatParameters>(*actor_target_);
  critic_target_flat_ = std::make_unique<FlatParameters>(*critic_target_);
  torch::NoGradGuard no_grad;
  actor_target_flat_->flat().copy_(actor_flat_->flat());
  critic_target_flat_->flat().copy_(critic_flat_->flat());
  for (int k = 0; k < 2; ++k) critic_ranges_[k] = critic_->ParameterRanges(k);
  if (config_.update_threads == 2) side_ = std::make_unique<SideThread>();
}

Td3Agent::~Td3Agent() = default;

double Td3Agent::ExplorationStd(int episode) const {
  return config_.exploration_initial * std::pow(config_.exploration_decay, static_cast<double>(episode));
}

void Td3Agent::Act(const float* obs, int count, float* actions) {
  const int d = obs_dim();
  if (!ws_->act_in.defined() || ws_->act_in.size(0) != count) ws_->act_in = torch::empty({count, d});
  float* in = ws_->act_in.data_ptr<float>();
  for (int e = 0; e < count; ++e) normalizer_.NormalizeRow(obs + e * d, in + e * d);
  c10::InferenceMode guard;
  const torch::Tensor& a = actor_->ForwardTape(ws_->act_in, ws_->act_tape);
  std::copy(a.data_ptr<float>(), a.data_ptr<float>() + count, actions);
}

torch::Tensor Td3Agent::Act(const torch::Tensor& obs) {
  TORCH_CHECK(obs.dim() == 2 && obs.size(1) == obs_dim(), "Td3Agent::Act: expected [E, ", obs_dim(), "]");
  const torch::Tensor in = obs.to(torch::kFloat32).contiguous();
  torch::Tensor out = torch::empty({obs.size(0), 1});
  Act(in.data_ptr<float>(), static_cast<int>(obs.size(0)), out.data_ptr<float>());
  return out;
}

void Td3Agent::ActWithExploration(const float* obs, int count, int episode, float* actions) {
  Act(obs, count, actions);
  const double sigma = ExplorationStd(episode);
  const auto amax = static_cast<float>(config_.action_max);
  if (!(sigma > 0.0)) return;  // N(0, 0) is the zero noise; std::normal_distribution needs σ > 0
  std::normal_distribution<double> noise(0.0, sigma);  // fresh per call: its state is the engine only
  for (int e = 0; e < count; ++e) {
    actions[e] = std::clamp(actions[e] + static_cast<float>(noise(exploration_rng_)), -amax, amax);
  }
}

void Td3Agent::Observe(const float* obs, float action, float reward, const float* next_obs, bool done) {
  replay_.Add(obs, action, reward, next_obs, done);
}

bool Td3Agent::CanUpdate() const { return replay_.size() >= std::max(1, config_.warmup_transitions); }

std::vector<MetricRecord> Td3Agent::Update() {
  const int b = config_.batch_size;
  const int d = obs_dim();
  Workspace& w = *ws_;
  w.Resize(b, d);
  replay_.SampleIndices(b, replay_rng_, w.idx);
  const Workspace::RowWriter rows(w, normalizer_);
  for (int k = 0; k < b; ++k) {
    const int i = w.idx[k];
    rows.Set(k, replay_.obs(i), replay_.next_obs(i), replay_.action(i), replay_.reward(i), replay_.done(i));
  }
  return UpdateFromWorkspace(b);
}

std::vector<MetricRecord> Td3Agent::Update(const ReplayBatch& batch) {
  const int b = static_cast<int>(batch.obs.size(0));
  const int d = obs_dim();
  TORCH_CHECK(b > 0 && batch.obs.size(1) == d && batch.next_obs.size(1) == d, "Td3Agent::Update: bad batch shape");
  Workspace& w = *ws_;
  w.Resize(b, d);
  const torch::Tensor obs = batch.obs.to(torch::kFloat32).contiguous();
  const torch::Tensor next = batch.next_obs.to(torch::kFloat32).contiguous();
  const torch::Tensor act = batch.action.to(torch::kFloat32).contiguous();
  const torch::Tensor rew = batch.reward.to(torch::kFloat32).contiguous();
  const torch::Tensor dn = batch.done.to(torch::kFloat32).contiguous();
  const float *op = obs.data_ptr<float>(), *np = next.data_ptr<float>(), *ap = act.data_ptr<float>();
  const float *rp = rew.data_ptr<float>(), *dp = dn.data_ptr<float>();
  const Workspace::RowWriter rows(w, normalizer_);
  for (int k = 0; k < b; ++k) rows.Set(k, op + k * d, np + k * d, ap[k], rp[k], dp[k]);
  return UpdateFromWorkspace(b);
}

std::vector<MetricRecord> Td3Agent::UpdateFromWorkspace(int b) {
  Workspace& w = *ws_;
  const int d = obs_dim();
  const auto amax = static_cast<float>(config_.action_max);
  const auto gamma = static_cast<float>(config_.gamma);
  c10::InferenceMode guard;

  // Target: y = r + γ (1 − done) min_k Q'_k(s', clip(π'(s') + clip(ε), ±a_max)).
  const torch::Tensor& a_next = actor_target_->ForwardTape(w.next_obs_n, w.target_actor_tape);
  const float* an = a_next.data_ptr<float>();
  float* ti = w.target_in.data_ptr<float>();
  const auto clip = static_cast<float>(config_.target_noise_clip);
  if (config_.target_noise > 0.0) {
    std::normal_distribution<double> noise(0.0, config_.target_noise);
    for (int k = 0; k < b; ++k) {
      const float eps = std::clamp(static_cast<float>(noise(target_noise_rng_)), -clip, clip);
      ti[k * (d + 1) + d] = std::clamp(an[k] + eps, -amax, amax);
    }
  } else {
    for (int k = 0; k < b; ++k) ti[k * (d + 1) + d] = std::clamp(an[k], -amax, amax);
  }
  // Q'_k(s', a') and Q_k(s, a): critic k on lane k (two threads with update_threads = 2).
  critic_target_->BeginTape(w.target_in, w.target_critic_tape);
  critic_->BeginTape(w.critic_in, w.critic_tape);
  auto forward = [&](int k) {
    critic_target_->ForwardOne(k, w.target_critic_tape);
    critic_->ForwardOne(k, w.critic_tape);
  };
  SideThread::RunLanes(side_.get(), forward);
  const float* tqp = w.target_critic_tape.q.data_ptr<float>();
  double target_sum = 0.0;
  for (int k = 0; k < b; ++k) {
    w.target[k] = w.reward[k] + gamma * (1.0f - w.done[k]) * std::min(tqp[k], tqp[b + k]);
    target_sum += w.target[k];
  }

  // Critic step on L_Q = Σ_k mean_i (Q_k − y)², dL/dQ_k,i = 2 (Q_k,i − y_i) / B; critic k's
  // backward pass and its slice of the Adam step on lane k.
  const float* qp = w.critic_tape.q.data_ptr<float>();
  float* gq = w.grad_q.data_ptr<float>();
  double loss = 0.0, q_sum = 0.0;
  for (int j = 0; j < 2 * b; ++j) {
    const float diff = qp[j] - w.target[j % b];
    loss += static_cast<double>(diff) * diff;
    q_sum += qp[j];
    gq[j] = 2.0f * diff / static_cast<float>(b);
  }
  // Each layer's Adam step (and, on a policy step, its soft target update) runs as soon as the
  // backward pass is done with that layer, while its weights and gradients are in cache; the
  // values are those of stepping after the whole pass (both are elementwise).
  const FlatAdam::StepConstants critic_step = critic_adam_.BeginStep();
  const bool policy_update = NextUpdateIsPolicyUpdate();
  ++update_count_;
  const double tau = config_.target_rate;
  auto backward = [&](int k) {
    critic_->BackwardOne(k, w.critic_tape, w.grad_q, critic_flat_->grads(), [&](std::size_t layer) {
      for (const std::size_t p : {2 * layer, 2 * layer + 1}) {
        const auto [begin, end] = critic_ranges_[k][p];
        if (policy_update) {
          critic_adam_.ApplyAndSoftUpdate(critic_step, critic_flat_->flat(), critic_flat_->grad_flat(),
                                          critic_target_flat_->flat(), tau, begin, end);
        } else {
          critic_adam_.Apply(critic_step, critic_flat_->flat(), critic_flat_->grad_flat(), begin, end);
        }
      }
    });
  };
  SideThread::RunLanes(side_.get(), backward);

  std::vector<MetricRecord> metrics{{"critic_loss", loss / b}, {"q_mean", q_sum / (2.0 * b)},
                                    {"target_mean", target_sum / b}};
  if (!policy_update) return metrics;

  // Delayed policy step on L_π = −mean_i Q1(s_i, π(s_i)) with the just-updated critic (whose
  // targets the critic's backward pass above has already moved by τ).
  double q1_sum = 0.0;
  const torch::Tensor& a = actor_->ForwardTape(w.obs_n, w.actor_tape);
  const float* ap = a.data_ptr<float>();
  float* pi = w.pi_in.data_ptr<float>();
  for (int k = 0; k < b; ++k) pi[k * (d + 1) + d] = ap[k];
  const torch::Tensor& q1 = critic_->ForwardQ1Tape(w.pi_in, w.q1_tape);
  const float* q1p = q1.data_ptr<float>();
  for (int k = 0; k < b; ++k) q1_sum += q1p[k];
  const torch::Tensor& grad_a = critic_->BackwardQ1ToAction(w.q1_tape, w.grad_q1);
  const FlatAdam::StepConstants actor_step = actor_adam_.BeginStep();
  actor_->BackwardTape(w.actor_tape, grad_a, actor_flat_->grads(), [&](std::size_t layer) {
    for (const std::size_t p : {2 * layer, 2 * layer + 1}) {
      const auto [begin, end] = actor_flat_->range(p);
      actor_adam_.ApplyAndSoftUpdate(actor_step, actor_flat_->flat(), actor_flat_->grad_flat(),
                                     actor_target_flat_->flat(), tau, begin, end);
    }
  });
  metrics.push_back({"actor_loss", -q1_sum / b});
  return metrics;
}

void Td3Agent::Save(std::ostream& os) const {
  namespace io = binary_io;
  io::WriteTag(os, "ecodrive_td3_agent");
  io::Write<std::uint64_t>(os, kFormatVersion);
  io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(obs_dim()));
  io::Write<std::uint64_t>(os, config_.hidden.size());
  for (int h : config_.hidden) io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(h));
  io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(update_count_));
  tensor_io::WriteTensor(os, actor_flat_->flat());
  tensor_io::WriteTensor(os, critic_flat_->flat());
  tensor_io::WriteTensor(os, actor_target_flat_->flat());
  tensor_io::WriteTensor(os, critic_target_flat_->flat());
  actor_adam_.Save(os);
  critic_adam_.Save(os);
  io::WriteEngine(os, exploration_rng_);
  io::WriteEngine(os, target_noise_rng_);
  io::WriteEngine(os, replay_rng_);
  replay_.Save(os);
  io::WriteTag(os, "end_td3_agent");
}

void Td3Agent::Load(std::istream& is) {
  namespace io = binary_io;
  io::ExpectTag(is, "ecodrive_td3_agent");
  if (io::Read<std::uint64_t>(is, "format version") != kFormatVersion) {
    throw CheckpointError("agent checkpoint: unknown version");
  }
  if (io::Read<std::uint64_t>(is, "obs_dim") != static_cast<std::uint64_t>(obs_dim())) {
    throw CheckpointError("agent checkpoint: observation dimension differs from this agent's");
  }
  const std::uint64_t layers = io::Read<std::uint64_t>(is, "hidden layer count");
  if (layers != config_.hidden.size()) throw CheckpointError("agent checkpoint: hidden layers differ");
  for (int h : config_.hidden) {
    if (io::Read<std::uint64_t>(is, "hidden size") != static_cast<std::uint64_t>(h)) {
      throw CheckpointError("agent checkpoint: hidden sizes differ");
    }
  }
  const auto count = static_cast<int64_t>(io::Read<std::uint64_t>(is, "update count"));
  torch::Tensor af = actor_flat_->flat(), cf = critic_flat_->flat();
  torch::Tensor atf = actor_target_flat_->flat(), ctf = critic_target_flat_->flat();
  tensor_io::ReadTensorInto(is, af, "actor");
  tensor_io::ReadTensorInto(is, cf, "critic");
  tensor_io::ReadTensorInto(is, atf, "actor target");
  tensor_io::ReadTensorInto(is, ctf, "critic target");
  actor_adam_.Load(is);
  critic_adam_.Load(is);
  io::ReadEngine(is, &exploration_rng_, "exploration");
  io::ReadEngine(is, &target_noise_rng_, "target noise");
  io::ReadEngine(is, &replay_rng_, "replay sampling");
  replay_.Load(is);
  io::ExpectTag(is, "end_td3_agent");
  update_count_ = count;
}

std::vector<float> Td3Agent::ActorParameters() const {
  const torch::Tensor& flat = actor_flat_->flat();
  const float* p = flat.data_ptr<float>();
  return std::vector<float>(p, p + flat.numel());
}

bool Td3Agent::ParametersFinite() const {
  for (const auto* f : {actor_flat_.get(), actor_target_flat_.get(), critic_flat_.get(), critic_target_flat_.get()}) {
    if (!torch::isfinite(f->flat()).all().item<bool>()) return false;
  }
  return true;
}

}  // namespace ecodrive
