#include "lib/rl/torchscript_policy.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <utility>
#include <stdexcept>

#include "lib/core/checksum.h"
#include "lib/rl/td3_agent.h"

namespace ecodrive {
namespace {

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string JsonList(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + JsonString(v[i]);
  return out + "]";
}

c10::List<std::string> ToList(const std::vector<std::string>& v) {
  c10::List<std::string> l;
  for (const auto& s : v) l.push_back(s);
  return l;
}

std::vector<std::string> FromList(const c10::IValue& v) {
  std::vector<std::string> out;
  for (const auto& s : v.toListRef()) out.push_back(s.toStringRef());
  return out;
}

}  // namespace

std::string PolicyWeightsChecksum(const torch::jit::Module& module) {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (const auto& p : module.named_parameters(/*recurse=*/true)) tensors.emplace_back(p.name, p.value);
  for (const auto& b : module.named_buffers(/*recurse=*/true)) tensors.emplace_back(b.name, b.value);
  std::sort(tensors.begin(), tensors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::uint64_t h = Fnv1a64("");
  for (const auto& [name, value] : tensors) {
    h = Fnv1a64(std::string_view(name.c_str(), name.size() + 1), h);  // with the NUL
    const torch::Tensor t = value.detach().contiguous();
    h = Fnv1a64(std::string_view(static_cast<const char*>(t.data_ptr()), t.nbytes()), h);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

PolicyMetadata MakePolicyMetadata(int obs_dim, const std::string& algorithm, const std::string& config_hash) {
  const std::vector<std::string> names = {"s_pc", "s_ch", "v_p_minus_v_c", "v_c", "v_h"};
  const std::vector<std::string> units = {"m", "m", "m/s", "m/s", "m/s"};
  PolicyMetadata m;
  for (int i : ObservationNormalizer::StateIndices(obs_dim)) {
    m.state_names.push_back(names[i]);
    m.state_units.push_back(units[i]);
  }
  m.algorithm = algorithm;
  m.config_hash = config_hash;
  return m;
}

torch::jit::Module BuildPolicyModule(const Actor& actor, const ObservationNormalizer& normalizer,
                                     const PolicyMetadata& metadata) {
  TORCH_CHECK(actor->obs_dim() == normalizer.obs_dim(), "BuildPolicyModule: actor and normaliser obs_dim differ");
  TORCH_CHECK(metadata.state_names.size() == static_cast<std::size_t>(actor->obs_dim()) &&
                  metadata.state_units.size() == metadata.state_names.size(),
              "BuildPolicyModule: one state name and unit per observation entry");
  torch::NoGradGuard no_grad;
  torch::jit::Module m("EcodrivePolicy");
  m.register_buffer("obs_offset", normalizer.OffsetTensor());
  m.register_buffer("obs_scale", normalizer.ScaleTensor());
  const auto& layers = actor->layers();
  for (std::size_t l = 0; l < layers.size(); ++l) {
    m.register_parameter("w" + std::to_string(l), layers[l]->weight.detach().clone(), false);
    m.register_parameter("b" + std::to_string(l), layers[l]->bias.detach().clone(), false);
  }
  m.register_attribute("obs_dim", c10::IntType::get(), static_cast<int64_t>(actor->obs_dim()));
  m.register_attribute("action_max", c10::FloatType::get(), actor->action_max());
  m.register_attribute("state_names", c10::ListType::ofStrings(), ToList(metadata.state_names));
  m.register_attribute("state_units", c10::ListType::ofStrings(), ToList(metadata.state_units));
  m.register_attribute("algorithm", c10::StringType::get(), metadata.algorithm);
  m.register_attribute("config_hash", c10::StringType::get(), metadata.config_hash);
  m.register_attribute("weights_checksum", c10::StringType::get(), PolicyWeightsChecksum(m));

  // Same op sequence as ActorImpl::forward (linear = addmm(b, x, wᵀ)), so the results agree.
  std::ostringstream src;
  src << "def forward(self, state: Tensor) -> Tensor:\n"
      << "    x = (state.float() - self.obs_offset) / self.obs_scale\n";
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
    src << "    x = torch.relu(torch.addmm(self.b" << l << ", x, self.w" << l << ".t()))\n";
  }
  const std::size_t last = layers.size() - 1;
  src << "    return torch.tanh(torch.addmm(self.b" << last << ", x, self.w" << last << ".t())) * self.action_max\n";
  m.define(src.str());
  m.eval();
  return m;
}

void ExportPolicy(const Actor& actor, const ObservationNormalizer& normalizer, const PolicyMetadata& metadata,
                  const std::string& path) {
  torch::jit::Module m = BuildPolicyModule(actor, normalizer, metadata);
  std::ostringstream json;
  json << "{\"format\": \"ecodrive_policy_v1\", \"obs_dim\": " << actor->obs_dim()
       << ", \"action_min\": " << -actor->action_max() << ", \"action_max\": " << actor->action_max()
       << ", \"action_unit\": \"m/s^2\", \"state_names\": " << JsonList(metadata.state_names)
       << ", \"state_units\": " << JsonList(metadata.state_units)
       << ", \"algorithm\": " << JsonString(metadata.algorithm)
       << ", \"config_hash\": " << JsonString(metadata.config_hash) << "}";
  torch::jit::ExtraFilesMap extra{{"metadata.json", json.str()}};
  try {
    m.save(path, extra);
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot write policy '" + path + "': " + e.what_without_backtrace());
  }
}

void ExportPolicy(const Td3Agent& agent, const PolicyMetadata& metadata, const std::string& path) {
  ExportPolicy(agent.actor(), agent.normalizer(), metadata, path);
}

TorchScriptPolicy::TorchScriptPolicy(const std::string& path) {
  torch::jit::ExtraFilesMap extra{{"metadata.json", ""}};
  try {
    module_ = torch::jit::load(path, c10::nullopt, extra);
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot load policy '" + path + "': " + e.what_without_backtrace());
  }
  for (const char* a : {"obs_dim", "action_max", "state_names", "state_units", "algorithm", "config_hash"}) {
    if (!module_.hasattr(a)) throw std::runtime_error("policy '" + path + "' lacks attribute '" + a + "'");
  }
  obs_dim_ = static_cast<int>(module_.attr("obs_dim").toInt());
  action_max_ = module_.attr("action_max").toDouble();
  metadata_.state_names = FromList(module_.attr("state_names"));
  metadata_.state_units = FromList(module_.attr("state_units"));
  metadata_.algorithm = module_.attr("algorithm").toStringRef();
  metadata_.config_hash = module_.attr("config_hash").toStringRef();
  metadata_json_ = extra["metadata.json"];
  // A diverged training run's NaN weights would act as NaN, which the certifier turns into
  // the pure RMPC: an evaluation would report "the policy" with no trace of it.
  for (const auto& p : module_.parameters()) {
    if (!torch::isfinite(p).all().item<bool>()) {
      throw std::runtime_error("policy '" + path + "' has non-finite weights (its training diverged); refusing to use it");
    }
  }
  // torch::jit::load does not notice a flipped bit in a weight: compare with the export's sum.
  if (module_.hasattr("weights_checksum")) {
    const std::string stored = module_.attr("weights_checksum").toStringRef();
    const std::string actual = PolicyWeightsChecksum(module_);
    if (stored != actual) {
      throw std::runtime_error("policy '" + path + "' is damaged: its weights give checksum " + actual +
                               ", the export recorded weights_checksum " + stored +
                               "; export it again (ecodrive export RUN_DIR)");
    }
  }
  module_.eval();
}

torch::Tensor TorchScriptPolicy::Act(const torch::Tensor& states) {
  TORCH_CHECK(states.dim() == 2 && states.size(1) == obs_dim_, "TorchScriptPolicy::Act: expected [B, ", obs_dim_,
              "] states");
  torch::NoGradGuard no_grad;
  return module_.forward({states}).toTensor();
}

void TorchScriptPolicy::Act(const float* states, int count, float* actions) {
  // from_blob does not copy; the input is only read.
  const torch::Tensor in = torch::from_blob(const_cast<float*>(states), {count, obs_dim_}, torch::kFloat32);
  const torch::Tensor out = Act(in).contiguous();
  std::copy(out.data_ptr<float>(), out.data_ptr<float>() + count, actions);
}

}  // namespace ecodrive
