// HDR-FLIP: the tone mapper, the exposure range taken from REF, identical images, agreement with the
// independent oracle (flip_oracle.py, see flip_test.cpp), and what swapping REF and TEST does.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/statistics.h"
#include "conformance/unit/metrics/test_images.h"

namespace mpshade::metrics {
namespace {

using testing::constant_image;
using testing::lcg_image;

// The oracle's HDR pair: 12 × 12 LCG colours in [0, 8) (seed 3); TEST is REF × 1.1 with a 20.0 white
// pixel at (6, 6).
std::pair<image::Image, image::Image> oracle_pair() {
  image::Image reference = lcg_image(12, 12, 3, 8.0);
  image::Image test = reference;
  for (image::Rgba& pixel : test.pixels()) {
    pixel.r = static_cast<float>(pixel.r * 1.1), pixel.g = static_cast<float>(pixel.g * 1.1);
    pixel.b = static_cast<float>(pixel.b * 1.1);
  }
  test.at(6, 6) = {20, 20, 20, 1};
  return {reference, test};
}

TEST(AcesToneMap, ValuesFromTheRationalFit) {
  // (k0 + k1)/(k3 + k4 + k5) at x = 1 with k = (0.36·2.51, 0.6·0.03, 0, 0.36·2.43, 0.6·0.59, 0.14):
  // (0.9036 + 0.018)/(0.8748 + 0.354 + 0.14) = 0.9216/1.3688 = 0.673290.
  EXPECT_NEAR(aces_tone_map(1.0), 0.6732905, 1e-7);
  EXPECT_EQ(aces_tone_map(0.0), 0.0);
  EXPECT_EQ(aces_tone_map(1e6), 1.0);  // the fit tends to 0.9036/0.8748 > 1: clamped
  EXPECT_EQ(aces_tone_map(std::numeric_limits<double>::infinity()), 1.0);
  // x_target solves T(x) = 0.85: (0.9036 − 0.85·0.8748)x² + (0.018 − 0.85·0.354)x − 0.85·0.14 = 0,
  // i.e. 0.16002x² − 0.2829x − 0.119 = 0, x = (0.2829 + √(0.08003 + 0.07617))/0.32004 = 2.118872.
  EXPECT_NEAR(aces_tone_map(2.118872324), 0.85, 1e-9);
}

TEST(HdrExposureRange, ComesFromTheMaximumAndMedianLuminanceOfReference) {
  // A 4 × 1 grey reference 0.5, 1, 2, 4: max luminance 4, median (1 + 2)/2 = 1.5;
  // start = log2(2.118872/4) = −0.916724, stop = log2(2.118872/1.5) = 0.498313, count = max(2, ⌈1.415⌉) = 2.
  image::Image reference(4, 1);
  const float greys[4] = {0.5f, 1, 2, 4};
  for (int x = 0; x < 4; ++x) reference.at(x, 0) = {greys[x], greys[x], greys[x], 1};
  const ExposureRange range = hdr_exposure_range(reference);
  EXPECT_NEAR(range.start, std::log2(2.118872324 / 4.0), 1e-8);
  EXPECT_NEAR(range.stop, std::log2(2.118872324 / 1.5), 1e-8);
  EXPECT_EQ(range.count, 2);
}

TEST(HdrExposureRange, CountIsTheCeilingOfTheStops) {
  // Greys 0.02 (×3) and 8: median 0.02, max 8: stop − start = log2(8 / 0.02) = log2(400) = 8.644 → 9 exposures.
  image::Image reference(4, 1, {0.02f, 0.02f, 0.02f, 1});
  reference.at(3, 0) = {8, 8, 8, 1};
  const ExposureRange range = hdr_exposure_range(reference);
  EXPECT_NEAR(range.stop - range.start, std::log2(400.0), 1e-6);
  EXPECT_EQ(range.count, 9);
}

TEST(HdrExposureRange, SettableAndDefinedForBlackAndMostlyBlackReferences) {
  HdrFlipOptions options;
  options.start_exposure = -3.0, options.stop_exposure = 1.0, options.exposure_count = 5;
  const ExposureRange set = hdr_exposure_range(constant_image(4, 4, 1, 1, 1), options);
  EXPECT_EQ(set.start, -3.0);
  EXPECT_EQ(set.stop, 1.0);
  EXPECT_EQ(set.count, 5);
  // All black: no luminance to expose for; start = stop = 0 as in the reference implementation.
  const ExposureRange black = hdr_exposure_range(constant_image(4, 4, 0, 0, 0));
  EXPECT_EQ(black.start, 0.0);
  EXPECT_EQ(black.stop, 0.0);
  EXPECT_EQ(black.count, 2);
  // Three black pixels and one of luminance 1: the median of the lit pixels (1) replaces the zero median.
  image::Image mostly_black = constant_image(4, 1, 0, 0, 0);
  mostly_black.at(2, 0) = {1, 1, 1, 1};
  const ExposureRange lit = hdr_exposure_range(mostly_black);
  EXPECT_NEAR(lit.start, std::log2(2.118872324), 1e-8);
  EXPECT_NEAR(lit.stop, lit.start, 1e-12);
}

TEST(HdrFlip, IdenticalImagesGiveZeroEverywhere) {
  const image::Image picture = lcg_image(24, 24, 9, 16.0);
  const HdrFlipResult result = hdr_flip(picture, picture);
  for (float value : result.map.values) ASSERT_EQ(value, 0.0f);
}

TEST(HdrFlip, AgreesWithTheOracle) {
  const auto [reference, test] = oracle_pair();
  const HdrFlipResult result = hdr_flip(reference, test);
  EXPECT_NEAR(result.exposures.start, -1.820320413885, 1e-6);
  EXPECT_NEAR(result.exposures.stop, -0.790768631297, 1e-6);
  EXPECT_EQ(result.exposures.count, 2);
  EXPECT_NEAR(summarize(result.map).mean, 0.093851344, 1e-6);
}

TEST(HdrFlip, SwappingChangesTheExposuresBecauseTheyComeFromReference) {
  const auto [reference, test] = oracle_pair();
  const HdrFlipResult swapped = hdr_flip(test, reference);
  // TEST (now REF) is brighter and has the 20.0 pixel: start −3.238631, stop −0.928272, 3 exposures (oracle).
  EXPECT_NEAR(swapped.exposures.start, -3.238631436436, 1e-6);
  EXPECT_NEAR(swapped.exposures.stop, -0.928272155047, 1e-6);
  EXPECT_EQ(swapped.exposures.count, 3);
  EXPECT_NEAR(summarize(swapped.map).mean, 0.135478918, 1e-6);
  // With the exposures fixed, HDR-FLIP is as symmetric as LDR-FLIP.
  HdrFlipOptions fixed;
  fixed.start_exposure = -2.0, fixed.stop_exposure = 0.0, fixed.exposure_count = 3;
  const Plane forward = hdr_flip(reference, test, fixed).map, backward = hdr_flip(test, reference, fixed).map;
  for (std::size_t i = 0; i < forward.values.size(); ++i) ASSERT_DOUBLE_EQ(forward.values[i], backward.values[i]);
}

TEST(HdrFlip, IsTheMaximumOverExposuresOfLdrFlip) {
  // One exposure c: HDR-FLIP equals LDR-FLIP of the tone-mapped pair.
  const auto [reference, test] = oracle_pair();
  HdrFlipOptions single;
  single.start_exposure = -1.0, single.stop_exposure = -1.0, single.exposure_count = 1;
  auto tone_mapped = [](image::Image picture) {
    for (image::Rgba& pixel : picture.pixels()) {
      for (float* channel : {&pixel.r, &pixel.g, &pixel.b})
        *channel = static_cast<float>(aces_tone_map(0.5 * *channel));
    }
    return picture;
  };
  const Plane hdr = hdr_flip(reference, test, single).map;
  const Plane ldr = ldr_flip(tone_mapped(reference), tone_mapped(test));
  for (std::size_t i = 0; i < hdr.values.size(); ++i) ASSERT_DOUBLE_EQ(hdr.values[i], ldr.values[i]);
}

TEST(HdrFlip, NonFiniteValuesDoNotPoisonTheMap) {
  image::Image reference = lcg_image(12, 12, 4, 2.0), test = reference;
  test.at(3, 3).r = std::numeric_limits<float>::quiet_NaN();
  test.at(4, 4).g = std::numeric_limits<float>::infinity();
  const HdrFlipResult result = hdr_flip(reference, test);
  for (float value : result.map.values) ASSERT_TRUE(std::isfinite(value));
  EXPECT_GT(result.map.at(4, 4), 0.1f);
}

}  // namespace
}  // namespace mpshade::metrics
