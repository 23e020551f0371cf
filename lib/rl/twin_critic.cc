#include "lib/rl/twin_critic.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lib/rl/init.h"

namespace ecodrive {

TwinCriticImpl::TwinCriticImpl(int obs_dim, std::vector<int> hidden) : obs_dim_(obs_dim), hidden_(std::move(hidden)) {
  TORCH_CHECK(obs_dim_ > 0 && !hidden_.empty(), "TwinCritic: obs_dim > 0 and at least one hidden layer");
  int in = obs_dim_ + 1;
  for (std::size_t l = 0; l <= hidden_.size(); ++l) {
    const int out = l == hidden_.size() ? 1 : hidden_[l];
    weights_.push_back(register_parameter("w" + std::to_string(l), torch::zeros({2, in, out})));
    biases_.push_back(register_parameter("b" + std::to_string(l), torch::zeros({2, 1, out})));
    in = out;
  }
}

void TwinCriticImpl::ResetParameters(std::mt19937_64& rng) {
  torch::NoGradGuard no_grad;
  for (int k = 0; k < 2; ++k) {
    for (std::size_t l = 0; l < weights_.size(); ++l) {
      const double bound = 1.0 / std::sqrt(static_cast<double>(weights_[l].size(1)));
      // Drawn in Linear's [out, in] order, stored transposed as [in, out].
      torch::Tensor w = torch::empty({weights_[l].size(2), weights_[l].size(1)});
      FillUniform(w, bound, rng);
      weights_[l][k].copy_(w.t());
      torch::Tensor b = torch::empty({weights_[l].size(2)});
      FillUniform(b, bound, rng);
      biases_[l][k][0].copy_(b);
    }
  }
}

torch::Tensor TwinCriticImpl::ForwardStacked(const torch::Tensor& input) {
  torch::Tensor x = input.unsqueeze(0).expand({2, input.size(0), input.size(1)});
  for (std::size_t l = 0; l + 1 < weights_.size(); ++l) x = torch::relu(torch::baddbmm(biases_[l], x, weights_[l]));
  return torch::baddbmm(biases_.back(), x, weights_.back());
}

TwinCriticOutput TwinCriticImpl::forward(const torch::Tensor& obs_normalized, const torch::Tensor& action) {
  const torch::Tensor q = ForwardStacked(torch::cat({obs_normalized, action}, 1));
  return {q[0], q[1]};
}

dense::LayerParams TwinCriticImpl::Layer(std::size_t l, int k) const {
  const auto in = static_cast<int>(weights_[l].size(1)), out = static_cast<int>(weights_[l].size(2));
  return {weights_[l].data_ptr<float>() + static_cast<int64_t>(k) * in * out,
          biases_[l].data_ptr<float>() + static_cast<int64_t>(k) * out, in, out, dense::WeightLayout::kInOut};
}

namespace {

void CheckInput(const torch::Tensor& input, int obs_dim) {
  TORCH_CHECK(input.dim() == 2 && input.size(1) == obs_dim + 1 && input.is_contiguous() &&
                  input.scalar_type() == torch::kFloat32,
              "TwinCritic: contiguous float32 [B, ", obs_dim + 1, "] input expected");
}

/// Per-critic slice k of a stacked [2, B, n] buffer.
float* Slice(const torch::Tensor& t, int k) { return t.data_ptr<float>() + k * t.size(1) * t.size(2); }

}  // namespace

void TwinCriticImpl::BeginTape(const torch::Tensor& input, TwinCriticTape& tape) const {
  CheckInput(input, obs_dim_);
  const int64_t batch = input.size(0);
  if (tape.hidden.size() != hidden_.size() || !tape.q.defined() || tape.q.size(1) != batch) {
    tape.hidden.clear();
    tape.grad_hidden.clear();
    for (int h : hidden_) {
      tape.hidden.push_back(torch::empty({2, batch, h}, input.options()));
      tape.grad_hidden.push_back(torch::empty({2, batch, h}, input.options()));
    }
    tape.q = torch::empty({2, batch, 1}, input.options());
  }
  tape.input = input;
}

void TwinCriticImpl::ForwardOne(int k, TwinCriticTape& tape) const {
  const int b = static_cast<int>(tape.q.size(1));
  const float* cur = tape.input.data_ptr<float>();
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    float* h = Slice(tape.hidden[l], k);
    dense::Forward(Layer(l, k), cur, b, /*relu=*/true, h);
    cur = h;
  }
  dense::Forward(Layer(hidden_.size(), k), cur, b, /*relu=*/false, Slice(tape.q, k));
}

