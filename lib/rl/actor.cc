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

dense::LayerParams ActorImpl::Layer(std::size_t l) const {
  const torch::nn::Linear& layer = layers_[l];
  return {layer->weight.data_ptr<float>(), layer->bias.data_ptr<float>(), static_cast<int>(layer->weight.size(1)),
          static_cast<int>(layer->weight.size(0)), dense::WeightLayout::kOutIn};
}

const torch::Tensor& ActorImpl::ForwardTape(const torch::Tensor& x, ActorTape& tape) const {
  TORCH_CHECK(x.dim() == 2 && x.size(1) == obs_dim_ && x.is_contiguous() && x.scalar_type() == torch::kFloat32,
              "Actor::ForwardTape: contiguous float32 [B, ", obs_dim_, "] expected");
  const int64_t batch = x.size(0);
  const std::size_t n_hidden = hidden_.size();
  if (tape.hidden.size() != n_hidden || !tape.action.defined() || tape.action.size(0) != batch) {
    const auto opts = x.options();
    tape.hidden.clear();
    tape.grad_hidden.clear();
    for (int h : hidden_) {
      tape.hidden.push_back(torch::empty({batch, h}, opts));
      tape.grad_hidden.push_back(torch::empty({batch, h}, opts));
    }
    tape.tanh = torch::empty({batch, 1}, opts);
    tape.action = torch::empty({batch, 1}, opts);
    tape.grad_out = torch::empty({batch, 1}, opts);
  }
  tape.input = x;
  const int b = static_cast<int>(batch);
  const float* cur = x.data_ptr<float>();
  for (std::size_t l = 0; l < n_hidden; ++l) {
    float* h = tape.hidden[l].data_ptr<float>();
    dense::Forward(Layer(l), cur, b, /*relu=*/true, h);
    cur = h;
  }
  float* t = tape.tanh.data_ptr<float>();
  float* a = tape.action.data_ptr<float>();
  dense::Forward(Layer(n_hidden), cur, b, /*relu=*/false, t);
  const auto amax = static_cast<float>(action_max_);
  for (int i = 0; i < b; ++i) {
    t[i] = std::tanh(t[i]);
    a[i] = t[i] * amax;
  }
  return tape.action;
}

void ActorImpl::BackwardTape(ActorTape& tape, const torch::Tensor& grad_action, std::vector<torch::Tensor>& grads,
                             const dense::LayerDone& layer_done) const {
  const int b = static_cast<int>(tape.action.size(0));
  TORCH_CHECK(grad_action.is_contiguous() && grad_action.numel() == b && grads.size() == 2 * layers_.size(),
              "Actor::BackwardTape: dL/da [B, 1] and one gradient per parameter expected");
  for (const auto& g : grads) TORCH_CHECK(g.is_contiguous(), "Actor::BackwardTape: contiguous gradients expected");
  // dL/dz = dL/da · action_max (1 − tanh²) at the output layer's pre-activation z.
  const float* ga = grad_action.data_ptr<float>();
  const float* t = tape.tanh.data_ptr<float>();
  float* delta = tape.grad_out.data_ptr<float>();
  const auto amax = static_cast<float>(action_max_);
  for (int i = 0; i < b; ++i) delta[i] = ga[i] * amax * (1.0f - t[i] * t[i]);
  for (std::size_t l = layers_.size(); l-- > 0;) {
    const dense::LayerParams layer = Layer(l);
    const float* input = l == 0 ? tape.input.data_ptr<float>() : tape.hidden[l - 1].data_ptr<float>();
    dense::ParameterGradients(layer, input, delta, b, grads[2 * l].data_ptr<float>(),
                              grads[2 * l + 1].data_ptr<float>());
    if (l > 0) {
      float* grad_in = tape.grad_hidden[l - 1].data_ptr<float>();
      dense::InputGradient(layer, delta, b, tape.hidden[l - 1].data_ptr<float>(), grad_in);
      delta = grad_in;
    }
    if (layer_done) layer_done(l);
  }
}

}  // namespace ecodrive
