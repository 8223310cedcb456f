// The heatmap colour map: end points, sample points and interpolation of the magma samples.
#include "conformance/metrics/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/image/srgb.h"

namespace mpshade::metrics {
namespace {

TEST(Heatmap, EndsAndSamplesAreMagma) {
  const auto zero = heatmap_colour(0.0), one = heatmap_colour(1.0), half = heatmap_colour(0.5);
  EXPECT_DOUBLE_EQ(zero[2], 4 / 255.0);   // #000004
  EXPECT_DOUBLE_EQ(one[0], 252 / 255.0);  // #FCFDBF
  EXPECT_DOUBLE_EQ(one[2], 191 / 255.0);
  EXPECT_DOUBLE_EQ(half[0], 0xB6 / 255.0);  // #B63679 at 4/8
  EXPECT_DOUBLE_EQ(half[1], 0x36 / 255.0);
  // Half way between the first two samples #000004 and #1D1147.
  const auto sixteenth = heatmap_colour(1.0 / 16);
  EXPECT_DOUBLE_EQ(sixteenth[0], 0x1D / 2.0 / 255.0);
  EXPECT_DOUBLE_EQ(sixteenth[2], (4 + 0x47) / 2.0 / 255.0);
  // Out of range and NaN clamp.
  EXPECT_EQ(heatmap_colour(-1.0), zero);
  EXPECT_EQ(heatmap_colour(2.0), one);
  EXPECT_EQ(heatmap_colour(std::nan("")), zero);
}

TEST(Heatmap, LightnessIncreasesMonotonically) {
  double previous = -1;
  for (int i = 0; i <= 64; ++i) {
    const auto colour = heatmap_colour(i / 64.0);
    const double luminance = 0.2126 * image::srgb_decode(colour[0]) + 0.7152 * image::srgb_decode(colour[1]) +
                             0.0722 * image::srgb_decode(colour[2]);
    EXPECT_GT(luminance, previous) << i;
    previous = luminance;
  }
}

TEST(Heatmap, ImageHoldsTheLinearValuesOfTheColours) {
  Plane map(2, 1);
  map.values = {0.0f, 1.0f};
  const image::Image picture = heatmap_image(map);
  EXPECT_FLOAT_EQ(picture.at(1, 0).r, static_cast<float>(image::srgb_decode(252 / 255.0)));
  EXPECT_EQ(picture.at(0, 0).a, 1.0f);
}

}  // namespace
}  // namespace mpshade::metrics
