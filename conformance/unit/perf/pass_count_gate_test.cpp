// The pass-count baseline format and the gate's comparison.
#include "perf/pass_count_gate.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace mpshade::perf {
namespace {

TEST(PassCountGate, BaselineTextIsSortedAndReadsBack) {
  std::vector<PassCount> counts = {{"b/x", "gl12", "fp32", 5}, {"a/y", "gl12", "fp16", 2}, {"a/y", "gl12", "rgba8", 1}};
  const std::string text = baseline_text(counts);
  // Sorted by test, then precision in the order rgba8, fp16, fp32; after the two comment lines.
  EXPECT_NE(text.find("a/y gl12 rgba8 1\na/y gl12 fp16 2\nb/x gl12 fp32 5\n"), std::string::npos) << text;
  auto parsed = parse_baseline("base.txt", text);
  ASSERT_TRUE(std::holds_alternative<std::vector<PassCount>>(parsed));
  EXPECT_EQ(std::get<std::vector<PassCount>>(parsed).size(), 3u);
}

void expect_error(const std::string& text, const std::string& expected) {
  auto parsed = parse_baseline("base.txt", text);
  ASSERT_TRUE(std::holds_alternative<std::string>(parsed)) << text;
  EXPECT_EQ(std::get<std::string>(parsed).substr(0, expected.size()), expected) << std::get<std::string>(parsed);
}

TEST(PassCountGate, MalformedLinesNameLineAndColumn) {
  // Columns count from 1: in "a/y gl12 fp64 2" the precision starts at column 10, the count at 15.
  expect_error("# comment\na/y gl12 fp64 2\n", "base.txt:2:10: error: 'fp64' is not a precision");
  expect_error("a/y gl12 fp16 two\n", "base.txt:1:15: error: 'two' is not a pass count");
  expect_error("a/y gl12 fp16\n", "base.txt:1:1: error: expected four fields");
  expect_error("a/y gl12 fp16 2\na/y gl12 fp16 3\n", "base.txt:2:1: error: a second line for a/y gl12 fp16");
  expect_error("a/y GL12 fp16 2\n", "base.txt:1:5: error: 'GL12' is not a target name");
}

TEST(PassCountGate, ConfiguredTargetsAreGatedAndTheirLinesRead) {
  // The gate counts the limited glsl configuration beside the targets, under the name the CLI gives it.
  const std::vector<std::string> targets = gated_targets();
  EXPECT_NE(std::find(targets.begin(), targets.end(), "gl12"), targets.end());
  EXPECT_NE(std::find(targets.begin(), targets.end(), "glsl:instructions=20:textures=2:temporaries=4"), targets.end());
  auto parsed = parse_baseline("base.txt", "a/y glsl:instructions=20:textures=2:temporaries=4 fp16 7\n");
  ASSERT_TRUE(std::holds_alternative<std::vector<PassCount>>(parsed)) << std::get<std::string>(parsed);
  EXPECT_EQ(std::get<std::vector<PassCount>>(parsed).front().target, "glsl:instructions=20:textures=2:temporaries=4");
}

TEST(PassCountGate, RisesAndNewTestsFailDropsAndGoneTestsPass) {
  const std::vector<PassCount> baseline = {
      {"a", "gl12", "fp16", 7}, {"b", "gl12", "fp16", 5}, {"c", "gl12", "fp16", 2}, {"gone", "gl12", "fp16", 1}};
  GateResult same = compare_pass_counts(baseline, baseline);
  EXPECT_TRUE(same.passed());
  EXPECT_TRUE(same.drops.empty() && same.removed.empty());

  GateResult result = compare_pass_counts(
      baseline,
      {{"a", "gl12", "fp16", 8}, {"b", "gl12", "fp16", 4}, {"c", "gl12", "fp16", 2}, {"d", "gl12", "fp16", 3}});
  ASSERT_EQ(result.rises.size(), 1u);
  EXPECT_EQ(result.rises[0].test, "a");
  EXPECT_EQ(*result.rises[0].baseline, 7);
  EXPECT_EQ(*result.rises[0].current, 8);
  ASSERT_EQ(result.drops.size(), 1u);
  EXPECT_EQ(result.drops[0].test, "b");
  ASSERT_EQ(result.added.size(), 1u);
  EXPECT_EQ(result.added[0].test, "d");
  ASSERT_EQ(result.removed.size(), 1u);
  EXPECT_EQ(result.removed[0].test, "gone");
  EXPECT_FALSE(result.passed());

  GateResult only_drop = compare_pass_counts(baseline, {{"a", "gl12", "fp16", 6}});
  EXPECT_TRUE(only_drop.passed());  // a drop and three gone tests
  EXPECT_EQ(baseline_line("a", "gl12", "fp16", 6), "a gl12 fp16 6");
}

}  // namespace
}  // namespace mpshade::perf
