// The sweep advisor and report helpers on hand-made results: option lists and budgets, the Pareto order,
// budgets against the tests' own verdicts, the cheapest adequate pick with its timing tolerance, category
// shares and savings, folding's effect on the front, the worst offenders and the IEEE 754 expectations of the
// extremes table. Every expected value is derived by hand in the comment beside it.
#include "reports/sweep_advisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "reports/sweep_report.h"

namespace mpshade::reports {
namespace {

using conformance::CaseResult;
using conformance::CaseStatus;
using select::CostModel;
using testfile::Metric;

CaseResult result(const std::string& id, Precision precision, double flip, double time_ms, int passes = 3,
                  CaseStatus status = CaseStatus::pass, int lut_size = 256, CostModel model = CostModel::passes) {
  CaseResult r;
  r.test_id = id;
  r.precision = precision;
  r.lut_size = lut_size;
  r.cost_model = model;
  r.status = status;
  r.pass_count = passes;
  r.framebuffer_bytes = precision == Precision::rgba8 ? 100 : precision == Precision::fp16 ? 200 : 400;
  r.warm = conformance::WarmTiming{5, time_ms, time_ms, time_ms, time_ms};
  conformance::CaseEvaluation evaluation;
  evaluation.status = status;
  evaluation.metrics = {{Metric::flip_mean, flip}, {Metric::max_abs, flip * 2}};
  r.evaluation = evaluation;
  return r;
}

template <typename Value>
Value parsed(const std::variant<Value, std::string>& outcome) {
  EXPECT_TRUE(std::holds_alternative<Value>(outcome)) << std::get<std::string>(outcome);
  return std::get<Value>(outcome);
}
template <typename Value>
std::string problem(const std::variant<Value, std::string>& outcome) {
  EXPECT_TRUE(std::holds_alternative<std::string>(outcome));
  return std::holds_alternative<std::string>(outcome) ? std::get<std::string>(outcome) : "";
}

TEST(SweepOptions, ListsParseInOrderAndRefuseBadOrRepeatedValues) {
  EXPECT_EQ(parsed(parse_precision_list("fp32,rgba8")), (std::vector<Precision>{Precision::fp32, Precision::rgba8}));
  EXPECT_EQ(parsed(parse_lut_size_list("64,4096")), (std::vector<int>{64, 4096}));
  EXPECT_EQ(parsed(parse_cost_model_list("passes,time")),
            (std::vector<CostModel>{CostModel::passes, CostModel::estimated_time}));
  EXPECT_EQ(parsed(parse_target_list("gl12")), (std::vector<std::string>{"gl12"}));
  EXPECT_NE(problem(parse_precision_list("fp64")).find("'fp64' is not a precision"), std::string::npos);
  EXPECT_NE(problem(parse_precision_list("fp16,fp16")).find("given twice"), std::string::npos);
  EXPECT_NE(problem(parse_precision_list("fp16,")).find("empty"), std::string::npos);
  // The table sizes --lut-size takes: 2 to 65536, whole numbers.
  EXPECT_FALSE(problem(parse_lut_size_list("1")).empty());
  EXPECT_FALSE(problem(parse_lut_size_list("65537")).empty());
  EXPECT_FALSE(problem(parse_lut_size_list("64.5")).empty());
  EXPECT_FALSE(problem(parse_lut_size_list("")).empty());
  // A target that does not exist is refused, naming the ones that do.
  EXPECT_NE(problem(parse_target_list("gl12,gl20")).find("'gl20' is not a target: give gl12, glsl"), std::string::npos)
      << problem(parse_target_list("gl12,gl20"));
  ASSERT_TRUE(std::holds_alternative<std::vector<std::string>>(parse_target_list("glsl,gl12")));
  EXPECT_EQ(std::get<std::vector<std::string>>(parse_target_list("glsl,gl12")),
            (std::vector<std::string>{"glsl", "gl12"}));
  EXPECT_FALSE(problem(parse_cost_model_list("fast")).empty());
}

TEST(SweepOptions, BudgetsNameMetricsOfTestFiles) {
  Budget budget = parsed(parse_budget("flip-mean=0.01,max-abs=0.5"));
  EXPECT_EQ(budget.bounds.size(), 2u);
  EXPECT_EQ(budget.bounds.at(Metric::flip_mean), 0.01);
  EXPECT_EQ(budget.bounds.at(Metric::max_abs), 0.5);
  EXPECT_EQ(budget_text(budget), "max-abs=0.5,flip-mean=0.01");  // in the Metric enum's order
  EXPECT_EQ(budget_text(Budget{}), "the tests' [expect] bounds");
  EXPECT_NE(problem(parse_budget("flip=0.1")).find("'flip' is not a metric"), std::string::npos);
  EXPECT_FALSE(problem(parse_budget("flip-mean=-1")).empty());
  EXPECT_FALSE(problem(parse_budget("flip-mean")).empty());
  EXPECT_FALSE(problem(parse_budget("flip-mean=0.1,flip-mean=0.2")).empty());
}

TEST(SweepAdvisor, ParetoFrontKeepsTheUndominatedFastestFirst) {
  // (flip, time): a (0.1, 1), b (0.05, 2), c (0.06, 3) is dominated by b, d (0, 4), e (0.1, 1) ties a.
  std::vector<ConfigurationPoint> points(5);
  double values[5][2] = {{0.1, 1}, {0.05, 2}, {0.06, 3}, {0, 4}, {0.1, 1}};
  for (int i = 0; i < 5; ++i) {
    points[i].rendered = true;
    points[i].flip_mean = values[i][0];
    points[i].time_ms = values[i][1];
  }
  EXPECT_TRUE(dominates(points[1], points[2]));
  EXPECT_FALSE(dominates(points[0], points[4]));  // equal points do not dominate each other
  EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{0, 4, 1, 3}));
  // A folded point repeats another's figures: it is never a separate member of the front.
  points[4].folded_into = "fp32 lut 256 passes";
  EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{0, 1, 3}));
  // An unrendered point has no error: not on the front.
  points[0].rendered = false;
  EXPECT_EQ(pareto_front(points), (std::vector<std::size_t>{1, 3}));
}