void TwinCriticImpl::BackwardOne(int k, TwinCriticTape& tape, const torch::Tensor& grad_q,
                                 std::vector<torch::Tensor>& grads, const dense::LayerDone& layer_done) const {
  const int b = static_cast<int>(tape.q.size(1));
  TORCH_CHECK(grad_q.is_contiguous() && grad_q.numel() == 2 * b && grads.size() == 2 * weights_.size(),
              "TwinCritic::BackwardTape: dL/dq [2, B, 1] and one gradient per parameter expected");
  for (const auto& g : grads) TORCH_CHECK(g.is_contiguous(), "TwinCritic::BackwardTape: contiguous gradients expected");
  const float* delta = grad_q.data_ptr<float>() + k * b;
  for (std::size_t l = weights_.size(); l-- > 0;) {
    const dense::LayerParams layer = Layer(l, k);
    const float* input = l == 0 ? tape.input.data_ptr<float>() : Slice(tape.hidden[l - 1], k);
    dense::ParameterGradients(layer, input, delta, b, grads[2 * l].data_ptr<float>() + k * layer.in * layer.out,
                              grads[2 * l + 1].data_ptr<float>() + k * layer.out);
    if (l > 0) {
      float* grad_in = Slice(tape.grad_hidden[l - 1], k);
      dense::InputGradient(layer, delta, b, Slice(tape.hidden[l - 1], k), grad_in);
      delta = grad_in;
    }
    if (layer_done) layer_done(l);
  }
}

const torch::Tensor& TwinCriticImpl::ForwardTape(const torch::Tensor& input, TwinCriticTape& tape) const {
  BeginTape(input, tape);
  ForwardOne(0, tape);
  ForwardOne(1, tape);
  return tape.q;
}

void TwinCriticImpl::BackwardTape(TwinCriticTape& tape, const torch::Tensor& grad_q,
                                  std::vector<torch::Tensor>& grads) const {
  BackwardOne(0, tape, grad_q, grads);
  BackwardOne(1, tape, grad_q, grads);
}

std::vector<std::pair<int64_t, int64_t>> TwinCriticImpl::ParameterRanges(int k) const {
  std::vector<std::pair<int64_t, int64_t>> ranges;
  int64_t offset = 0;
  for (const auto& p : parameters()) {  // [2, ...] each, critic-major
    const int64_t half = p.numel() / 2;
    ranges.emplace_back(offset + k * half, offset + (k + 1) * half);
    offset += p.numel();
  }
  return ranges;
}

const torch::Tensor& TwinCriticImpl::ForwardQ1Tape(const torch::Tensor& input, CriticInputGradTape& tape) const {
  CheckInput(input, obs_dim_);
  const int64_t batch = input.size(0);
  if (tape.hidden.size() != hidden_.size() || !tape.q1.defined() || tape.q1.size(0) != batch) {
    tape.hidden.clear();
    tape.grad_hidden.clear();
    for (int h : hidden_) {
      tape.hidden.push_back(torch::empty({batch, h}, input.options()));
      tape.grad_hidden.push_back(torch::empty({batch, h}, input.options()));
    }
    tape.q1 = torch::empty({batch, 1}, input.options());
    tape.grad_action = torch::empty({batch, 1}, input.options());
  }
  const int b = static_cast<int>(batch);
  const float* cur = input.data_ptr<float>();
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    float* h = tape.hidden[l].data_ptr<float>();
    dense::Forward(Layer(l, 0), cur, b, /*relu=*/true, h);
    cur = h;
  }
  dense::Forward(Layer(hidden_.size(), 0), cur, b, /*relu=*/false, tape.q1.data_ptr<float>());
  return tape.q1;
}

const torch::Tensor& TwinCriticImpl::BackwardQ1ToAction(CriticInputGradTape& tape, const torch::Tensor& grad_q1) const {
  const int b = static_cast<int>(tape.q1.size(0));
  TORCH_CHECK(grad_q1.is_contiguous() && grad_q1.numel() == b, "TwinCritic::BackwardQ1ToAction: [B, 1] expected");
  const float* delta = grad_q1.data_ptr<float>();
  for (std::size_t l = weights_.size(); l-- > 1;) {
    float* grad_in = tape.grad_hidden[l - 1].data_ptr<float>();
    dense::InputGradient(Layer(l, 0), delta, b, tape.hidden[l - 1].data_ptr<float>(), grad_in);
    delta = grad_in;
  }
  // dQ1/da_i = Σ_j δ_ij W0[obs_dim, j]: the action row of the first layer's [in, out] weights.
  const dense::LayerParams first = Layer(0, 0);
  const float* w_action = first.weight + static_cast<int64_t>(obs_dim_) * first.out;
  // Rows inside, so the B sums advance side by side instead of one long dependent chain each;
  // every sum still adds its terms in the order j = 0, 1, … (the same bits).
  float* ga = tape.grad_action.data_ptr<float>();
  std::fill(ga, ga + b, 0.0f);
  for (int j = 0; j < first.out; ++j) {
    for (int i = 0; i < b; ++i) ga[i] += delta[static_cast<int64_t>(i) * first.out + j] * w_action[j];
  }
  return tape.grad_action;
}

}  // namespace ecodrive
