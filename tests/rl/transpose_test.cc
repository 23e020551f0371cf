// Transpose against element-by-element indexing, over the update's shapes and every edge case
// of the 8 × 8 blocking (rows or columns below, at and between multiples of 8).
#include "lib/rl/transpose.h"

#include <gtest/gtest.h>

#include <tuple>
#include <vector>

namespace ecodrive {
namespace {

class TransposeTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(TransposeTest, EveryElementLandsAtItsMirroredIndex) {
  const auto [rows, cols] = GetParam();
  std::vector<float> src(static_cast<std::size_t>(rows) * cols);
  for (std::size_t e = 0; e < src.size(); ++e) src[e] = static_cast<float>(e) + 0.5f;  // all distinct
  std::vector<float> dst(src.size() + 1, -1.0f);  // one sentinel past the end
  Transpose(src.data(), rows, cols, dst.data());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      ASSERT_EQ(dst[static_cast<std::size_t>(j) * rows + i], src[static_cast<std::size_t>(i) * cols + j])
          << "(" << i << ", " << j << ") of " << rows << "x" << cols;
    }
  }
  EXPECT_EQ(dst.back(), -1.0f) << "wrote past [cols, rows]";
}

INSTANTIATE_TEST_SUITE_P(UpdateShapesAndEdges, TransposeTest,
                         ::testing::Values(std::make_tuple(16, 256), std::make_tuple(16, 128), std::make_tuple(16, 5),
                                           std::make_tuple(16, 1), std::make_tuple(1, 16), std::make_tuple(8, 8),
                                           std::make_tuple(7, 9), std::make_tuple(13, 21), std::make_tuple(24, 40),
                                           std::make_tuple(3, 3)));

}  // namespace
}  // namespace ecodrive
