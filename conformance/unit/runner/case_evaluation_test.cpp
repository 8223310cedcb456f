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

// ---- The oracles (a) and (b) on hand-made fp64 pictures -------------------------------------------------------

TEST(OracleChecks, FormatUnitsAreTheStepOfEachFormat) {
  EXPECT_EQ(format_unit(Precision::rgba8, 0.3), 1.0 / 255);
  EXPECT_EQ(format_unit(Precision::fp16, 1.5), 0x1p-10);   // binary16: 10 fraction bits, [1, 2)
  EXPECT_EQ(format_unit(Precision::fp16, 3000), 2.0);      // [2048, 4096): 2^11 · 2^-10
  EXPECT_EQ(format_unit(Precision::fp32, 1.5), 0x1p-23);   // binary32: 23 fraction bits
  EXPECT_EQ(format_unit(Precision::fp32, 1e-3), 0x1p-23);  // below 1: the GPU's arithmetic floor 2^-23
  EXPECT_EQ(format_unit(Precision::fp16, 1e-9), 0x1p-23);
}

TEST(OracleChecks, CompilerErrorIsAbsoluteBelowOneRelativeAboveAndClassMismatchIsInfinite) {
  std::vector<std::array<double, 4>> reference = {{0.5, 4, 0, 1}, {0, 0, 0, 1}};
  std::vector<std::array<double, 4>> simulated = {{0.5, 4.4, 0, 1}, {0, 0, 0, 1}};
  // |4.4 − 4| / 4 = 0.1 at pixel 0 of a 1 × 2 picture (bottom row first).
  OracleCheck check = compiler_check({1, 2, &reference}, {1, 2, &simulated}, 0.05);
  EXPECT_NEAR(check.error, 0.1, 1e-15);
  EXPECT_FALSE(check.holds());
  EXPECT_EQ(check.x, 0);
  EXPECT_EQ(check.y, 1);  // bottom-first row 0 is the top-first row 1
  EXPECT_EQ(check.channel, 1);
  simulated[1][0] = std::nan("");
  EXPECT_TRUE(std::isinf(compiler_check({1, 2, &reference}, {1, 2, &simulated}, 1).error));
  reference[1][0] = std::nan("");  // NaN in both: the same class, no error
  EXPECT_NEAR(compiler_check({1, 2, &reference}, {1, 2, &simulated}, 1).error, 0.1, 1e-15);
}

TEST(OracleChecks, ExecutorErrorCountsFormatUnits) {
  std::vector<std::array<double, 4>> emulated = {{128.0 / 255, 0, 0, 1}};
  std::vector<std::array<double, 4>> gl = {{131.0 / 255, 0, 0, 1}};
  OracleCheck check = executor_check({1, 1, &emulated}, {1, 1, &gl}, Precision::rgba8, 8);
  EXPECT_NEAR(check.error, 3, 1e-9);  // three levels
  EXPECT_TRUE(check.holds());
  pass::PassProgram program;
  EXPECT_EQ(executor_error_bound({&program}, 1, Precision::rgba8), 8);
  EXPECT_EQ(executor_error_bound({&program}, 10, Precision::rgba8), 40);
  // A lookup of a table with steps up to 0.5 adds 0.5/256 = 1/512: 255/512 rgba8 levels.
  program.lookup_tables.push_back({"sqrt on [0, 1]", 3, {}});
  for (auto& channel : program.lookup_tables[0].entries) channel = {0, 0.5, 0.75};
  program.passes.emplace_back(pass::CopyPass{pass::ChannelLookup{0}, {}, {}});
  EXPECT_DOUBLE_EQ(executor_error_bound({&program}, 10, Precision::rgba8), 40 + 255.0 / 512);
}

