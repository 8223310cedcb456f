// FLIP's filter kernels: sizes, values and normalisation, each derived by hand from the published formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "conformance/metrics/flip.h"

namespace mpshade::metrics {
namespace {

double sum(const std::vector<double>& kernel) {
  double total = 0;
  for (double weight : kernel) total += weight;
  return total;
}

TEST(CsfFilters, RadiusComesFromTheWidestGaussian) {
  // r = ⌈3·√(0.04 / (2π²))·ppd⌉: at 67.0206 ppd, 3·0.0450158·67.0206 = 9.0510 → 10; at 10 ppd, 1.3505 → 2.
  EXPECT_EQ(csf_filters(default_pixels_per_degree).radius, 10);
  EXPECT_EQ(csf_filters(10.0).radius, 2);
  EXPECT_NEAR(default_pixels_per_degree, 67.02064328, 1e-8);
}

TEST(CsfFilters, EachChannelKernelSumsToOneOverTheSquare) {
  const CsfFilters filters = csf_filters(default_pixels_per_degree);
  ASSERT_EQ(filters.channel_terms[0].size(), 1u);  // a2 = 0 for Y and Cx: one Gaussian
  ASSERT_EQ(filters.channel_terms[1].size(), 1u);
  ASSERT_EQ(filters.channel_terms[2].size(), 2u);  // Cz: two Gaussians
  for (const auto& terms : filters.channel_terms) {
    double total = 0;
    for (const CsfTerm& term : terms) {
      EXPECT_EQ(term.kernel.size(), 21u);
      total += sum(term.kernel) * sum(term.kernel);  // the 2-D term is kernel ⊗ kernel
    }
    EXPECT_NEAR(total, 1.0, 1e-6);
  }
}

TEST(CsfFilters, GaussianFalloffMatchesTheFormula) {
  // Neighbouring taps of exp(−π²(i/ppd)²/b) at i = 0, 1: exp(−π²/(67.0206²·0.0047)) = exp(−0.467504) = 0.626565.
  const CsfFilters filters = csf_filters(default_pixels_per_degree);
  const std::vector<double>& y_kernel = filters.channel_terms[0][0].kernel;
  EXPECT_NEAR(y_kernel[11] / y_kernel[10], 0.6265646, 1e-6);
  EXPECT_FLOAT_EQ(y_kernel[9], y_kernel[11]);  // symmetric
}

TEST(CsfFilters, CzTermsAreWeightedByAmplitudeTimesRootPiOverB) {
  // Centre taps squared are the 2-D centre values: their ratio is (34.1·√(π/0.04)) / (13.5·√(π/0.025))
  // = 34.1·0.158114 / (13.5·0.2) = 1.996920.
  const CsfFilters filters = csf_filters(default_pixels_per_degree);
  const double first = filters.channel_terms[2][0].kernel[10], second = filters.channel_terms[2][1].kernel[10];
  EXPECT_NEAR(static_cast<double>(first) * first / (static_cast<double>(second) * second), 1.9969198, 1e-5);
}

TEST(FeatureKernels, SigmaAndRadius) {
  // σ = 0.5·0.082·67.0206 = 2.74785, r = ⌈3σ⌉ = ⌈8.2435⌉ = 9.
  EXPECT_EQ(feature_kernels(default_pixels_per_degree).radius, 9);
  EXPECT_EQ(feature_kernels(default_pixels_per_degree).gaussian.size(), 19u);
}

TEST(FeatureKernels, ValuesAtSigmaOne) {
  // ppd = 1/0.041 makes σ = 1 and r = 3. Gaussian exp(−x²/2) at x = 0..3: 1, 0.606531, 0.135335, 0.011109;
  // the 7-tap sum 1 + 2·(0.606531 + 0.135335 + 0.011109) = 2.505950 normalises them to 0.399050, 0.242036,
  // 0.054006, 0.004433.
  const FeatureKernels kernels = feature_kernels(1.0 / 0.041);
  ASSERT_EQ(kernels.radius, 3);
  const double gaussian[7] = {0.004433048, 0.054005583, 0.242036229, 0.399050280,
                              0.242036229, 0.054005583, 0.004433048};
  // −x·g: positive half 3·0.011109 + 2·0.135335 + 0.606531 = 0.910529, so −1 → 0.606531/0.910529 = 0.666131.
  const double first[7] = {0.036601820, 0.297267632, 0.666130548, 0.0, -0.666130548, -0.297267632, -0.036601820};
  // (x² − 1)·g: negative part is only x = 0 (−1 → −1); positive 2·(3·0.135335 + 8·0.011109) = 0.989756.
  const double second[7] = {0.089791832, 0.410208168, 0.0, -1.0, 0.0, 0.410208168, 0.089791832};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(kernels.gaussian[i], gaussian[i], 1e-7) << i;
    EXPECT_NEAR(kernels.first_derivative[i], first[i], 1e-7) << i;
    EXPECT_NEAR(kernels.second_derivative[i], second[i], 1e-7) << i;
  }
}

TEST(FeatureKernels, DerivativesHaveUnitPositiveAndNegativeMass) {
  const FeatureKernels kernels = feature_kernels(default_pixels_per_degree);
  for (const auto* kernel : {&kernels.first_derivative, &kernels.second_derivative}) {
    double positive = 0, negative = 0;
    for (double weight : *kernel) (weight > 0 ? positive : negative) += weight;
    EXPECT_NEAR(positive, 1.0, 1e-6);
    EXPECT_NEAR(negative, -1.0, 1e-6);
  }
  EXPECT_NEAR(sum(kernels.gaussian), 1.0, 1e-6);
}

}  // namespace
}  // namespace mpshade::metrics
