// The verdict rule of a conformance case on hand-made images: each bound, the divergence declaration and
// the three non-finite rules decide pass / expected divergence / fail as corpus/README.md says.
#include "conformance/runner/case_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace mpshade::conformance {
namespace {

using testfile::Metric;
using ::testing::HasSubstr;

testfile::Expectation bounded(Metric metric, double limit) {
  testfile::Expectation expectation;
  expectation.bounds.push_back({metric, limit, 7});
  return expectation;
}

struct Fixture : ::testing::Test {
  image::Image reference{4, 4, {0.5f, 0.5f, 0.5f, 1}};
  image::Image test = reference;
  metrics::FlipEvaluator flip;
};

using CaseEvaluationTest = Fixture;

TEST_F(CaseEvaluationTest, IdenticalImagesPassWithZeroMetrics) {
  CaseEvaluation e = evaluate_case(reference, test, Precision::fp32, bounded(Metric::max_abs, 0), flip);
  EXPECT_EQ(e.status, CaseStatus::pass);
  for (Metric metric : testfile::all_metrics) EXPECT_EQ(e.metrics.at(metric), 0) << testfile::metric_name(metric);
}

TEST_F(CaseEvaluationTest, MaxAbsOverItsBoundFailsNamingValueBoundAndPixel) {
  test.at(2, 1).g = 0.5f + 0.25f;  // |Δ| = 0.25 on one of 64 values: mean abs 0.25/64
  CaseEvaluation e = evaluate_case(reference, test, Precision::fp32, bounded(Metric::max_abs, 0.1), flip);
  EXPECT_EQ(e.status, CaseStatus::fail);
  EXPECT_THAT(e.explanation, HasSubstr("max-abs 0.25 > 0.1 (bound at line 7), at (2, 1) G"));
  EXPECT_DOUBLE_EQ(e.metrics.at(Metric::mean_abs), 0.25 / 64);
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, bounded(Metric::max_abs, 0.25), flip).status,
            CaseStatus::pass);
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, bounded(Metric::mean_abs, 0.25 / 64), flip).status,
            CaseStatus::pass);
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, bounded(Metric::rmse, 0.01), flip).status,
            CaseStatus::fail);  // √(0.0625 / 64) = 0.03125
  EXPECT_GT(e.metrics.at(Metric::flip_mean), 0);
}

TEST_F(CaseEvaluationTest, StoredMaxAbsAccountsForTheFormat) {
  // The reference holds 1.5, which rgba8 stores as 1; a result of 1 is then exact against store(ref).
  // The other values are 0.5, which rgba8 stores as 128/255, 0.5/255 away from the exact result 0.5.
  reference.at(0, 0).r = 1.5f;
  test.at(0, 0).r = 1.0f;
  CaseEvaluation e = evaluate_case(reference, test, Precision::rgba8, bounded(Metric::stored_max_abs, 0.002), flip);
  EXPECT_EQ(e.status, CaseStatus::pass);
  EXPECT_DOUBLE_EQ(e.metrics.at(Metric::max_abs), 0.5);
  EXPECT_NEAR(e.metrics.at(Metric::stored_max_abs), 0.5 / 255, 1e-7);
  // binary16 rounds toward zero: 70000 → 65504.
  reference = image::Image(4, 4, {0.25f, 0.25f, 0.25f, 1});  // exact in binary16
  test = reference;
  reference.at(0, 0).r = 70000;
  test.at(0, 0).r = 65504;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp16, bounded(Metric::stored_max_abs, 0), flip).status,
            CaseStatus::pass);
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, bounded(Metric::stored_max_abs, 0), flip).status,
            CaseStatus::fail);
}

TEST_F(CaseEvaluationTest, DivergenceIsReportedAsSuchWhileItsBoundsHold) {
  test.at(0, 0).r = 0.9f;
  testfile::Expectation expectation = bounded(Metric::max_abs, 0.5);
  expectation.divergence = "known loss";
  EXPECT_EQ(evaluate_case(reference, test, Precision::rgba8, expectation, flip).status,
            CaseStatus::expected_divergence);
  expectation.bounds[0].limit = 0.1;
  EXPECT_EQ(evaluate_case(reference, test, Precision::rgba8, expectation, flip).status, CaseStatus::fail);
}

TEST_F(CaseEvaluationTest, NonFiniteRules) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  testfile::Expectation expectation = bounded(Metric::max_abs, 1);
  // Default rule: a NaN in the result where the reference is finite fails.
  test.at(1, 1).b = nan;
  CaseEvaluation e = evaluate_case(reference, test, Precision::fp32, expectation, flip);
  EXPECT_EQ(e.status, CaseStatus::fail);
  EXPECT_THAT(e.explanation, HasSubstr("1 values non-finite where the reference is finite; first at (1, 1) B"));
  // Where the reference has the NaN too, the default rule and match accept it; forbid does not.
  reference.at(1, 1).b = nan;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::pass);
  expectation.non_finite = testfile::NonFiniteRule::match;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::pass);
  expectation.non_finite = testfile::NonFiniteRule::forbid;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::fail);
  // match: +Inf where the reference has NaN is a different class; a finite value where it has NaN too.
  expectation.non_finite = testfile::NonFiniteRule::match;
  test.at(1, 1).b = inf;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::fail);
  test.at(1, 1).b = 0.5f;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::fail);
  // The default rule accepts a finite result where the reference is not (the census's reference_only).
  expectation.non_finite = testfile::NonFiniteRule::reference;
  EXPECT_EQ(evaluate_case(reference, test, Precision::fp32, expectation, flip).status, CaseStatus::pass);
}

}  // namespace
}  // namespace mpshade::conformance
