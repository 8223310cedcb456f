// Pooling of error maps: mean, weighted quantiles and histogram on hand-made value lists.
#include "conformance/metrics/statistics.h"

#include <gtest/gtest.h>

namespace mpshade::metrics {
namespace {

Plane plane_of(std::vector<double> values) {
  Plane plane(static_cast<int>(values.size()), 1);
  plane.values = std::move(values);
  return plane;
}

TEST(Statistics, WeightedQuantilesWeighEachValueByItself) {
  // Values 0, 0.1, 0.2, 0.3, 0.4 (shuffled): total 1.0, running sums 0, 0.1, 0.3, 0.6, 1.0.
  // Weighted median: first running sum > 0.5 is 0.6, at value 0.3; q1 (> 0.25): 0.3 at 0.2; q3 (> 0.75): 0.4.
  const ErrorStatistics statistics = summarize(plane_of({0.3f, 0.0f, 0.4f, 0.1f, 0.2f}));
  EXPECT_NEAR(statistics.mean, 0.2, 1e-7);
  EXPECT_FLOAT_EQ(statistics.weighted_median, 0.3f);
  EXPECT_FLOAT_EQ(statistics.q1, 0.2f);
  EXPECT_FLOAT_EQ(statistics.q3, 0.4f);
  EXPECT_EQ(statistics.min, 0.0);
  EXPECT_FLOAT_EQ(statistics.max, 0.4f);
}

TEST(Statistics, WeightedMedianDiffersFromTheMedian) {
  // Nine pixels at 0.01 and one at 0.9: the median is 0.01 but the error mass (0.9 of 0.99) is at 0.9.
  std::vector<double> values(9, 0.01f);
  values.push_back(0.9f);
  EXPECT_FLOAT_EQ(summarize(plane_of(values)).weighted_median, 0.9f);
}

TEST(Statistics, HistogramHasHundredBinsOfTheUnitInterval) {
  const ErrorStatistics statistics = summarize(plane_of({0.0f, 0.005f, 0.015f, 0.5f, 0.999f, 1.0f}));
  EXPECT_EQ(statistics.histogram[0], 2u);   // 0 and 0.005
  EXPECT_EQ(statistics.histogram[1], 1u);   // 0.015
  EXPECT_EQ(statistics.histogram[50], 1u);  // 0.5
  EXPECT_EQ(statistics.histogram[99], 2u);  // 0.999 and 1.0 (the last bin is closed)
  std::size_t total = 0;
  for (std::size_t count : statistics.histogram) total += count;
  EXPECT_EQ(total, 6u);
}

TEST(Statistics, AllZeroGivesZeroEverywhere) {
  const ErrorStatistics statistics = summarize(plane_of(std::vector<double>(16, 0.0f)));
  EXPECT_EQ(statistics.mean, 0.0);
  EXPECT_EQ(statistics.weighted_median, 0.0);
  EXPECT_EQ(statistics.q1, 0.0);
  EXPECT_EQ(statistics.q3, 0.0);
  EXPECT_EQ(statistics.max, 0.0);
  EXPECT_EQ(statistics.histogram[0], 16u);
}

}  // namespace
}  // namespace mpshade::metrics
