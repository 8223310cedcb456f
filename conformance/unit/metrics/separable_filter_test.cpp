// Separable filtering: clamp-to-edge borders, correlation orientation, and agreement with direct 2-D filtering.
#include "conformance/metrics/separable_filter.h"

#include <gtest/gtest.h>

namespace mpshade::metrics {
namespace {

TEST(SeparableFilter, ClampsAtTheBorders) {
  Plane row(3, 1);
  row.values = {1, 0, 0};
  const std::vector<double> blur = {0.25f, 0.5f, 0.25f}, identity = {1.0f};
  const Plane filtered = filter_separable(row, blur, identity);
  // x = 0 sees (1, 1, 0): 0.25 + 0.5; x = 1 sees (1, 0, 0): 0.25; x = 2 sees (0, 0, 0 clamped).
  EXPECT_FLOAT_EQ(filtered.at(0, 0), 0.75f);
  EXPECT_FLOAT_EQ(filtered.at(1, 0), 0.25f);
  EXPECT_FLOAT_EQ(filtered.at(2, 0), 0.0f);
}

TEST(SeparableFilter, IsCorrelationNotConvolution) {
  // kernel[i] multiplies input(x + i − r): (0, 0, 1) reads the right neighbour.
  Plane ramp(4, 2);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) ramp.at(x, y) = static_cast<float>(x + 10 * y);
  }
  const std::vector<double> right = {0, 0, 1}, identity = {1};
  const Plane horizontal = filter_separable(ramp, right, identity);
  EXPECT_FLOAT_EQ(horizontal.at(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(horizontal.at(3, 1), 13.0f);  // clamped
  const Plane vertical = filter_separable(ramp, identity, right);
  EXPECT_FLOAT_EQ(vertical.at(2, 0), 12.0f);
  EXPECT_FLOAT_EQ(vertical.at(2, 1), 12.0f);  // clamped
}

TEST(SeparableFilter, EqualsDirectTwoDimensionalCorrelation) {
  Plane input(7, 5);
  for (std::size_t i = 0; i < input.values.size(); ++i) input.values[i] = static_cast<float>((i * 37) % 11);
  const std::vector<double> horizontal = {0.1f, -0.3f, 0.5f, 0.2f, 0.4f}, vertical = {0.7f, 0.2f, -0.1f};
  const Plane filtered = filter_separable(input, horizontal, vertical);
  auto clamped = [&](int x, int y) { return input.at(std::clamp(x, 0, 6), std::clamp(y, 0, 4)); };
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      double expected = 0;
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 5; ++i) expected += vertical[j] * horizontal[i] * clamped(x + i - 2, y + j - 1);
      }
      EXPECT_NEAR(filtered.at(x, y), expected, 1e-5) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace mpshade::metrics
