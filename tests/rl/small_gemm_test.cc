// gemm::Multiply against a double-precision triple loop, over the shapes of the TD3 update and
// the kernels' tails (rows not a multiple of 6 or 12, columns not a multiple of 8, 16 or 32),
// with transposed and strided operands, for every kernel this CPU runs; the stated
// independence of the blocking; and the AVX2 and AVX-512 kernels' bitwise agreement.
#include "lib/rl/small_gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <tuple>
#include <vector>

namespace ecodrive::gemm {
namespace {

/// The kernels this CPU can run.
std::vector<Kernel> Kernels() {
  std::vector<Kernel> kernels{Kernel::kPortable};
  if (BestKernel() != Kernel::kPortable) kernels.push_back(Kernel::kAvx2);
  if (BestKernel() == Kernel::kAvx512) kernels.push_back(Kernel::kAvx512);
  return kernels;
}

std::vector<float> Random(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

class SmallGemmTest : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(SmallGemmTest, MatchesADoublePrecisionReferenceForEveryOperandLayout) {
  const auto [m, n, k] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(m * 1000003 + n * 1009 + k));
  const std::vector<float> a = Random(static_cast<std::size_t>(m) * k, rng);
  const long ldb = n + 3;  // B's rows padded: the leading dimension is honoured
  const std::vector<float> b = Random(static_cast<std::size_t>(k) * ldb, rng);
  for (const Kernel kernel : Kernels()) {
    for (const bool a_transposed : {false, true}) {
      // A(i, p) stored row-major [m, k], or as Aᵀ row-major [k, m].
      const Strided av = a_transposed ? Strided{a.data(), 1, m} : Strided{a.data(), k, 1};
      for (const bool c_transposed : {false, true}) {
        std::vector<float> c(static_cast<std::size_t>(m) * n, std::nanf(""));
        const StridedOut cv = c_transposed ? StridedOut{c.data(), 1, m} : StridedOut{c.data(), n, 1};
        MultiplyWith(kernel, m, n, k, av, b.data(), ldb, cv);
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < n; ++j) {
            double ref = 0.0, scale = 0.0;
            for (int p = 0; p < k; ++p) {
              const double t = static_cast<double>(av.data[i * av.row_stride + p * av.col_stride]) * b[p * ldb + j];
              ref += t;
              scale += std::abs(t);
            }
            const float got = cv.data[i * cv.row_stride + j * cv.col_stride];
            ASSERT_NEAR(got, ref, 1e-6 * (scale + 1.0) * k)
                << "C(" << i << ", " << j << ") of " << m << "x" << n << "x" << k << " a_T " << a_transposed << " c_T "
                << c_transposed << " kernel " << static_cast<int>(kernel);
          }
        }
      }
    }
  }
}

TEST_P(SmallGemmTest, EachRowIsComputedAsIfAlone) {
  // The order of operations is per element, so a row of a full product equals the product of
  // that row alone, bitwise (rows fall into different register blocks and tails).
  const auto [m, n, k] = GetParam();
  std::mt19937 rng(7u);
  const std::vector<float> a = Random(static_cast<std::size_t>(m) * k, rng);
  const std::vector<float> b = Random(static_cast<std::size_t>(k) * n, rng);
  std::vector<float> full(static_cast<std::size_t>(m) * n), row(n);
  for (const Kernel kernel : Kernels()) {
    MultiplyWith(kernel, m, n, k, {a.data(), k, 1}, b.data(), n, {full.data(), n, 1});
    for (int i = 0; i < m; ++i) {
      MultiplyWith(kernel, 1, n, k, {a.data() + static_cast<std::size_t>(i) * k, k, 1}, b.data(), n,
                   {row.data(), n, 1});
      for (int j = 0; j < n; ++j) ASSERT_EQ(row[j], full[static_cast<std::size_t>(i) * n + j]) << i << ", " << j;
    }
  }
}

