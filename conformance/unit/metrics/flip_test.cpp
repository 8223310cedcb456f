// LDR-FLIP end to end: identical images, hand-derived constant-colour pairs, the colour and feature terms,
// a one-pixel shift, a single bright dot and a general pair, against values derived independently.
//
// Values marked "oracle" come from flip_oracle.py (beside this file): LDR-FLIP written again from the
// published formulas in pure Python, in double precision, with non-separable 2-D kernels; it shares no
// code with conformance/metrics. Run it to re-derive them.
#include "conformance/metrics/flip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "conformance/metrics/flip_color.h"
#include "conformance/metrics/statistics.h"
#include "conformance/unit/metrics/test_images.h"

namespace mpshade::metrics {
namespace {

using testing::constant_image;
using testing::lcg_image;

// A linear-grey step across columns: `low` left of `edge_column`, `high` from it on.
image::Image step_image(int width, int height, int edge_column, float low, float high) {
  image::Image result(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float value = x >= edge_column ? high : low;
      result.at(x, y) = {value, value, value, 1};
    }
  }
  return result;
}

TEST(LdrFlip, IdenticalImagesGiveZeroEverywhere) {
  const image::Image picture = lcg_image(40, 30, 5, 1.0);
  const Plane map = ldr_flip(picture, picture);
  for (float value : map.values) ASSERT_EQ(value, 0.0f);
  const ErrorStatistics statistics = summarize(map);
  EXPECT_EQ(statistics.mean, 0.0);
  EXPECT_EQ(statistics.max, 0.0);
  EXPECT_EQ(statistics.weighted_median, 0.0);
}

TEST(LdrFlip, ColourTermRemapsAgainstCmax) {
  // cmax = HyAB(Hunt(Lab(green)), Hunt(Lab(blue)))^0.7; the remap is linear from 0 to pt = 0.95 at pc·cmax
  // and from there linear to 1 at cmax.
  const double cmax = flip_color::maximum_colour_difference(0.7);
  EXPECT_EQ(flip_colour_term(0.0), 0.0);
  EXPECT_NEAR(flip_colour_term(std::pow(0.4 * cmax, 1 / 0.7)), 0.95, 1e-12);
  EXPECT_NEAR(flip_colour_term(std::pow(cmax, 1 / 0.7)), 1.0, 1e-12);
  EXPECT_NEAR(flip_colour_term(std::pow(0.2 * cmax, 1 / 0.7)), 0.475, 1e-12);  // half way up the first segment
  EXPECT_NEAR(flip_colour_term(std::pow(0.7 * cmax, 1 / 0.7)), 0.975, 1e-12);  // half way up the second
}

TEST(LdrFlip, FeatureTermIsTheRootOfTheLargerDifference) {
  // max(|0.5 − 0.1|, |0 − 0|) = 0.4; (0.4/√2)^0.5 = 0.2828427^0.5 = 0.5318296.
  EXPECT_NEAR(flip_feature_term(0.5, 0.1, 0.0, 0.0), 0.5318296, 1e-7);
  EXPECT_NEAR(flip_feature_term(0.0, 0.0, 0.2, 0.6), 0.5318296, 1e-7);
  EXPECT_EQ(flip_feature_term(0.3, 0.3, 0.7, 0.7), 0.0);
}

TEST(LdrFlip, ConstantGreysGiveTheRemappedColourTerm) {
  // Constant images have no edges or points (the derivative kernels sum to 0) and the normalised CSF leaves
  // them unchanged, so FLIP = ΔE_c^(1−0) = ΔE_c at every pixel. By hand:
  //   L(0.5)  = 116·0.5^(1/3)  − 16 = 76.069261,  L(0.25) = 116·0.25^(1/3) − 16 = 57.075421, a = b = 0;
  //   HyAB = 18.993840; HyAB^0.7 = 7.852880; cmax = 41.276098 (flip_color_test), pc·cmax = 16.510439;
  //   7.852880 < 16.510439, so ΔE_c = 0.95 · 7.852880 / 16.510439 = 0.451850.
  const Plane map = ldr_flip(constant_image(24, 16, 0.5f, 0.5f, 0.5f), constant_image(24, 16, 0.25f, 0.25f, 0.25f));
  for (double value : map.values) ASSERT_NEAR(value, 0.4518496, 1e-6);
  const ErrorStatistics statistics = summarize(map);
  EXPECT_NEAR(statistics.mean, 0.4518496, 1e-6);
  EXPECT_NEAR(statistics.weighted_median, 0.4518496, 1e-6);
  EXPECT_NEAR(statistics.min, statistics.max, 1e-6);
}

TEST(LdrFlip, ConstantRedAgainstBlueIsAboveTheKnee) {
  // Lab red (53.2408, 80.0925, 67.2032) → Hunt (53.2408, 42.6419, 35.7795); Hunt blue (32.2970, 25.5752,
  // −34.8356); HyAB = 20.9438 + √(17.0668² + 70.6151²) = 93.5920; ^0.7 = 23.9810 > 16.5104, so
  // ΔE_c = 0.95 + (23.9810 − 16.5104)/(41.2761 − 16.5104)·0.05 = 0.965083 (the oracle, unrounded: 0.965079).
  const Plane map = ldr_flip(constant_image(16, 16, 1, 0, 0), constant_image(16, 16, 0, 0, 1));
  for (double value : map.values) ASSERT_NEAR(value, 0.965079023, 1e-6);
}

TEST(LdrFlip, ConstantImagesDoNotDependOnPixelsPerDegree) {
  const image::Image a = constant_image(12, 12, 0.5f, 0.5f, 0.5f), b = constant_image(12, 12, 0.25f, 0.25f, 0.25f);
  EXPECT_NEAR(ldr_flip(a, b, 10.0).values[0], 0.4518496, 1e-6);
  EXPECT_NEAR(ldr_flip(a, b, 200.0).values[0], 0.4518496, 1e-6);
}

TEST(LdrFlip, OnePixelShiftMatchesTheOracleAndStaysLocal) {
  // 32 × 6, grey 0.2 → 0.8 at column 16 (REF) and 17 (TEST). Oracle values of every column of row 3.
  const double oracle[32] = {0,        0,        0,        0,        0,        0,        0,        0,
                             0,        0.000001, 0.000059, 0.001273, 0.015381, 0.087191, 0.257590, 0.474633,
                             0.371357, 0.367855, 0.170290, 0.055891, 0.009662, 0.000778, 0.000035, 0.000001,
                             0,        0,        0,        0,        0,        0,        0,        0};
  const image::Image reference = step_image(32, 6, 16, 0.2f, 0.8f), test = step_image(32, 6, 17, 0.2f, 0.8f);
  const Plane map = ldr_flip(reference, test);
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 32; ++x) ASSERT_NEAR(map.at(x, y), oracle[x], 1e-6) << x << "," << y;
  }
  // Farther than the widest kernel radius (10) from both edges, nothing differs at all.
  for (int x : {0, 5, 28, 31}) EXPECT_EQ(map.at(x, 3), 0.0f) << x;
  EXPECT_NEAR(summarize(map).mean, 0.056624900, 1e-7);  // oracle
}