TEST(OracleChecks, TableBoundsCountMathTablesOnly) {
  // Entries of x² on 0, 0.5, 1: steps 0.25 and 0.75, second difference 0.5: 4 · (0.75 + 0.5) = 5.
  pass::LookupTable square{"pow on [0, 1]", 3, {}};
  for (auto& channel : square.entries) channel = {0, 0.25, 1};
  EXPECT_DOUBLE_EQ(table_interpolation_bound(square), 5);
  pass::PassProgram program;
  program.lookup_tables = {square, square};
  program.lookup_tables[1].function = "user table t";
  program.passes.emplace_back(pass::CopyPass{pass::ChannelLookup{1}, {}, {}});
  // A shader's own table adds only its binary32 storage: the largest entry 1 times 2^-23.
  EXPECT_DOUBLE_EQ(compiler_error_bound({&program}), 1e-9 + 0x1p-23);
  program.passes.emplace_back(pass::CopyPass{pass::ChannelLookup{0}, {}, {}});
  // The second read carries the first's 2^-23 through x²'s largest slope (step 0.75 · (3 − 1) = 1.5), then
  // adds its own storage 2^-23 and interpolation 5.
  EXPECT_DOUBLE_EQ(compiler_error_bound({&program}), 1e-9 + 2.5 * 0x1p-23 + 5);
}

TEST(OracleChecks, TableErrorsGrowThroughLaterColourMatricesAndScales) {
  pass::PassProgram program;
  program.lookup_tables = {{"user table t", 2, {}}};
  for (auto& channel : program.lookup_tables[0].entries) channel = {0, 1};
  program.passes.emplace_back(pass::CopyPass{pass::ChannelLookup{0}, {}, {}});
  // out = in · M: out_G = 2·R − 3·B, so G's error is 2e + 3e = 5e (the largest column sum of |M|).
  pass::ColourMatrix matrix;
  matrix.matrix = scene::Matrix4{};
  matrix.matrix[0][1] = 2, matrix.matrix[2][1] = -3, matrix.matrix[1][0] = 1;
  program.passes.emplace_back(pass::CopyPass{matrix, {}, {}});
  EXPECT_DOUBLE_EQ(compiler_error_bound({&program}), 1e-9 + 5 * 0x1p-23);
  // A scale of 4 in G (and 1/2 elsewhere) multiplies the largest channel error by 4: 20 · 2^-23.
  program.passes.emplace_back(pass::CopyPass{pass::ScaleBias{{0.5, 4, 0.5, 0.5}, {0, 0, 0, 0}}, {}, {}});
  EXPECT_DOUBLE_EQ(compiler_error_bound({&program}), 1e-9 + 20 * 0x1p-23);
}

TEST(OracleChecks, TextureReadsAddTheirCoordinateRounding) {
  // checker: 64 × 64, neighbouring texels differ by up to 1 (black to white at a square's edge), so a read may
  // differ by 64 · 1 · 2^-20 = 2^-14: 2^9 = 512 binary32 units at 1 (texture_coordinate_error's argument).
  pass::PassProgram program;
  pass::GeomPass draw;
  draw.source = pass::TextureLookup{"checker"};
  program.passes.emplace_back(draw);
  EXPECT_DOUBLE_EQ(executor_error_bound({&program}, 1, Precision::fp32), 8 + 512);
  // At rgba8 the same 2^-14 is 255 · 2^-14 levels.
  EXPECT_DOUBLE_EQ(executor_error_bound({&program}, 1, Precision::rgba8), 8 + 255 * 0x1p-14);
}

TEST(OracleChecks, ExecutorErrorFailsEvenADeclaredDivergenceButCompilerErrorDoesNot) {
  testfile::Expectation divergence;
  divergence.divergence = "declared";
  OracleCheck over;
  over.error = 2, over.bound = 1, over.x = 0, over.y = 0, over.channel = 0;
  OracleCheck within;
  CaseEvaluation evaluation;
  add_oracle_checks(evaluation, over, within, divergence);
  EXPECT_EQ(evaluation.status, CaseStatus::expected_divergence);
  EXPECT_EQ(evaluation.disagreeing, std::vector<Oracle>{Oracle::compiler});
  EXPECT_THAT(evaluation.explanation, HasSubstr("compiler oracle"));
  add_oracle_checks(evaluation, within, over, divergence);
  EXPECT_EQ(evaluation.status, CaseStatus::fail);
  EXPECT_EQ(evaluation.disagreeing, std::vector<Oracle>{Oracle::executor});
  add_oracle_checks(evaluation, over, within, testfile::Expectation{});
  EXPECT_EQ(evaluation.status, CaseStatus::fail);
}

}  // namespace
}  // namespace mpshade::conformance
