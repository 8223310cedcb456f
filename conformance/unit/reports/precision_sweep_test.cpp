// The precision-sweep summary on hand-made case results: quantiles by nearest rank, counts, costs relative
// to fp32 over the tests run at every precision, the largest losses, and both output forms.
#include "reports/precision_sweep.h"

#include <gtest/gtest.h>

namespace mpshade::reports {
namespace {

using conformance::CaseResult;
using conformance::CaseStatus;
using testfile::Metric;

CaseResult rendered(const std::string& id, Precision precision, double flip, double max_abs, double gpu_ms,
                    CaseStatus status = CaseStatus::pass) {
  CaseResult result;
  result.test_id = id;
  result.precision = precision;
  result.status = status;
  result.pass_count = 3;
  result.pixels_filled = 1000;
  result.gpu_milliseconds = gpu_ms;
  conformance::CaseEvaluation evaluation;
  evaluation.status = status;
  evaluation.metrics = {{Metric::flip_mean, flip},
                        {Metric::max_abs, max_abs},
                        {Metric::mean_abs, max_abs / 2},
                        {Metric::stored_max_abs, max_abs}};
  result.evaluation = evaluation;
  return result;
}

TEST(PrecisionSweep, NearestRankQuantiles) {
  // Nearest rank: the ⌈p·n⌉-th smallest. Of 1..10 the median is the 5th (5), the 95th percentile the 10th.
  std::vector<double> values = {7, 3, 10, 1, 9, 2, 8, 4, 6, 5};
  EXPECT_EQ(nearest_rank(values, 0.5), 5);
  EXPECT_EQ(nearest_rank(values, 0.95), 10);
  EXPECT_EQ(nearest_rank(values, 0.1), 1);
  EXPECT_EQ(nearest_rank({42}, 0.5), 42);
  EXPECT_EQ(nearest_rank({}, 0.5), 0);
}

TEST(PrecisionSweep, TotalsCountCostAndLossPerPrecision) {
  std::vector<CaseResult> results = {
      rendered("language/a", Precision::rgba8, 0.02, 0.004, 2.0),
      rendered("language/a", Precision::fp32, 0.001, 1e-6, 4.0),
      rendered("extremes/b", Precision::rgba8, 0.30, 0.9, 1.0, CaseStatus::expected_divergence),
      rendered("extremes/b", Precision::fp32, 0.002, 2e-6, 4.0),
      rendered("extremes/c", Precision::rgba8, 0.10, 0.5, 100.0, CaseStatus::fail),  // no fp32 case: unpaired
  };
  CaseResult broken;
  broken.test_id = "language/d";
  broken.precision = Precision::fp32;
  broken.status = CaseStatus::error;
  results.push_back(broken);

  PrecisionSweep sweep = summarise_sweep(results, 2);
  ASSERT_EQ(sweep.precisions, (std::vector<Precision>{Precision::rgba8, Precision::fp32}));
  EXPECT_EQ(sweep.tests, 4);
  ASSERT_EQ(sweep.totals.size(), 2u);
  const SweepRow& rgba8 = sweep.totals[0];
  const SweepRow& fp32 = sweep.totals[1];
  EXPECT_EQ(rgba8.cases, 3);
  EXPECT_EQ(rgba8.counts, (std::array<int, 4>{1, 1, 1, 0}));
  EXPECT_EQ(fp32.counts, (std::array<int, 4>{2, 0, 0, 1}));
  EXPECT_EQ(rgba8.passes, 9);
  EXPECT_EQ(rgba8.pixels_filled, 3000);
  EXPECT_DOUBLE_EQ(rgba8.gpu_milliseconds, 103.0);
  // Paired tests only (a and b at both precisions): rgba8 2 + 1 = 3 ms against fp32 4 + 4 = 8 ms.
  EXPECT_DOUBLE_EQ(rgba8.gpu_time_relative_to_fp32, 3.0 / 8.0);
  EXPECT_DOUBLE_EQ(fp32.gpu_time_relative_to_fp32, 1.0);
  // rgba8 FLIP values {0.02, 0.30, 0.10}: median (2nd) 0.10, p95 (3rd) 0.30; the error case has no metrics.
  EXPECT_EQ(rgba8.flip.count, 3);
  EXPECT_DOUBLE_EQ(rgba8.flip.median, 0.10);
  EXPECT_DOUBLE_EQ(rgba8.flip.p95, 0.30);
  EXPECT_DOUBLE_EQ(rgba8.max_abs.max, 0.9);
  EXPECT_EQ(fp32.flip.count, 2);
  // Largest losses: two per precision, highest FLIP first.
  ASSERT_EQ(sweep.largest_losses.size(), 4u);
  EXPECT_EQ(sweep.largest_losses[0].test_id, "extremes/b");
  EXPECT_EQ(sweep.largest_losses[1].test_id, "extremes/c");
  EXPECT_EQ(sweep.largest_losses[2].precision, Precision::fp32);
  EXPECT_EQ(sweep.largest_losses[2].test_id, "extremes/b");
  // Per category: extremes and language at both precisions.
  ASSERT_EQ(sweep.categories.size(), 4u);
  EXPECT_EQ(sweep.categories[0].category, "extremes");
  EXPECT_EQ(sweep.categories[0].precision, Precision::rgba8);
  EXPECT_EQ(sweep.categories[0].cases, 2);
  // extremes: only b is paired: rgba8 1 ms against fp32 4 ms.
  EXPECT_DOUBLE_EQ(sweep.categories[0].gpu_time_relative_to_fp32, 0.25);
}

TEST(PrecisionSweep, NonFiniteResultsAreCounted) {
  CaseResult result = rendered("extremes/nan", Precision::fp16, 0.5, 1, 1);
  result.evaluation->census.test_nan = 4;
  PrecisionSweep sweep = summarise_sweep({result});
  EXPECT_EQ(sweep.totals.at(0).non_finite_cases, 1);
  EXPECT_EQ(sweep.totals.at(0).gpu_time_relative_to_fp32, 0);  // no fp32 in the sweep
}

TEST(PrecisionSweep, MarkdownAndJsonCarryTheSameFigures) {
  PrecisionSweep sweep = summarise_sweep({rendered("language/a", Precision::rgba8, 0.02, 0.004, 2.0),
                                          rendered("language/a", Precision::fp32, 0.001, 1e-6, 4.0)});
  std::string markdown = sweep_markdown(sweep, "corpus");
  EXPECT_NE(markdown.find("| rgba8 | 1 | 1 | 0 | 0 | 0 | 3 | 0.001 | 2 | 0.5 | 0.02 |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("## Largest losses"), std::string::npos);
  nlohmann::json json = sweep_json(sweep, "corpus");
  EXPECT_EQ(json["tests"], 1);
  EXPECT_EQ(json["totals"][0]["precision"], "rgba8");
  EXPECT_DOUBLE_EQ(json["totals"][0]["gpu_time_relative_to_fp32"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(json["totals"][1]["flip_mean"]["median"].get<double>(), 0.001);
}

}  // namespace
}  // namespace mpshade::reports