TEST(LdrFlip, SingleBrightDotIsSeenThroughThePointTerm) {
  // A white pixel on black: the CSF spreads its colour difference thin, but the point detector fires, so
  // FLIP at the dot is far above the colour term alone (oracle).
  const image::Image black = constant_image(21, 21, 0, 0, 0);
  image::Image dot = black;
  dot.at(10, 10) = {1, 1, 1, 1};
  const Plane map = ldr_flip(black, dot);
  EXPECT_NEAR(map.at(10, 10), 0.864906476, 1e-7);
  EXPECT_NEAR(map.at(11, 10), 0.763490710, 1e-7);
  EXPECT_NEAR(map.at(13, 10), 0.133710977, 1e-7);
  EXPECT_NEAR(map.at(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(summarize(map).mean, 0.032452553, 1e-8);
  // Rotating the picture by 90° rotates the map (the edge and point detectors are isotropic in x and y).
  EXPECT_NEAR(map.at(10, 13), map.at(13, 10), 1e-6);
  EXPECT_NEAR(map.at(7, 10), map.at(13, 10), 1e-6);
}

TEST(LdrFlip, GeneralPairAgreesWithTheOracle) {
  // 16 × 16 LCG colours (seed 7) against a copy perturbed by ±0.1 (seed 11), clamped to [0,1].
  const image::Image reference = lcg_image(16, 16, 7, 1.0);
  const image::Image noise = lcg_image(16, 16, 11, 0.2);
  image::Image test = reference;
  for (std::size_t i = 0; i < test.pixel_count(); ++i) {
    image::Rgba& pixel = test.pixels()[i];
    const image::Rgba& delta = noise.pixels()[i];
    pixel.r = std::clamp(pixel.r + delta.r - 0.1f, 0.0f, 1.0f);
    pixel.g = std::clamp(pixel.g + delta.g - 0.1f, 0.0f, 1.0f);
    pixel.b = std::clamp(pixel.b + delta.b - 0.1f, 0.0f, 1.0f);
  }
  const Plane map = ldr_flip(reference, test);
  // The issue asks for 1e-3 in the mean against the reference implementation; the two definitions agree
  // to about 2e-8 (the published inverse matrix against the oracle's exact one).
  EXPECT_NEAR(summarize(map).mean, 0.122101278, 1e-7);
  EXPECT_NEAR(map.at(5, 9), 0.123421317, 1e-7);
}

TEST(LdrFlip, IsSymmetricInItsInputs) {
  // Every LDR-FLIP stage is symmetric (HyAB, |Δedge|, |Δpoint|), so swapping REF and TEST changes nothing.
  const image::Image a = lcg_image(20, 20, 1, 1.0), b = lcg_image(20, 20, 2, 1.0);
  const Plane forward = ldr_flip(a, b), backward = ldr_flip(b, a);
  for (std::size_t i = 0; i < forward.values.size(); ++i) ASSERT_DOUBLE_EQ(forward.values[i], backward.values[i]);
}

TEST(LdrFlip, ImagesSmallerThanTheKernelsUseClampedBorders) {
  // 1 × 1 and 1 × 5 images: every tap reads a clamped pixel, so a constant pair still gives ΔE_c exactly.
  EXPECT_NEAR(ldr_flip(constant_image(1, 1, 0.5f, 0.5f, 0.5f), constant_image(1, 1, 0.25f, 0.25f, 0.25f)).values[0],
              0.4518496, 1e-6);
  const Plane column = ldr_flip(constant_image(1, 5, 0.5f, 0.5f, 0.5f), constant_image(1, 5, 0.25f, 0.25f, 0.25f));
  for (double value : column.values) EXPECT_NEAR(value, 0.4518496, 1e-6);
}

TEST(FlipEvaluator, ReusedBuffersGiveTheSameMapsAcrossPairsAndSizes) {
  const image::Image a = lcg_image(20, 12, 1, 1.0), b = lcg_image(20, 12, 2, 1.0);
  const image::Image c = lcg_image(7, 9, 3, 1.0), d = lcg_image(7, 9, 4, 1.0);
  const Plane first = ldr_flip(a, b);
  FlipEvaluator evaluator;
  EXPECT_EQ(evaluator.ldr(a, b).values, first.values);
  EXPECT_EQ(evaluator.ldr(c, d).values, ldr_flip(c, d).values);  // a different size in between
  EXPECT_EQ(evaluator.ldr(a, b).values, first.values);
  EXPECT_EQ(evaluator.ldr(a, a).values, std::vector<double>(a.pixel_count(), 0.0));
}

TEST(LdrFlip, DisplayLinearClampsSceneLinearValues) {
  // The shipped display transform clamps to [0,1] before the sRGB encoding; decoding returns the clamped value.
  image::Image scene(2, 2);
  scene.at(0, 0) = {2.0f, -1.0f, 0.5f, 1};
  scene.at(1, 0) = {std::nanf(""), 0.25f, 1.0f, 1};
  const image::Image display = display_linear(scene);
  EXPECT_NEAR(display.at(0, 0).r, 1.0f, 1e-5);
  EXPECT_NEAR(display.at(0, 0).g, 0.0f, 1e-6);
  EXPECT_NEAR(display.at(0, 0).b, 0.5f, 1e-4);
  EXPECT_NEAR(display.at(1, 0).g, 0.25f, 1e-4);
}

}  // namespace
}  // namespace mpshade::metrics
