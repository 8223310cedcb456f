// The corpus lint's rules on hand-made tests and references: it fails a test that a blank image passes, a bound
// above the signal it bounds, a divergence without a numeric bound and a trivial reference without its reason,
// and it passes a test that can fail.
#include "conformance/lint/corpus_lint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mpshade::conformance::lint {
namespace {

using testfile::Metric;
using ::testing::HasSubstr;

testfile::Expectation bounded(Metric metric, double limit) {
  testfile::Expectation expectation;
  expectation.bounds.push_back({metric, limit, 12});
  return expectation;
}

testfile::TestFile with_expectation(const testfile::Expectation& expectation) {
  testfile::TestFile test;
  test.purpose = "p";
  for (auto& slot : test.expectations) slot = expectation;
  return test;
}

// The quad's ramp: R = G = B = (x + 0.5)/8 on an 8 × 8 image, A = 1 (largest channel range 7/8).
image::Image ramp() {
  image::Image image(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      float s = (x + 0.5f) / 8;
      image.at(x, y) = {s, s, s, 1};
    }
  return image;
}

// A declared divergence that holds finiteness only (no value bound).
testfile::Expectation finite_only_divergence(const std::string& reason) {
  testfile::Expectation expectation;
  expectation.non_finite = testfile::NonFiniteRule::forbid;
  expectation.divergence = reason;
  return expectation;
}

// A test whose rgba8 expectation is `rgba8` and whose others bound max-abs by 0.01 (which a ramp gives force),
// with the ramp's first R at 3 as its reference: beyond rgba8, so a divergence there is real.
struct DivergingAtRgba8 {
  testfile::TestFile test;
  image::Image reference;
};

DivergingAtRgba8 diverging_at_rgba8(const testfile::Expectation& rgba8) {
  DivergingAtRgba8 result{with_expectation(bounded(Metric::max_abs, 0.01)), ramp()};
  result.test.expectations[static_cast<size_t>(Precision::rgba8)] = rgba8;
  result.reference.at(0, 0).r = 3;
  return result;
}

std::vector<std::string> rules_of(const std::vector<Finding>& findings, bool errors_only = true) {
  std::vector<std::string> rules;
  for (const Finding& finding : findings)
    if (finding.is_error || !errors_only) rules.push_back(finding.rule);
  return rules;
}

struct CorpusLintTest : ::testing::Test {
  metrics::FlipEvaluator flip;
  Options options;
};

TEST_F(CorpusLintTest, ATestThatCanFailHasNoFinding) {
  // max-abs 0.01 against a ramp: the background misses R by up to 15/16, black by the same.
  auto findings = lint_test(with_expectation(bounded(Metric::max_abs, 0.01)), "t", ramp(), options, flip);
  EXPECT_TRUE(findings.empty()) << findings.front().message;
}

TEST_F(CorpusLintTest, FailsATestThatTheBlankImagePasses) {
  // A reference that is mostly background with one dim pixel: max-abs 0.1 is met by (0,0,0,0) everywhere,
  // since the one covered pixel is (0.05, 0.05, 0.05, 0.05).
  image::Image reference(8, 8, {0, 0, 0, 0});
  reference.at(3, 3) = {0.05f, 0.05f, 0.05f, 0.05f};
  testfile::TestFile test = with_expectation(bounded(Metric::max_abs, 0.1));
  test.constant = "one dim pixel";  // trivial on purpose: only the null-result rule is under test
  auto findings = lint_test(test, "generated/0001_x", reference, options, flip);
  auto rules = rules_of(findings);
  EXPECT_EQ(std::count(rules.begin(), rules.end(), "null-passes"), 3) << "one finding per precision";
  EXPECT_THAT(findings.front().message, HasSubstr("the background alone (0,0,0,0) meets [expect rgba8]"));
  EXPECT_EQ(findings.front().test_id, "generated/0001_x");
}

TEST_F(CorpusLintTest, FailsABoundAboveTheSignal) {
  // The ramp's largest channel range is 7/8 = 0.875: a max-abs of 0.9 lets a ramp that runs backwards
  // (1 − s, off by at most 7/8) pass, and 0.875 itself is not below it either.
  for (double limit : {0.9, 0.875}) {
    auto findings =
        lint_test(with_expectation(bounded(Metric::max_abs, limit)), "language/0007_y", ramp(), options, flip);
    auto rules = rules_of(findings);
    EXPECT_EQ(std::count(rules.begin(), rules.end(), "bound-above-signal"), 3) << limit;
    auto found =
        std::find_if(findings.begin(), findings.end(), [](const Finding& f) { return f.rule == "bound-above-signal"; });
    EXPECT_THAT(found->message, HasSubstr("line 12: max-abs"));
    EXPECT_THAT(found->message, HasSubstr("is not below the reference's largest channel range 0.875"));
  }
  // Just below the range it is not reported (the null results fail it: black misses A by 1 and R by 15/16).
  auto findings = lint_test(with_expectation(bounded(Metric::max_abs, 0.87)), "t", ramp(), options, flip);
  EXPECT_TRUE(findings.empty());
}

TEST_F(CorpusLintTest, AFormatThatStoresOneColourIsJudgedByItsMagnitude) {
  // isl+ values 1 + s/8 on the 8 × 8 ramp (all above 1): rgba8 stores (1, 1, 1, 1) everywhere, a stored range of
  // 0, so the signal of stored-max-abs at rgba8 is that colour's magnitude, 1. A bound of 0.5 is below it (and the
  // background and black miss the stored white by 1); 1.2 is not (and black, 1 away, meets it). fp16 and fp32 keep the
  // ramp: max-abs 0.01 there.
  image::Image above_one = ramp();
  for (image::Rgba& pixel : above_one.pixels()) pixel.r = pixel.g = pixel.b = 1 + pixel.r / 8;
  for (double limit : {0.5, 1.2}) {
    testfile::TestFile test = with_expectation(bounded(Metric::max_abs, 0.01));
    testfile::Expectation stored = bounded(Metric::stored_max_abs, limit);
    stored.divergence = "isl+ values above 1 saturate at rgba8";
    test.expectations[static_cast<size_t>(Precision::rgba8)] = stored;
    auto rules = rules_of(lint_test(test, "t", above_one, options, flip));
    EXPECT_EQ(std::count(rules.begin(), rules.end(), "bound-above-signal"), limit < 1 ? 0 : 1) << limit;
    EXPECT_EQ(std::count(rules.begin(), rules.end(), "null-passes"), limit < 1 ? 0 : 1) << limit;  // black: 1 away
  }
}

TEST_F(CorpusLintTest, FailsADivergenceWithoutANumericBound) {
  testfile::Expectation finite_only = finite_only_divergence("values outside [0,1] are clamped");
  auto [test, reference] = diverging_at_rgba8(finite_only);
  auto findings = lint_test(test, "t", reference, options, flip);
  auto rules = rules_of(findings);
  EXPECT_THAT(rules, ::testing::Contains("divergence-no-bound"));
  // With only finiteness to hold, the background passes too.
  EXPECT_THAT(rules, ::testing::Contains("null-passes"));
  // A flip-mean bound is not a numeric bound on values.
  finite_only.bounds.push_back({Metric::flip_mean, 0.001, 3});
  test.expectations[static_cast<size_t>(Precision::rgba8)] = finite_only;
  EXPECT_THAT(rules_of(lint_test(test, "t", reference, options, flip)), ::testing::Contains("divergence-no-bound"));
  // stored-max-abs is.
  finite_only.bounds = {{Metric::stored_max_abs, 0.004, 3}};
  test.expectations[static_cast<size_t>(Precision::rgba8)] = finite_only;
  EXPECT_TRUE(rules_of(lint_test(test, "t", reference, options, flip)).empty());
}

TEST_F(CorpusLintTest, ReportsADivergenceThatDoesNotDivergeAndFailsItWhenStrict) {
  // The ramp is inside [0, 1]: rgba8 holds it to half a level, so "clamped" loses nothing in the final values.
  testfile::Expectation diverging = bounded(Metric::stored_max_abs, 0.004);
  diverging.divergence = "values outside [0,1] are clamped";
  testfile::TestFile test = with_expectation(bounded(Metric::max_abs, 0.01));
  test.expectations[static_cast<size_t>(Precision::rgba8)] = diverging;
  auto findings = lint_test(test, "t", ramp(), options, flip);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].rule, "divergence-does-not-diverge");
  EXPECT_FALSE(findings[0].is_error);
  options.strict = true;
  findings = lint_test(test, "t", ramp(), options, flip);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_TRUE(findings[0].is_error);
  // A value rgba8 clamps makes it diverge: 1.5 is stored as 1.
  image::Image beyond = ramp();
  beyond.at(7, 7).r = 1.5f;
  EXPECT_TRUE(lint_test(test, "t", beyond, options, flip).empty());
  // At fp32 a NaN is stored as NaN, but isl's fragment-colour clamp turns it into 0: an isl test with a NaN in
  // its reference diverges there, an isl+ one does not.
  testfile::Expectation nan_diverging = bounded(Metric::stored_max_abs, 1e-6);
  nan_diverging.divergence = "isl's fragment-colour clamp turns NaN into 0";
  test.expectations[static_cast<size_t>(Precision::fp32)] = nan_diverging;
  image::Image with_nan = beyond;
  with_nan.at(3, 3).g = std::nanf("");
  auto fp32_rules = [&] {
    std::vector<std::string> rules;
    for (const Finding& finding : lint_test(test, "t", with_nan, options, flip))
      if (finding.precision == Precision::fp32) rules.push_back(finding.rule);
    return rules;
  };
  EXPECT_TRUE(fp32_rules().empty());
  test.dialect = "isl+";
  EXPECT_EQ(fp32_rules(), std::vector<std::string>{"divergence-does-not-diverge"});
}

