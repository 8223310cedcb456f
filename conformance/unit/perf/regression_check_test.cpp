// The regression check's rules: metric directions, the verdict of a series from its repetitions, counts.
#include "perf/regression_check.h"

#include <gtest/gtest.h>

namespace mpshade::perf {
namespace {

// Nine repetitions of `centre` with a fixed ±1% spread (no two equal).
std::vector<double> repetitions(double centre) {
  const double spread[9] = {-0.010, 0.004, -0.006, 0.008, 0.000, -0.002, 0.010, -0.008, 0.006};
  std::vector<double> values;
  for (double s : spread) values.push_back(centre * (1.0 + s));
  return values;
}

TEST(RegressionCheck, MetricDirectionsFromNames) {
  EXPECT_EQ(metric_direction("real_time"), Direction::lower_is_better);
  EXPECT_EQ(metric_direction("cpu_time"), Direction::lower_is_better);
  EXPECT_EQ(metric_direction("marginal_us_per_pass"), Direction::lower_is_better);
  EXPECT_EQ(metric_direction("time_over_passes"), Direction::lower_is_better);
  EXPECT_EQ(metric_direction("passes"), Direction::lower_is_better);
  EXPECT_EQ(metric_direction("MPix_per_s"), Direction::higher_is_better);
  EXPECT_EQ(metric_direction("vs_bare"), Direction::higher_is_better);
  EXPECT_EQ(metric_direction("items_per_second"), Direction::higher_is_better);
  EXPECT_EQ(metric_direction("fps"), Direction::higher_is_better);
  EXPECT_EQ(metric_direction("node_evaluations"), Direction::unknown);
}

// A 20% slower time: the nine new values all exceed the nine old (±1% spread), so U = 0 and p = 2/48620
// (mann_whitney_test.cpp); the median moves by exactly +20%.
TEST(RegressionCheck, TwentyPercentSlowerTimeIsARegression) {
  SeriesComparison s = compare_series("b", "real_time", repetitions(10.0), repetitions(12.0), {});
  EXPECT_EQ(s.verdict, Verdict::regression);
  EXPECT_NEAR(s.change, 0.2, 1e-12);
  EXPECT_NEAR(s.p_value, 2.0 / 48620.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.old_median, 10.0);
}

TEST(RegressionCheck, DirectionDecidesRegressionOrImprovement) {
  EXPECT_EQ(compare_series("b", "real_time", repetitions(12.0), repetitions(10.0), {}).verdict, Verdict::improvement);
  EXPECT_EQ(compare_series("b", "MPix_per_s", repetitions(100.0), repetitions(80.0), {}).verdict, Verdict::regression);
  EXPECT_EQ(compare_series("b", "MPix_per_s", repetitions(80.0), repetitions(100.0), {}).verdict, Verdict::improvement);
  EXPECT_EQ(compare_series("b", "widgets", repetitions(80.0), repetitions(100.0), {}).verdict,
            Verdict::changed_without_direction);
}

// A 2% shift against a ±1% spread is significant (the samples barely overlap) but below the 5% minimum effect.
TEST(RegressionCheck, TwoPercentShiftIsBelowTheMinimumEffect) {
  SeriesComparison s = compare_series("b", "real_time", repetitions(10.0), repetitions(10.2), {});
  EXPECT_LT(s.p_value, 0.05);
  EXPECT_EQ(s.verdict, Verdict::unchanged);
  CheckSettings strict;
  strict.minimum_effect = 0.01;
  EXPECT_EQ(compare_series("b", "real_time", repetitions(10.0), repetitions(10.2), strict).verdict,
            Verdict::regression);
}

TEST(RegressionCheck, IdenticalDistributionsAreUnchanged) {
  SeriesComparison s = compare_series("b", "real_time", repetitions(10.0), repetitions(10.0), {});
  EXPECT_EQ(s.verdict, Verdict::unchanged);
  EXPECT_DOUBLE_EQ(s.p_value, 1.0);  // identical samples: U = n²/2 exactly, the middle of the distribution
}

TEST(RegressionCheck, FewerThanNineRepetitionsAreNotJudged) {
  std::vector<double> old_values = repetitions(10.0), new_values = repetitions(20.0);
  new_values.pop_back();
  EXPECT_EQ(compare_series("b", "real_time", old_values, new_values, {}).verdict, Verdict::too_few_repetitions);
}

TEST(RegressionCheck, CountsRegressWhenTheyRise) {
  EXPECT_EQ(compare_count("conform/(all)/fp16", "fail", 0, 1).verdict, Verdict::regression);
  EXPECT_EQ(compare_count("conform/(all)/fp16", "fail", 2, 1).verdict, Verdict::improvement);
  EXPECT_EQ(compare_count("conform/(all)/fp16", "fail", 1, 1).verdict, Verdict::unchanged);
}

TEST(RegressionCheck, PassCountRisesAreRegressions) {
  CheckReport report;
  compare_run_pass_counts({{"a/t", "gl12", "fp16", 7}, {"a/u", "gl12", "fp16", 3}},
                          {{"a/t", "gl12", "fp16", 8}, {"a/u", "gl12", "fp16", 2}}, report);
  ASSERT_EQ(report.pass_count_rises.size(), 1u);
  EXPECT_EQ(report.pass_count_rises[0].test, "a/t");
  ASSERT_EQ(report.pass_count_drops.size(), 1u);
  EXPECT_TRUE(report.has_regression());
}

TEST(RegressionCheck, ReportNamesTheRegressedBenchmark) {
  CheckReport report;
  report.old_label = "old";
  report.new_label = "new";
  compare_benchmarks({{{"slow/one", "real_time"}, repetitions(10.0)}, {{"steady", "real_time"}, repetitions(5.0)}},
                     {{{"slow/one", "real_time"}, repetitions(12.0)}, {{"steady", "real_time"}, repetitions(5.0)}}, {},
                     report);
  const std::string text = check_report_text(report, {}, false);
  EXPECT_NE(text.find("REGRESSION slow/one real_time: median 10 -> 12 (+20.0%), p = 4.11e-05"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("steady"), std::string::npos) << text;
}

}  // namespace
}  // namespace mpshade::perf
