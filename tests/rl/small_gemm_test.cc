// gemm::Multiply against a double-precision triple loop, over the shapes of the TD3 update and
// the kernel's tails (rows not a multiple of 6, columns not a multiple of 16 or 8), with
// transposed and strided operands; and the stated independence of the blocking.
#include "lib/rl/small_gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <vector>

namespace ecodrive::gemm {
namespace {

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
  for (const bool a_transposed : {false, true}) {
    // A(i, p) stored row-major [m, k], or as Aᵀ row-major [k, m].
    const Strided av = a_transposed ? Strided{a.data(), 1, m} : Strided{a.data(), k, 1};
    for (const bool c_transposed : {false, true}) {
      std::vector<float> c(static_cast<std::size_t>(m) * n, std::nanf(""));
      const StridedOut cv = c_transposed ? StridedOut{c.data(), 1, m} : StridedOut{c.data(), n, 1};
      Multiply(m, n, k, av, b.data(), ldb, cv);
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
              << c_transposed;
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
  Multiply(m, n, k, {a.data(), k, 1}, b.data(), n, {full.data(), n, 1});
  for (int i = 0; i < m; ++i) {
    Multiply(1, n, k, {a.data() + static_cast<std::size_t>(i) * k, k, 1}, b.data(), n, {row.data(), n, 1});
    for (int j = 0; j < n; ++j) ASSERT_EQ(row[j], full[static_cast<std::size_t>(i) * n + j]) << i << ", " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(UpdateShapesAndTails, SmallGemmTest,
                         ::testing::Values(std::make_tuple(16, 256, 6), std::make_tuple(16, 128, 256),
                                           std::make_tuple(256, 16, 128), std::make_tuple(128, 1, 16),
                                           std::make_tuple(256, 128, 16), std::make_tuple(1, 16, 128),
                                           std::make_tuple(7, 29, 5), std::make_tuple(13, 8, 1),
                                           std::make_tuple(5, 41, 33)));

}  // namespace
}  // namespace ecodrive::gemm
