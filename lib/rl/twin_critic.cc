#include "lib/rl/twin_critic.h"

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

const torch::Tensor& TwinCriticImpl::ForwardTape(const torch::Tensor& input, TwinCriticTape& tape) const {
  const int64_t batch = input.size(0);
  if (tape.hidden.size() != hidden_.size() || !tape.q.defined() || tape.q.size(1) != batch) {
    tape.hidden.clear();
    tape.grad_hidden.clear();
    tape.grad_tmp.clear();
    for (int h : hidden_) {
      tape.hidden.push_back(torch::empty({2, batch, h}, input.options()));
      tape.grad_hidden.push_back(torch::empty({2, batch, h}, input.options()));
      tape.grad_tmp.push_back(torch::empty({2, batch, h}, input.options()));
    }
    tape.q = torch::empty({2, batch, 1}, input.options());
  }
  tape.input = input.unsqueeze(0).expand({2, batch, input.size(1)});
  const torch::Tensor* cur = &tape.input;
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    at::baddbmm_out(tape.hidden[l], biases_[l], *cur, weights_[l]);
    tape.hidden[l].relu_();
    cur = &tape.hidden[l];
  }
  at::baddbmm_out(tape.q, biases_.back(), *cur, weights_.back());
  return tape.q;
}

void TwinCriticImpl::BackwardTape(TwinCriticTape& tape, const torch::Tensor& grad_q,
                                  std::vector<torch::Tensor>& grads) const {
  const torch::Tensor* delta = &grad_q;
  for (std::size_t l = weights_.size(); l-- > 0;) {
    const torch::Tensor& input = l == 0 ? tape.input : tape.hidden[l - 1];
    at::bmm_out(grads[2 * l], input.transpose(1, 2), *delta);  // dW = xᵀ δ, [2, in, out]
    at::sum_out(grads[2 * l + 1], *delta, {1}, /*keepdim=*/true);
    if (l > 0) {
      at::bmm_out(tape.grad_tmp[l - 1], *delta, weights_[l].transpose(1, 2));
      at::threshold_backward_out(tape.grad_hidden[l - 1], tape.grad_tmp[l - 1], tape.hidden[l - 1], 0);
      delta = &tape.grad_hidden[l - 1];
    }
  }
}

const torch::Tensor& TwinCriticImpl::ForwardQ1Tape(const torch::Tensor& input, CriticInputGradTape& tape) const {
  const int64_t batch = input.size(0);
  if (tape.hidden.size() != hidden_.size() || !tape.q1.defined() || tape.q1.size(0) != batch) {
    tape.hidden.clear();
    tape.grad_hidden.clear();
    tape.grad_tmp.clear();
    for (int h : hidden_) {
      tape.hidden.push_back(torch::empty({batch, h}, input.options()));
      tape.grad_hidden.push_back(torch::empty({batch, h}, input.options()));
      tape.grad_tmp.push_back(torch::empty({batch, h}, input.options()));
    }
    tape.q1 = torch::empty({batch, 1}, input.options());
    tape.grad_action = torch::empty({batch, 1}, input.options());
  }
  const torch::Tensor* cur = &input;
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    at::addmm_out(tape.hidden[l], biases_[l][0], *cur, weights_[l][0]);
    tape.hidden[l].relu_();
    cur = &tape.hidden[l];
  }
  at::addmm_out(tape.q1, biases_.back()[0], *cur, weights_.back()[0]);
  return tape.q1;
}

const torch::Tensor& TwinCriticImpl::BackwardQ1ToAction(CriticInputGradTape& tape, const torch::Tensor& grad_q1) const {
  const torch::Tensor* delta = &grad_q1;
  for (std::size_t l = weights_.size(); l-- > 1;) {
    at::mm_out(tape.grad_tmp[l - 1], *delta, weights_[l][0].t());
    at::threshold_backward_out(tape.grad_hidden[l - 1], tape.grad_tmp[l - 1], tape.hidden[l - 1], 0);
    delta = &tape.grad_hidden[l - 1];
  }
  // dQ1/da uses the action row (index obs_dim) of the first layer's [in, out] weights.
  at::mm_out(tape.grad_action, *delta, weights_[0][0].narrow(0, obs_dim_, 1).t());
  return tape.grad_action;
}

}  // namespace ecodrive
