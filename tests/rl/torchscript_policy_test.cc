// TorchScript export: round trip in C++ (same actions as the C++ actor to 1e-6, metadata),
// and loading in Python when /usr/bin/python3 has torch.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "lib/rl/td3_agent.h"
#include "lib/rl/torchscript_policy.h"

namespace ecodrive {
namespace {

/// An agent with non-initial weights (a few updates on random data).
void Train(Td3Agent& agent, int d) {
  std::mt19937_64 rng(3);
  std::normal_distribution<float> g;
  std::vector<float> s(d), s2(d);
  for (int t = 0; t < 64; ++t) {
    for (int k = 0; k < d; ++k) {
      s[k] = 10.0f + 5.0f * g(rng);
      s2[k] = 10.0f + 5.0f * g(rng);
    }
    agent.Observe(s.data(), g(rng), g(rng), s2.data(), false);
  }
  for (int k = 0; k < 20; ++k) agent.Update();
}

/// Physical states around the SPEC §7 operating point, including saturating ones.
torch::Tensor States(int b, int d) {
  torch::manual_seed(9);
  const torch::Tensor base = torch::tensor({20.0f, 20.0f, 1.6f, 8.5f, 8.0f});
  const torch::Tensor idx = d == 5 ? torch::arange(5) : torch::tensor({0, 2, 3});
  torch::Tensor s = base.index_select(0, idx) + 8.0f * torch::randn({b, d});
  s[0] = base.index_select(0, idx) * 1000.0f;  // far outside the normal range: tanh saturates
  return s;
}

std::string TempPath(const std::string& name) { return std::string(ECODRIVE_BINARY_DIR) + "/" + name; }

class ExportTest : public ::testing::TestWithParam<int> {};

TEST_P(ExportTest, RoundTripMatchesActorAndCarriesMetadata) {
  const int d = GetParam();
  Td3Config c;
  Td3Agent agent(c, d, 5);
  Train(agent, d);
  const std::string path = TempPath("rl_test_policy_" + std::to_string(d) + ".pt");
  ExportPolicy(agent, MakePolicyMetadata(d, "rmpc_rl", "abc123"), path);
  TorchScriptPolicy policy(path);
  const torch::Tensor s = States(33, d);
  const torch::Tensor expected = agent.Act(s);
  const torch::Tensor got = policy.Act(s);
  ASSERT_EQ(got.sizes(), (std::vector<int64_t>{33, 1}));
  EXPECT_LT((got - expected).abs().max().item<double>(), 1e-6);
  // Against the module's own autograd forward on independently normalised inputs.
  const torch::Tensor sn = (s - agent.normalizer().OffsetTensor()) / agent.normalizer().ScaleTensor();
  Actor actor = agent.actor();
  EXPECT_LT((got - actor->forward(sn).action).abs().max().item<double>(), 1e-6);
  EXPECT_NEAR(got[0][0].abs().item<double>(), 3.0, 1e-3);  // saturated row
  std::vector<float> out(33);
  const torch::Tensor sc = s.contiguous();
  policy.Act(sc.data_ptr<float>(), 33, out.data());
  for (int i = 0; i < 33; ++i) EXPECT_EQ(out[i], got[i][0].item<float>());
  // Float64 input is accepted too.
  EXPECT_LT((policy.Act(s.to(torch::kFloat64)) - got).abs().max().item<double>(), 1e-6);

  EXPECT_EQ(policy.obs_dim(), d);
  EXPECT_EQ(policy.action_max(), 3.0);
  EXPECT_EQ(policy.metadata().algorithm, "rmpc_rl");
  EXPECT_EQ(policy.metadata().config_hash, "abc123");
  EXPECT_EQ(policy.metadata().state_names.size(), static_cast<std::size_t>(d));
  EXPECT_EQ(policy.metadata().state_names[0], "s_pc");
  EXPECT_EQ(policy.metadata().state_units[d - 1], "m/s");
  EXPECT_NE(policy.metadata_json().find("\"config_hash\": \"abc123\""), std::string::npos);
  EXPECT_NE(policy.metadata_json().find("\"action_min\": -3"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(ObsDims, ExportTest, ::testing::Values(5, 3));

TEST(ExportTest, MissingFileThrows) {
  EXPECT_THROW(TorchScriptPolicy("/nonexistent/policy.pt"), std::runtime_error);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ExportTest, FlippedWeightBitIsRefusedAtLoad) {
  Td3Config c;
  Td3Agent agent(c, 5, 7);
  Train(agent, 5);
  const std::string path = TempPath("rl_test_policy_flip.pt");
  ExportPolicy(agent, MakePolicyMetadata(5, "rmpc_rl", "h"), path);
  TorchScriptPolicy intact(path);  // loads: the stored checksum matches
  // The zip stores tensors uncompressed: find the first layer's weights in the file's bytes.
  const torch::Tensor w = agent.actor()->layers()[0]->weight.detach().contiguous();
  const std::string weights(static_cast<const char*>(w.data_ptr()), w.nbytes());
  std::string bytes = ReadAll(path);
  const std::size_t at = bytes.find(weights);
  ASSERT_NE(at, std::string::npos);
  bytes[at + weights.size() / 2] ^= 0x10;  // one bit of one weight (a mantissa bit)
  const std::string damaged = TempPath("rl_test_policy_flip_damaged.pt");
  std::ofstream(damaged, std::ios::binary) << bytes;
  try {
    TorchScriptPolicy policy(damaged);
    FAIL() << "a policy with a flipped weight bit loaded";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("is damaged"), std::string::npos) << m;
    EXPECT_NE(m.find(damaged), std::string::npos) << m;
  }
}

TEST(ExportTest, PythonLoadsPolicyWithSameActions) {
  if (std::system("/usr/bin/python3 -c 'import torch' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "torch is not importable by /usr/bin/python3 (Debian package python3-torch not installed)";
  }
  Td3Config c;
  Td3Agent agent(c, 5, 6);
  Train(agent, 5);
  const std::string path = TempPath("rl_test_policy_py.pt");
  ExportPolicy(agent, MakePolicyMetadata(5, "rl", "h"), path);
  const torch::Tensor s = States(4, 5);
  const torch::Tensor expected = agent.Act(s);
  std::ostringstream py;
  py << "import torch\nm = torch.jit.load('" << path << "')\ns = torch.tensor([";
  for (int i = 0; i < 4; ++i) {
    py << "[";
    for (int k = 0; k < 5; ++k) py << s[i][k].item<float>() << (k < 4 ? "," : "");
    py << "],";
  }
  py << "], dtype=torch.float32)\nprint(m.algorithm, ' '.join('%.9g' % v for v in m(s).flatten().tolist()))\n";
  const std::string script = TempPath("rl_test_policy_py.py");
  std::ofstream(script) << py.str();
  FILE* pipe = popen(("/usr/bin/python3 " + script).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[4096] = {0};
  const std::size_t n = fread(buf, 1, sizeof buf - 1, pipe);
  ASSERT_EQ(pclose(pipe), 0) << std::string(buf, n);
  std::istringstream out(std::string(buf, n));
  std::string algo;
  out >> algo;
  EXPECT_EQ(algo, "rl");
  for (int i = 0; i < 4; ++i) {
    double v = NAN;
    out >> v;
    EXPECT_NEAR(v, expected[i][0].item<double>(), 1e-6);
  }
}

}  // namespace
}  // namespace ecodrive