TEST(SweepAdvisor, BudgetOrTheTestsOwnVerdict) {
  CaseResult passing = result("a/x", Precision::rgba8, 0.02, 1);
  CaseResult divergent = result("a/x", Precision::rgba8, 0.001, 1, 3, CaseStatus::expected_divergence);
  // No budget: the test's verdict; a declared divergence is not adequate.
  EXPECT_TRUE(meets_budget(passing, Budget{}));
  EXPECT_FALSE(meets_budget(divergent, Budget{}));
  // flip-mean ≤ 0.01: 0.02 fails, 0.001 holds whatever the verdict said.
  Budget budget{{{Metric::flip_mean, 0.01}}};
  EXPECT_FALSE(meets_budget(passing, budget));
  EXPECT_TRUE(meets_budget(divergent, budget));
  // A non-finite value where the reference is finite is never adequate.
  divergent.evaluation->census.failures = 1;
  EXPECT_FALSE(meets_budget(divergent, budget));
  CaseResult unrendered = passing;
  unrendered.evaluation.reset();
  EXPECT_FALSE(meets_budget(unrendered, Budget{}));
}

TEST(SweepAdvisor, CheapestIsTheFastestAdequateAndTheLowestPrecisionWithinTheTolerance) {
  // rgba8 1.04 ms, fp16 1.00 ms, fp32 0.90 ms, all adequate. Fastest 0.90; 5 % of it reaches 0.945: only fp32.
  std::vector<ConfigurationPoint> points;
  for (auto [precision, time] : {std::pair{Precision::rgba8, 1.04}, {Precision::fp16, 1.00}, {Precision::fp32, 0.90}})
    points.push_back(configuration_point(result("a/x", precision, 0.001, time), Budget{}));
  EXPECT_EQ(cheapest_adequate(points, 0.05), 2u);
  // With 20 %: up to 1.08, all three; the lowest precision, rgba8, wins.
  EXPECT_EQ(cheapest_adequate(points, 0.20), 0u);
  // A huge tolerance ignores timings: the lowest adequate precision, even were it 1000 times slower.
  points[0].time_ms = 900;
  EXPECT_EQ(cheapest_adequate(points, 1e9), 0u);
  points[0].time_ms = 1.04;
  // rgba8 inadequate: of fp16 and fp32 (both within 20 %), fp16.
  points[0].adequate = false;
  EXPECT_EQ(cheapest_adequate(points, 0.20), 1u);
  // Equal precision and time: fewer passes first, then less memory.
  std::vector<ConfigurationPoint> same(2, points[1]);
  same[0].passes = 5;
  same[1].passes = 4;
  EXPECT_EQ(cheapest_adequate(same, 0.05), 1u);
  for (ConfigurationPoint& point : points) point.adequate = false;
  EXPECT_EQ(cheapest_adequate(points, 0.05), std::nullopt);
}

