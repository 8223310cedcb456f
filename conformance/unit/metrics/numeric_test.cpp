// Numeric metrics, ULP positions and distances, and the NaN/Inf census, on hand-made images.
#include "conformance/metrics/numeric.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "conformance/unit/metrics/test_images.h"

namespace mpshade::metrics {
namespace {

constexpr float nan_value = std::numeric_limits<float>::quiet_NaN();
constexpr float inf_value = std::numeric_limits<float>::infinity();

TEST(NumericMetrics, IdenticalImagesGiveZero) {
  const image::Image picture = testing::lcg_image(9, 7, 3, 4.0);
  const NumericMetrics metrics = numeric_metrics(picture, picture);
  EXPECT_EQ(metrics.compared_values, 9u * 7u * 4u);
  EXPECT_EQ(metrics.max_abs, 0.0);
  EXPECT_EQ(metrics.rmse, 0.0);
  EXPECT_EQ(metrics.mean_relative_error, 0.0);
  EXPECT_TRUE(std::isinf(metrics.psnr) && metrics.psnr > 0);
  const UlpMetrics ulp = ulp_metrics(picture, picture, FloatFormat::binary32);
  EXPECT_EQ(ulp.max, 0.0);
  EXPECT_EQ(ulp.mean, 0.0);
}

TEST(NumericMetrics, OneChangedValue) {
  // 2 × 1 pixels, 8 values of 0.5 (alpha 1); TEST has R of pixel (1, 0) at 0.75.
  // max |Δ| = 0.25 at (1, 0) R; mse = 0.0625/8 = 0.0078125; rmse = 0.0883883; psnr = −10·log10(0.0078125)
  // = 21.072100 dB; relative error: 0.25/max(0.5, 0.75) = 1/3 on one value of 8 → 0.0416667; mean abs
  // 0.25/8 = 0.03125.
  const image::Image reference(2, 1, {0.5f, 0.5f, 0.5f, 1.0f});
  image::Image test = reference;
  test.at(1, 0).r = 0.75f;
  const NumericMetrics metrics = numeric_metrics(reference, test);
  EXPECT_DOUBLE_EQ(metrics.max_abs, 0.25);
  EXPECT_EQ(metrics.max_abs_x, 1);
  EXPECT_EQ(metrics.max_abs_y, 0);
  EXPECT_EQ(metrics.max_abs_channel, 0);
  EXPECT_NEAR(metrics.rmse, 0.08838835, 1e-8);
  EXPECT_NEAR(metrics.psnr, 21.0720997, 1e-6);
  EXPECT_NEAR(metrics.mean_relative_error, 1.0 / 24.0, 1e-12);
  EXPECT_DOUBLE_EQ(metrics.mean_abs, 0.03125);
}

// The ordered index of a binary32 value from its bit pattern: +0 → 0, upward by one per representable value.
double ordered_index(float value) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const double magnitude = static_cast<double>(bits & 0x7FFFFFFFu);
  return (bits >> 31) ? -magnitude : magnitude;
}

TEST(UlpPosition, Binary32PositionIsTheOrderedBitPattern) {
  EXPECT_EQ(ulp_position(1.0, FloatFormat::binary32), 1065353216.0);  // 0x3F800000
  EXPECT_EQ(ulp_position(-1.0, FloatFormat::binary32), -1065353216.0);
  EXPECT_EQ(ulp_position(0.0, FloatFormat::binary32), 0.0);
  EXPECT_EQ(ulp_position(std::ldexp(1.0, -149), FloatFormat::binary32), 1.0);  // smallest subnormal
  EXPECT_EQ(ulp_position(std::numeric_limits<float>::max(), FloatFormat::binary32), 2139095039.0);  // 0x7F7FFFFF
  // Every bit pattern of finite floats, sampled with a stride: position = ordered index.
  for (std::uint64_t bits = 0; bits < 0xFFFFFFFFu; bits += std::uint64_t{7919} * 13) {
    const float value = std::bit_cast<float>(static_cast<std::uint32_t>(bits));
    if (!std::isfinite(value)) continue;
    ASSERT_EQ(ulp_position(value, FloatFormat::binary32), ordered_index(value)) << std::hex << bits;
  }
}

// binary16 decoded by its definition: (−1)^s · 2^(e − 15) · (1 + m/1024), subnormal 2^−14 · m/1024.
double decode_binary16(std::uint16_t bits) {
  const int exponent = (bits >> 10) & 0x1F, mantissa = bits & 0x3FF;
  const double magnitude =
      exponent == 0 ? std::ldexp(mantissa / 1024.0, -14) : std::ldexp(1.0 + mantissa / 1024.0, exponent - 15);
  return (bits & 0x8000) ? -magnitude : magnitude;
}

TEST(UlpPosition, Binary16PositionIsTheOrderedBitPatternForEveryFiniteValue) {
  for (std::uint32_t bits = 0; bits < 0x10000; ++bits) {
    if (((bits >> 10) & 0x1F) == 0x1F) continue;  // infinities and NaNs
    const double value = decode_binary16(static_cast<std::uint16_t>(bits));
    const double expected = (bits & 0x8000) ? -static_cast<double>(bits & 0x7FFF) : static_cast<double>(bits);
    ASSERT_EQ(ulp_position(value, FloatFormat::binary16), expected) << std::hex << bits;
  }
  EXPECT_EQ(ulp_position(65504.0, FloatFormat::binary16), 31743.0);  // 0x7BFF, the largest finite
  // Beyond 65504 the binade of 2^16 continues: 31744 + (70000/65536 − 1)·1024 = 31744 + 69.75.
  EXPECT_DOUBLE_EQ(ulp_position(70000.0, FloatFormat::binary16), 31813.75);
  // Between neighbours the position is linear: 1 + 2^−11 is half way from 1 (15360) to 1 + 2^−10.
  EXPECT_DOUBLE_EQ(ulp_position(1.0 + std::ldexp(1.0, -11), FloatFormat::binary16), 15360.5);
}

TEST(UlpMetrics, DistanceCountsRepresentableValuesAcrossBinades) {
  // 1 − 2^−24 is the binary32 value just below 1; 1 + 2^−23 just above: one ULP each.
  image::Image reference(2, 1, {1, 1, 1, 1});
  image::Image test = reference;
  test.at(0, 0).r = std::nextafter(1.0f, 0.0f);
  test.at(1, 0).g = std::nextafter(1.0f, 2.0f);
  const UlpMetrics metrics = ulp_metrics(reference, test, FloatFormat::binary32);
  EXPECT_EQ(metrics.max, 1.0);
  EXPECT_DOUBLE_EQ(metrics.mean, 2.0 / 8.0);
  // Within binary16, 1 + 2^−10 is one ULP above 1 and 1 − 2^−11 one below.
  image::Image half_test = reference;
  half_test.at(0, 0).r = 1.0f + std::ldexp(1.0f, -10);
  half_test.at(1, 0).r = 1.0f - std::ldexp(1.0f, -11);
  EXPECT_EQ(ulp_metrics(reference, half_test, FloatFormat::binary16).max, 1.0);
}

TEST(NonFiniteCensus, CountsAndFailures) {
  image::Image reference(4, 1, {0.5f, 0.5f, 0.5f, 1});
  image::Image test = reference;
  test.at(0, 0).r = nan_value;   // NaN where REF is finite: failure
  test.at(1, 0).b = -inf_value;  // −inf where REF is finite: failure
  reference.at(2, 0).g = nan_value;
  test.at(2, 0).g = nan_value;       // NaN in both: reported, not a failure
  reference.at(3, 0).a = inf_value;  // only REF non-finite: reported, not a failure
  const NonFiniteCensus census = non_finite_census(reference, test);
  EXPECT_EQ(census.test_nan, 2u);
  EXPECT_EQ(census.test_inf, 1u);
  EXPECT_EQ(census.reference_nan, 1u);
  EXPECT_EQ(census.reference_inf, 1u);
  EXPECT_EQ(census.failures, 2u);
  EXPECT_EQ(census.reference_only, 1u);
  EXPECT_TRUE(census.failed());
  EXPECT_EQ(census.flags[0], NonFiniteCensus::test_nonfinite | NonFiniteCensus::failure);
  EXPECT_EQ(census.flags[2], NonFiniteCensus::reference_nonfinite | NonFiniteCensus::test_nonfinite);
  EXPECT_EQ(census.flags[3], NonFiniteCensus::reference_nonfinite);
  // The other metrics skip the four non-finite values and compare the 12 others, all equal.
  EXPECT_EQ(numeric_metrics(reference, test).compared_values, 12u);
  EXPECT_EQ(numeric_metrics(reference, test).max_abs, 0.0);
  const image::Image map = census_image(census);
  EXPECT_EQ(map.at(0, 0), (image::Rgba{1, 0, 0, 1}));
  EXPECT_EQ(map.at(3, 0), (image::Rgba{0, 0, 1, 1}));
}

TEST(NonFiniteCensus, FailsWhateverTheOtherMetricsSay) {
  // A single NaN in a large image leaves RMSE and FLIP tiny, and the census still fails.
  const image::Image reference(64, 64, {0.2f, 0.2f, 0.2f, 1});
  image::Image test = reference;
  test.at(63, 63).a = nan_value;
  EXPECT_EQ(numeric_metrics(reference, test).rmse, 0.0);
  EXPECT_TRUE(non_finite_census(reference, test).failed());
  EXPECT_FALSE(non_finite_census(reference, reference).failed());
}

}  // namespace
}  // namespace mpshade::metrics