TEST_F(CorpusLintTest, TrivialReferencesNeedTheirReason) {
  testfile::TestFile test = with_expectation(bounded(Metric::max_abs, 0.01));
  // One colour everywhere, and one colour on the background (a constant on a sphere).
  image::Image flat(8, 8, {0.75f, 0.5f, 0.25f, 1});
  image::Image on_background(8, 8, {0, 0, 0, 0});
  for (int x = 2; x < 6; ++x) on_background.at(x, 4) = {0.75f, 0.5f, 0.25f, 1};
  for (const image::Image* reference : {&flat, &on_background}) {
    EXPECT_TRUE(describe_reference(*reference).trivial);
    auto rules = rules_of(lint_test(test, "t", *reference, options, flip));
    EXPECT_THAT(rules, ::testing::Contains("trivial"));
  }
  // Variation below one rgba8 level is still one colour.
  image::Image nearly = flat;
  nearly.at(1, 1).r = 0.75f + 0.9f / 255;
  EXPECT_TRUE(describe_reference(nearly).trivial);
  nearly.at(1, 1).r = 0.75f + 1.1f / 255;
  EXPECT_FALSE(describe_reference(nearly).trivial);
  // With the reason it passes, judged against its largest magnitude (A = 1): 0.01 < 1.
  test.constant = "a folded constant is the point";
  EXPECT_TRUE(lint_test(test, "t", flat, options, flip).empty());
  // ... and a bound of 1 against a constant of largest magnitude 1 is reported.
  test.expectations.fill(bounded(Metric::max_abs, 1));
  EXPECT_THAT(rules_of(lint_test(test, "t", flat, options, flip)), ::testing::Contains("bound-above-signal"));
  // A reason on a varying reference is stale.
  test.expectations.fill(bounded(Metric::max_abs, 0.01));
  EXPECT_THAT(rules_of(lint_test(test, "t", ramp(), options, flip)), ::testing::Contains("stale-constant"));
}