TEST(SweepAdvisor, CategorySharesAndSavingsAgainstFp32) {
  // Test a/p: rgba8 passes at 1 ms, fp32 at 2 ms → rgba8. Test a/q: rgba8 fails, fp32 2 ms → fp32.
  // Test b/r: nothing adequate. Category a: 2 tests, 1 rgba8 + 1 fp32; time chosen 1 + 2 = 3 ms against fp32's
  // 2 + 2 = 4 ms; memory chosen 100 + 400 against 400 + 400 (the framebuffer bytes of result()).
  std::vector<CaseResult> results = {result("a/p", Precision::rgba8, 0.01, 1), result("a/p", Precision::fp32, 0, 2),
                                     result("a/q", Precision::rgba8, 0.3, 1, 3, CaseStatus::fail),
                                     result("a/q", Precision::fp32, 0, 2),
                                     result("b/r", Precision::fp32, 0.5, 2, 3, CaseStatus::fail)};
  SweepAdvice advice = advise(results, AdvisorSettings{});
  ASSERT_EQ(advice.tests.size(), 3u);
  EXPECT_EQ(advice.tests[0].cheapest, 0u);
  EXPECT_EQ(advice.tests[0].fp32_baseline, 1u);
  EXPECT_EQ(advice.tests[1].cheapest, 1u);
  EXPECT_EQ(advice.tests[2].cheapest, std::nullopt);
  ASSERT_EQ(advice.categories.size(), 3u);  // a, b, (all)
  const CategoryAdvice& a = advice.categories[0];
  EXPECT_EQ(a.category, "a");
  EXPECT_EQ(a.tests, 2);
  EXPECT_EQ(a.cheapest_precision, (std::array<int, 3>{1, 0, 1}));
  EXPECT_DOUBLE_EQ(a.share(Precision::rgba8), 0.5);
  EXPECT_EQ(a.compared, 2);
  EXPECT_DOUBLE_EQ(a.chosen_ms, 3);
  EXPECT_DOUBLE_EQ(a.fp32_ms, 4);
  EXPECT_EQ(a.chosen_bytes, 500);
  EXPECT_EQ(a.fp32_bytes, 800);
  const CategoryAdvice& all = advice.categories[2];
  EXPECT_EQ(all.category, "(all)");
  EXPECT_EQ(all.tests, 3);
  EXPECT_EQ(all.without_adequate, 1);
  EXPECT_EQ(a.cheapest_target, (std::map<std::string, int>{{"gl12", 2}}));
  // With a budget of flip-mean ≤ 0.5 a/q's rgba8 (0.3) is adequate and faster: rgba8 for both of a.
  AdvisorSettings loose;
  loose.budget.bounds[Metric::flip_mean] = 0.5;
  EXPECT_EQ(advise(results, loose).categories[0].cheapest_precision, (std::array<int, 3>{2, 0, 0}));
}

