#include "lib/rl/actor.h"

#include <cmath>
#include <string>

#include "lib/rl/init.h"

namespace ecodrive {

ActorImpl::ActorImpl(int obs_dim, std::vector<int> hidden, double action_max)
    : obs_dim_(obs_dim), hidden_(std::move(hidden)), action_max_(action_max) {
  TORCH_CHECK(obs_dim_ > 0 && !hidden_.empty(), "Actor: obs_dim > 0 and at least one hidden layer");
  int in = obs_dim_;
  for (std::size_t l = 0; l <= hidden_.size(); ++l) {
    const bool last = l == hidden_.size();
    const int out = last ? 1 : hidden_[l];
    layers_.push_back(register_module(last ? std::string("out") : "fc" + std::to_string(l),
                                      torch::nn::Linear(in, out)));
    in = out;
  }
}

ActorOutput ActorImpl::forward(const torch::Tensor& obs_normalized) {
  torch::Tensor x = obs_normalized;
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l) x = torch::relu(layers_[l]->forward(x));
  return {torch::tanh(layers_.back()->forward(x)) * action_max_};
}

void ActorImpl::ResetParameters(std::mt19937_64& rng) {
  for (auto& layer : layers_) {
    const int64_t fan_in = layer->weight.size(1);
    FillUniform(layer->weight, 1.0 / std::sqrt(static_cast<double>(fan_in)), rng);
    FillUniform(layer->bias, 1.0 / std::sqrt(static_cast<double>(fan_in)), rng);
  }
}

const torch::Tensor& ActorImpl::ForwardTape(const torch::Tensor& x, ActorTape& tape) const {
  const int64_t batch = x.size(0);
  const std::size_t n_hidden = hidden_.size();
  if (tape.hidden.size() != n_hidden || !tape.action.defined() || tape.action.size(0) != batch) {
    const auto opts = x.options();
    tape.hidden.clear();
    for (int h : hidden_) tape.hidden.push_back(torch::empty({batch, h}, opts));
    tape.pre_tanh = torch::empty({batch, 1}, opts);
    tape.tanh = torch::empty({batch, 1}, opts);
    tape.action = torch::empty({batch, 1}, opts);
    tape.grad_scaled = torch::empty({batch, 1}, opts);
    tape.grad_out = torch::empty({batch, 1}, opts);
    tape.grad_hidden.clear();
    tape.grad_tmp.clear();
    for (int h : hidden_) {
      tape.grad_hidden.push_back(torch::empty({batch, h}, opts));
      tape.grad_tmp.push_back(torch::empty({batch, h}, opts));
    }
  }
  tape.input = x;
  const torch::Tensor* cur = &x;
  for (std::size_t l = 0; l < n_hidden; ++l) {
    at::addmm_out(tape.hidden[l], layers_[l]->bias, *cur, layers_[l]->weight.t());
    tape.hidden[l].relu_();
    cur = &tape.hidden[l];
  }
  at::addmm_out(tape.pre_tanh, layers_.back()->bias, *cur, layers_.back()->weight.t());
  at::tanh_out(tape.tanh, tape.pre_tanh);
  at::mul_out(tape.action, tape.tanh, action_max_);
  return tape.action;
}

void ActorImpl::BackwardTape(ActorTape& tape, const torch::Tensor& grad_action,
                             std::vector<torch::Tensor>& grads) const {
  // da/dz = action_max (1 − tanh²).
  at::mul_out(tape.grad_scaled, grad_action, action_max_);
  at::tanh_backward_out(tape.grad_out, tape.grad_scaled, tape.tanh);
  const torch::Tensor* delta = &tape.grad_out;
  for (std::size_t l = layers_.size(); l-- > 0;) {
    const torch::Tensor& input = l == 0 ? tape.input : tape.hidden[l - 1];
    at::mm_out(grads[2 * l], delta->t(), input);  // dW = δᵀ x, [out, in]
    at::sum_out(grads[2 * l + 1], *delta, 0);      // db = Σ_batch δ
    if (l > 0) {
      at::mm_out(tape.grad_tmp[l - 1], *delta, layers_[l]->weight);  // [B, in]
      at::threshold_backward_out(tape.grad_hidden[l - 1], tape.grad_tmp[l - 1], tape.hidden[l - 1], 0);
      delta = &tape.grad_hidden[l - 1];
    }
  }
}

}  // namespace ecodrive