TEST_P(SmallGemmTest, Avx2AndAvx512KernelsAgreeBitwise) {
  if (BestKernel() != Kernel::kAvx512) GTEST_SKIP() << "this CPU has no AVX-512";
  const auto [m, n, k] = GetParam();
  std::mt19937 rng(11u);
  const std::vector<float> a = Random(static_cast<std::size_t>(m) * k, rng);
  const std::vector<float> b = Random(static_cast<std::size_t>(k) * n, rng);
  std::vector<float> c2(static_cast<std::size_t>(m) * n), c512(c2.size());
  MultiplyWith(Kernel::kAvx2, m, n, k, {a.data(), 1, m}, b.data(), n, {c2.data(), n, 1});
  MultiplyWith(Kernel::kAvx512, m, n, k, {a.data(), 1, m}, b.data(), n, {c512.data(), n, 1});
  EXPECT_EQ(std::memcmp(c2.data(), c512.data(), c2.size() * sizeof(float)), 0);
}

TEST_P(SmallGemmTest, TheEpilogueEqualsAddingTheBiasAndClampingAfterwards) {
  // Bias per row and per column, with and without ReLU, on a result stored as is and
  // transposed: bitwise what a separate pass over the plain product gives, including a NaN bias
  // (it passes the ReLU) and a zero product with bias −0 (max keeps −0, as `v < 0 ? 0 : v`).
  const auto [m, n, k] = GetParam();
  std::mt19937 rng(13u);
  std::vector<float> a = Random(static_cast<std::size_t>(m) * k, rng);
  const std::vector<float> b = Random(static_cast<std::size_t>(k) * n, rng);
  for (int p = 0; p < k; ++p) a[p] = 0.0f;  // row 0 of A · B is exactly +0
  for (const Kernel kernel : Kernels()) {
    for (const bool per_row : {false, true}) {
      std::vector<float> bias = Random(static_cast<std::size_t>(per_row ? m : n), rng);
      bias[0] = -0.0f;
      bias.back() = std::nanf("");
      for (const bool relu : {false, true}) {
        for (const bool c_transposed : {false, true}) {
          std::vector<float> fused(static_cast<std::size_t>(m) * n), separate(fused.size());
          const auto view = [&](std::vector<float>& c) {
            return c_transposed ? StridedOut{c.data(), 1, m} : StridedOut{c.data(), n, 1};
          };
          MultiplyWith(kernel, m, n, k, {a.data(), k, 1}, b.data(), n, view(fused), {bias.data(), per_row, relu});
          MultiplyWith(kernel, m, n, k, {a.data(), k, 1}, b.data(), n, view(separate));
          const StridedOut s = view(separate);
          for (int i = 0; i < m; ++i) {
            for (int j = 0; j < n; ++j) {
              float& v = s.data[i * s.row_stride + j * s.col_stride];
              v += per_row ? bias[i] : bias[j];
              if (relu) v = v < 0.0f ? 0.0f : v;
            }
          }
          EXPECT_EQ(std::memcmp(fused.data(), separate.data(), fused.size() * sizeof(float)), 0)
              << m << "x" << n << "x" << k << " per_row " << per_row << " relu " << relu << " c_T " << c_transposed
              << " kernel " << static_cast<int>(kernel);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(UpdateShapesAndTails, SmallGemmTest,
                         ::testing::Values(std::make_tuple(16, 256, 6), std::make_tuple(16, 128, 256),
                                           std::make_tuple(256, 16, 128), std::make_tuple(128, 1, 16),
                                           std::make_tuple(256, 128, 16), std::make_tuple(1, 16, 128),
                                           std::make_tuple(7, 29, 5), std::make_tuple(13, 8, 1),
                                           std::make_tuple(5, 41, 33), std::make_tuple(25, 47, 9),
                                           std::make_tuple(12, 32, 3), std::make_tuple(256, 16, 5),
                                           std::make_tuple(21, 24, 7)));

}  // namespace
}  // namespace ecodrive::gemm
