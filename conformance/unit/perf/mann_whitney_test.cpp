// The Mann-Whitney U test against values derived by hand (each derivation in its comment) and one published
// example (scipy.stats.mannwhitneyu's documentation).
#include "perf/mann_whitney.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mpshade::perf {
namespace {

// scipy.stats.mannwhitneyu documentation (scipy 1.7+, "Examples"; the data from Conover, Practical
// Nonparametric Statistics): ages of males [19, 22, 16, 29, 24] and females [20, 11, 17, 12]; U1 = 17,
// exact two-sided p = 0.1111111111111111, asymptotic (continuity-corrected) p = 0.11134688653314041.
// By hand: in the combined order 11 12 16 17 19 20 22 24 29 the males hold ranks 3, 5, 7, 8, 9, so
// R1 = 32 and U1 = 32 − 5·6/2 = 17, U2 = 20 − 17 = 3. P(U ≤ 3) counts the partitions of 0…3 into at most 4
// parts of at most 5: 1 + 1 + 2 + 3 = 7 of C(9, 4) = 126, so p = 2 · 7/126 = 1/9. Normal: mean 10, variance
// 5·4·10/12, z = (|17 − 10| − ½)/√16.667 = 1.59217, p = erfc(z/√2) = 0.1113469.
TEST(MannWhitney, PublishedExampleExactAndNormal) {
  const std::vector<double> males = {19, 22, 16, 29, 24}, females = {20, 11, 17, 12};
  MannWhitneyResult exact = mann_whitney_u(males, females, true);
  EXPECT_DOUBLE_EQ(exact.u_first, 17);
  EXPECT_DOUBLE_EQ(exact.u_second, 3);
  EXPECT_NEAR(exact.p_value, 1.0 / 9.0, 1e-12);
  MannWhitneyResult normal = mann_whitney_u(males, females, false);
  EXPECT_NEAR(normal.p_value, 0.11134688653314041, 1e-12);
  // The default picks the exact distribution for 9 values.
  EXPECT_TRUE(mann_whitney_u(males, females).exact);
}

// Nine against nine, completely separated: U = 0 is the single most extreme of C(18, 9) = 48620 equally likely
// rank sets on each side, so p = 2/48620 = 4.1135e-5. This is the smallest p a 9-repetition benchmark can give.
TEST(MannWhitney, CompleteSeparationOfNineAgainstNine) {
  std::vector<double> fast, slow;
  for (int i = 0; i < 9; ++i) {
    fast.push_back(1.0 + 0.01 * i);
    slow.push_back(2.0 + 0.01 * i);
  }
  MannWhitneyResult result = mann_whitney_u(fast, slow);
  EXPECT_DOUBLE_EQ(result.u_first, 0);
  EXPECT_DOUBLE_EQ(result.u_second, 81);
  EXPECT_NEAR(result.p_value, 2.0 / 48620.0, 1e-15);
  // Swapping the samples swaps U and keeps p.
  EXPECT_NEAR(mann_whitney_u(slow, fast).p_value, 2.0 / 48620.0, 1e-15);
}

// Three against three: U takes 0…9 with counts 1 1 2 3 3 3 3 2 1 1 over the C(6, 3) = 20 rank sets (the
// partitions of u into at most 3 parts of at most 3). x = {1, 2, 4} holds ranks 1, 2, 4: U = 7 − 6 = 1, so
// P(U ≤ 1) = 2/20 and p = 0.2; x = {1, 3, 5} holds ranks 1, 3, 5: U = 3, P(U ≤ 3) = 7/20, p = 0.7.
TEST(MannWhitney, ThreeAgainstThreeByEnumeration) {
  EXPECT_NEAR(mann_whitney_u({1, 2, 4}, {3, 5, 6}).p_value, 0.2, 1e-12);
  EXPECT_NEAR(mann_whitney_u({1, 3, 5}, {2, 4, 6}).p_value, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(mann_whitney_u({1, 3, 5}, {2, 4, 6}).u_first, 3);
}

// Ties in the exact distribution: values 1 1 2 2 3 3 have mid-ranks 1.5 1.5 3.5 3.5 5.5 5.5. x = {1, 1, 2}
// sums 6.5 (U = 0.5). Choosing a, b, c values from the three pairs (a + b + c = 3) in C(2,a)C(2,b)C(2,c) ways
// gives rank sum 1.5a + 3.5b + 5.5c; the least is 6.5 (a = 2, b = 1: 2 ways of 20), so p = 2 · 2/20 = 0.2.
TEST(MannWhitney, TiesUseMidRanksInTheExactDistribution) {
  MannWhitneyResult result = mann_whitney_u({1, 1, 2}, {2, 3, 3});
  EXPECT_DOUBLE_EQ(result.u_first, 0.5);
  EXPECT_NEAR(result.p_value, 0.2, 1e-12);
}

// The normal approximation's tie correction: ten 1s against ten 2s. U = 0; the two tie groups of 10 give
// Σ(t³ − t) = 1980, variance = 100/12 · (21 − 1980/380) = 131.5789, z = (50 − ½)/√131.5789 = 4.315310,
// p = erfc(z/√2) = 1.59379e-5. Without the correction the variance would be 175 and p 1.8e-4.
TEST(MannWhitney, NormalApproximationCorrectsForTies) {
  std::vector<double> ones(10, 1.0), twos(10, 2.0);
  MannWhitneyResult result = mann_whitney_u(ones, twos, false);
  EXPECT_FALSE(result.exact);
  EXPECT_NEAR(result.p_value, 1.5937911688066275e-05, 1e-12);
}

TEST(MannWhitney, AllEqualValuesGivePOne) {
  std::vector<double> same(9, 3.5);
  EXPECT_DOUBLE_EQ(mann_whitney_u(same, same, true).p_value, 1.0);
  EXPECT_DOUBLE_EQ(mann_whitney_u(same, same, false).p_value, 1.0);
}

// Beyond mann_whitney_exact_limit values the normal approximation is used; for interleaved samples of 30 it
// stays within 0.01 of the exact p (the approximation's error at this size is of order 1/n).
TEST(MannWhitney, LargeSamplesUseTheNormalApproximation) {
  std::vector<double> a, b;
  for (int i = 0; i < 30; ++i) {
    a.push_back(2.0 * i);
    b.push_back(2.0 * i + (i % 3 == 0 ? 3.0 : 1.0));
  }
  MannWhitneyResult normal = mann_whitney_u(a, b);
  EXPECT_FALSE(normal.exact);
  EXPECT_NEAR(normal.p_value, mann_whitney_u(a, b, true).p_value, 0.01);
}

TEST(MannWhitney, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median_of({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, 2}), 2.5);
}

}  // namespace
}  // namespace mpshade::perf