TEST(SweepAdvisor, OverSeveralTargetsEachChoiceIsCountedByItsTarget) {
  // Test a/p: gl12 fp32 at 3 ms, combiners fp32 at 2 ms (both adequate) → combiners. Test a/q: combiners fails,
  // gl12 passes → gl12. The Markdown then has a table by target: combiners 1 (50 %), gl12 1 (50 %).
  auto on = [](CaseResult r, const std::string& target) {
    r.target = target;
    return r;
  };
  std::vector<CaseResult> results = {on(result("a/p", Precision::fp32, 0, 3), "gl12"),
                                     on(result("a/p", Precision::fp32, 0, 2), "combiners"),
                                     on(result("a/q", Precision::fp32, 0, 2), "gl12"),
                                     on(result("a/q", Precision::fp32, 0.4, 1, 3, CaseStatus::fail), "combiners")};
  SweepAdvice advice = advise(results, AdvisorSettings{});
  ASSERT_EQ(advice.categories.size(), 2u);  // a, (all)
  EXPECT_EQ(advice.categories[0].cheapest_target, (std::map<std::string, int>{{"combiners", 1}, {"gl12", 1}}));
  const std::string markdown = advice_markdown(advice, "the tests' [expect] bounds", 0.05);
  EXPECT_NE(markdown.find("## Cheapest adequate target"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("| a | 2 | 1 (50 %) | 1 (50 %) | 0 (0 %) |"), std::string::npos) << markdown;
}

TEST(SweepAdvisor, WorstOffendersOnePerTestHighestFirstFoldedSkipped) {
  CaseResult folded = result("a/p", Precision::rgba8, 0.9, 1, 3, CaseStatus::pass, 1024);
  folded.folded_into = "rgba8 lut 256 passes";
  std::vector<CaseResult> results = {result("a/p", Precision::rgba8, 0.2, 1),
                                     folded,
                                     result("a/p", Precision::fp32, 0.0, 1),
                                     result("a/q", Precision::fp16, 0.3, 1),
                                     result("a/r", Precision::fp16, 0.1, 1),
                                     result("a/s", Precision::rgba8, 0.99, 1, 3, CaseStatus::expected_divergence)};
  std::vector<GalleryEntry> worst = worst_offenders(advise(results, AdvisorSettings{}), 2);
  // Per test the worst that ran: a/p 0.2 (the folded 0.9 is not a run), a/q 0.3, a/r 0.1, a/s none (its 0.99 is
  // a declared divergence); the two highest.
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].test_id, "a/q");
  EXPECT_EQ(worst[1].test_id, "a/p");
  EXPECT_DOUBLE_EQ(worst[1].flip_mean, 0.2);
}

TEST(ExtremesTable, Ieee754AndUnorm8Expectations) {
  const double inf = std::numeric_limits<double>::infinity();
  // binary16: 65504 is the largest; 65519 rounds down to it, 65520 (halfway to 2^16) to infinity.
  EXPECT_EQ(round_to_binary16(65519), 65504);
  EXPECT_EQ(round_to_binary16(65520), inf);
  EXPECT_EQ(round_to_binary16(70000), inf);
  // 1 + 0.75 ulp (ulp 2^-10 at 1) rounds to nearest: 1 + 2^-10.
  EXPECT_EQ(round_to_binary16(1 + 0.75 * std::ldexp(1, -10)), 1 + std::ldexp(1, -10));
  // 1e-6 is subnormal (below 2^-14): multiples of 2^-24 ≈ 5.96e-8; 1e-6 / 2^-24 = 16.78 → 17 · 2^-24.
  EXPECT_EQ(round_to_binary16(1e-6), 17 * std::ldexp(1, -24));
  // 1e-40 is below half the smallest subnormal (2^-25): 0.
  EXPECT_EQ(round_to_binary16(1e-40), 0);
  // 60000 + 60000 = 120000 overflows binary16.
  EXPECT_EQ(ieee_expectation(Precision::fp16, 60000, true), inf);
  EXPECT_EQ(ieee_expectation(Precision::fp32, 60000, true), 120000);
  EXPECT_TRUE(std::isnan(ieee_expectation(Precision::fp16, std::nan(""), false)));
  // unorm8: 0.5·255 = 127.5 → 128 (ties to even), 2 clamps to 1, −0.5 to 0, NaN taken as 0.
  EXPECT_EQ(ieee_expectation(Precision::rgba8, 0.5, false), 128.0 / 255);
  EXPECT_EQ(ieee_expectation(Precision::rgba8, 2, false), 1);
  EXPECT_EQ(ieee_expectation(Precision::rgba8, -0.5, false), 0);
  EXPECT_EQ(ieee_expectation(Precision::rgba8, std::nan(""), false), 0);
  // binary32: 1e-40 is a binary32 subnormal, kept as the nearest one (not 0).
  EXPECT_GT(ieee_expectation(Precision::fp32, 1e-40, false), 0);
}

}  // namespace
}  // namespace mpshade::reports