TEST_F(CorpusLintTest, TheBackgroundAloneIsAnEmptyReference) {
  ReferenceShape shape = describe_reference(image::Image(4, 4, {0, 0, 0, 0}));
  EXPECT_EQ(shape.covered, 0);
  EXPECT_TRUE(shape.trivial);
  auto findings =
      lint_test(with_expectation(bounded(Metric::max_abs, 0.01)), "t", image::Image(4, 4, {0, 0, 0, 0}), options, flip);
  EXPECT_THAT(findings.front().message, HasSubstr("the background alone"));
}

TEST_F(CorpusLintTest, ASmokeExpectationIsAcceptedWithItsReasonAndReported) {
  // A divergence with only finiteness: a blank image meets it and no value is bounded (two errors) until the
  // precision says `smoke:`; then one notice quotes the reason and no error remains.
  testfile::Expectation finite_only = finite_only_divergence("chaotic iteration");
  auto [test, reference] = diverging_at_rgba8(finite_only);
  auto findings = lint_test(test, "t", reference, options, flip);
  accept_smoke(test, "t", findings);
  EXPECT_THAT(rules_of(findings), ::testing::Contains("null-passes"));  // no smoke key: nothing accepted
  finite_only.smoke = "escape counts flip at the set's boundary; the orbit test bounds the arithmetic";
  test.expectations[static_cast<size_t>(Precision::rgba8)] = finite_only;
  findings = lint_test(test, "t", reference, options, flip);
  accept_smoke(test, "t", findings);
  EXPECT_TRUE(rules_of(findings).empty());
  ASSERT_EQ(rules_of(findings, false), std::vector<std::string>{"smoke"});
  EXPECT_FALSE(findings.front().is_error);
  EXPECT_THAT(findings.front().message, HasSubstr("the orbit test bounds the arithmetic"));
  // A smoke expectation that has force after all (a bound a blank image fails) is stale: an error.
  finite_only.bounds = {{Metric::stored_max_abs, 0.004, 3}};
  test.expectations[static_cast<size_t>(Precision::rgba8)] = finite_only;
  findings = lint_test(test, "t", reference, options, flip);
  accept_smoke(test, "t", findings);
  EXPECT_EQ(rules_of(findings), std::vector<std::string>{"stale-smoke"});
}

}  // namespace
}  // namespace mpshade::conformance::lint
