// The corpus runner's tools around a run: baselines (parsing, errors with line and column, first matching
// rule), shards (disjoint, covering, balanced, stable), shard merging, and the comparison of two runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <numeric>
#include <set>

#include "conformance/runner/baseline.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "conformance/runner/run_comparison.h"
#include "conformance/runner/shard.h"

namespace mpshade::conformance {
namespace {

using ::testing::HasSubstr;

TEST(Baseline, RulesMatchTargetPrecisionAndTheWholeIdFirstRuleWins) {
  auto parsed = parse_baseline("b.txt",
                               "# known problems\n"
                               "flake   gl12/*      generated/00(4|5)2\n"
                               "crash   */fp16      stress/deep_.*   # the stack\n"
                               "\n"
                               "fail    gl12/rgba8  .*\n");
  ASSERT_TRUE(std::holds_alternative<Baseline>(parsed)) << std::get<std::string>(parsed);
  const Baseline& baseline = std::get<Baseline>(parsed);
  ASSERT_EQ(baseline.rules.size(), 3u);
  const BaselineRule* rule = baseline.rule_for("gl12", Precision::fp32, "generated/0052");
  ASSERT_NE(rule, nullptr);
  EXPECT_TRUE(rule->flake);
  EXPECT_EQ(rule->line, 2);
  // The regex must match the whole id, not a part of it.
  EXPECT_EQ(baseline.rule_for("gl12", Precision::fp32, "generated/00521"), nullptr);
  EXPECT_EQ(baseline.rule_for("gl12", Precision::fp16, "stress/deep_chain")->expected, CaseStatus::crash);
  EXPECT_EQ(baseline.rule_for("gl12", Precision::fp32, "stress/deep_chain"), nullptr);
  EXPECT_EQ(baseline.rule_for("gl12", Precision::rgba8, "generated/0052")->flake, true);  // the first rule wins
  EXPECT_EQ(baseline.rule_for("gl12", Precision::rgba8, "language/x")->expected, CaseStatus::fail);
  EXPECT_EQ(baseline.rule_for("combiners", Precision::rgba8, "language/x"), nullptr);
}

TEST(Baseline, ErrorsNameLineAndColumnAndSayWhatToWrite) {
  auto parsed = parse_baseline("b.txt",
                               "fail gl12/rgba8\n"
                               "  pass gl12/rgba8 x\n"
                               "fail gl12 x\n"
                               "fail gl12/fp64 x\n"
                               "fail gl12/* (unclosed\n");
  ASSERT_TRUE(std::holds_alternative<std::string>(parsed));
  const std::string& errors = std::get<std::string>(parsed);
  EXPECT_THAT(errors, HasSubstr("b.txt:1:1: error: a rule is three fields"));
  EXPECT_THAT(errors, HasSubstr("b.txt:2:3: error: 'pass' is not an expectation"));
  EXPECT_THAT(errors, HasSubstr("b.txt:3:6: error: 'gl12': write TARGET/PRECISION"));
  EXPECT_THAT(errors, HasSubstr("b.txt:4:11: error: 'fp64' is not a precision"));
  EXPECT_THAT(errors, HasSubstr("b.txt:5:13: error: '(unclosed' is not a regular expression"));
}

TEST(Baseline, OutcomesFollowTheRule) {
  CaseResult result;
  BaselineRule fail_rule;
  fail_rule.expected = CaseStatus::fail;
  BaselineRule flake_rule;
  flake_rule.flake = true;
  result.status = CaseStatus::fail;
  EXPECT_EQ(outcome_against_baseline(result, nullptr), CaseOutcome::unexpected_failure);
  EXPECT_EQ(outcome_against_baseline(result, &fail_rule), CaseOutcome::expected_failure);
  EXPECT_EQ(outcome_against_baseline(result, &flake_rule), CaseOutcome::known_flake);
  result.status = CaseStatus::crash;  // expected to fail, crashes instead: still news
  EXPECT_EQ(outcome_against_baseline(result, &fail_rule), CaseOutcome::unexpected_failure);
  result.status = CaseStatus::expected_divergence;
  EXPECT_EQ(outcome_against_baseline(result, nullptr), CaseOutcome::as_expected);
  EXPECT_EQ(outcome_against_baseline(result, &fail_rule), CaseOutcome::unexpected_pass);
  EXPECT_EQ(outcome_against_baseline(result, &flake_rule), CaseOutcome::as_expected);
}

TEST(Shard, ParsingAndTheEnvironment) {
  EXPECT_EQ(std::get<Shard>(parse_shard("2/3")).index, 2);
  EXPECT_EQ(std::get<Shard>(parse_shard("2/3")).count, 3);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/3/4"})
    EXPECT_TRUE(std::holds_alternative<std::string>(parse_shard(bad))) << bad;
  ::setenv("GTEST_TOTAL_SHARDS", "4", 1);
  ::setenv("GTEST_SHARD_INDEX", "3", 1);
  auto shard = std::get<std::optional<Shard>>(shard_from_environment());
  ASSERT_TRUE(shard);
  EXPECT_EQ(shard->index, 4);  // GoogleTest counts from 0, --shard from 1
  ::setenv("GTEST_SHARD_INDEX", "4", 1);
  EXPECT_TRUE(std::holds_alternative<std::string>(shard_from_environment()));
  ::unsetenv("GTEST_TOTAL_SHARDS");
  ::unsetenv("GTEST_SHARD_INDEX");
  EXPECT_FALSE(std::get<std::optional<Shard>>(shard_from_environment()));
}

TEST(Shard, PartsAreDisjointCoveringAndBalanced) {
  std::vector<std::string> ids;
  for (int i = 0; i < 101; ++i) ids.push_back("t/" + std::to_string(1000 + i));
  for (int count : {1, 2, 3, 7}) {
    std::vector<int> shards = assign_shards(ids, count, {});
    std::vector<int> sizes(count, 0);
    for (int shard : shards) {
      ASSERT_GE(shard, 1);
      ASSERT_LE(shard, count);
      ++sizes[shard - 1];  // each test in exactly one part: disjoint and covering by construction
    }
    EXPECT_LE(*std::max_element(sizes.begin(), sizes.end()) - *std::min_element(sizes.begin(), sizes.end()), 1);
    EXPECT_EQ(assign_shards(ids, count, {}), shards);  // stable
  }
  // With times: one long test and many short ones. Longest-first puts the long one alone: the parts' times
  // are 10 and 10 (ten tests of 1 s), where dealing by position would give 15 and 5.
  std::vector<std::string> timed = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k"};
  std::map<std::string, double> seconds;
  for (const std::string& id : timed) seconds[id] = 1;
  seconds["f"] = 10;
  std::vector<int> shards = assign_shards(timed, 2, seconds);
  double load[2] = {0, 0};
  for (std::size_t i = 0; i < timed.size(); ++i) load[shards[i] - 1] += seconds[timed[i]];
  EXPECT_EQ(load[0], 10);
  EXPECT_EQ(load[1], 10);
}

CaseResult judged(const std::string& id, Precision precision, CaseStatus status, double flip = 0.01, int passes = 3) {
  CaseResult result;
  result.test_id = id;
  result.precision = precision;
  result.status = status;
  result.outcome = outcome_against_baseline(result, nullptr);
  result.pass_count = passes;
  CaseEvaluation evaluation;
  evaluation.metrics[testfile::Metric::flip_mean] = flip;
  evaluation.metrics[testfile::Metric::max_abs] = flip * 2;
  result.evaluation = evaluation;
  return result;
}

TEST(RunComparison, FixesRegressionsNewRemovedAndDrift) {
  std::vector<CaseResult> before = {
      judged("a/fixed", Precision::fp16, CaseStatus::fail),
      judged("a/regressed", Precision::fp16, CaseStatus::pass),
      judged("a/removed", Precision::fp16, CaseStatus::pass),
      judged("a/drifts", Precision::fp16, CaseStatus::pass, 0.001),
      judged("a/noise", Precision::fp16, CaseStatus::pass, 1e-8),
      judged("a/passes", Precision::fp16, CaseStatus::pass, 0.01, 3),
      judged("a/crashes_now", Precision::fp16, CaseStatus::fail),
  };
  std::vector<CaseResult> after = {
      judged("a/fixed", Precision::fp16, CaseStatus::pass),
      judged("a/regressed", Precision::fp16, CaseStatus::fail),
      judged("a/new", Precision::fp16, CaseStatus::pass),
      judged("a/drifts", Precision::fp16, CaseStatus::pass, 0.003),  // threefold: beyond 50 %
      judged("a/noise", Precision::fp16, CaseStatus::pass, 5e-8),    // fivefold, but below the 1e-6 floor
      judged("a/passes", Precision::fp16, CaseStatus::pass, 0.01, 4),
      judged("a/crashes_now", Precision::fp16, CaseStatus::crash),
  };
  RunComparison comparison = compare_runs(before, after);
  EXPECT_EQ(comparison.compared, 6u);
  ASSERT_EQ(comparison.fixes.size(), 1u);
  EXPECT_EQ(comparison.fixes[0].test_id, "a/fixed");
  ASSERT_EQ(comparison.regressions.size(), 1u);
  EXPECT_EQ(comparison.regressions[0].test_id, "a/regressed");
  ASSERT_EQ(comparison.added.size(), 1u);
  EXPECT_EQ(comparison.added[0].test_id, "a/new");
  ASSERT_EQ(comparison.removed.size(), 1u);
  EXPECT_EQ(comparison.removed[0].test_id, "a/removed");
  ASSERT_EQ(comparison.changed.size(), 1u);
  EXPECT_EQ(comparison.changed[0].after_status, "crash");
  ASSERT_EQ(comparison.drifted.size(), 2u);
  EXPECT_EQ(comparison.drifted[0].test_id, "a/drifts");
  EXPECT_EQ(comparison.drifted[0].drifts.size(), 2u);  // flip-mean and max-abs
  EXPECT_EQ(comparison.drifted[1].test_id, "a/passes");
  EXPECT_EQ(comparison.drifted[1].drifts.at(0).metric, "passes");
  std::string table = comparison_table(comparison, "old.json", "new.json");
  EXPECT_THAT(table, HasSubstr("1 fixed, 1 regressed, 1 changed failure, 1 new, 1 removed, 2 drifted"));
  EXPECT_EQ(comparison_json(comparison, "old.json", "new.json")["regressions"][0]["case"], "a/regressed/fp16");
}

TEST(MergeRuns, JoinsShardsInCorpusOrderAndRefusesOverlap) {
  RunDocument first, second;
  first.cases = {judged("b/x", Precision::fp32, CaseStatus::pass), judged("a/y", Precision::rgba8, CaseStatus::pass)};
  second.cases = {judged("a/y", Precision::fp16, CaseStatus::pass), judged("c/z", Precision::rgba8, CaseStatus::pass)};
  auto merged = std::get<std::vector<CaseResult>>(merge_runs({"1.json", "2.json"}, {first, second}));
  ASSERT_EQ(merged.size(), 4u);
  EXPECT_EQ(merged[0].test_id, "a/y");
  EXPECT_EQ(merged[0].precision, Precision::rgba8);
  EXPECT_EQ(merged[1].precision, Precision::fp16);
  EXPECT_EQ(merged[2].test_id, "b/x");
  EXPECT_EQ(merged[3].test_id, "c/z");
  second.cases.push_back(judged("b/x", Precision::fp32, CaseStatus::fail));
  auto overlap = merge_runs({"1.json", "2.json"}, {first, second});
  ASSERT_TRUE(std::holds_alternative<std::string>(overlap));
  EXPECT_THAT(std::get<std::string>(overlap), HasSubstr("b/x/fp32 is in both 1.json and 2.json"));
}

}  // namespace
}  // namespace mpshade::conformance
