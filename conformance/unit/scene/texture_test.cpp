// The built-in textures match their definitions in core/scene/README.md.
#include "core/scene/texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mpshade::scene {
namespace {

TEST(BuiltinTexture, RampTexelCentresHoldTheirOwnS) {
  TextureImage ramp = *builtin_texture("ramp");
  ASSERT_EQ(ramp.width, 4096);
  ASSERT_EQ(ramp.height, 1);
  EXPECT_EQ(ramp.wrap, TextureWrap::clamp_to_edge);
  for (int i : {0, 1, 2047, 4095}) {
    float expected = static_cast<float>((i + 0.5) / 4096);  // exact: (2i + 1) / 2^13
    EXPECT_EQ(ramp.at(i, 0)[0], expected);
    EXPECT_EQ(ramp.at(i, 0)[1], expected);
    EXPECT_EQ(ramp.at(i, 0)[2], expected);
    EXPECT_EQ(ramp.at(i, 0)[3], 1.0f);
  }
}

TEST(BuiltinTexture, CheckerHasEightByEightSquaresStartingBlack) {
  TextureImage checker = *builtin_texture("checker");
  ASSERT_EQ(checker.width, 64);
  EXPECT_EQ(checker.at(0, 0)[0], 0.0f);
  EXPECT_EQ(checker.at(7, 7)[0], 0.0f);
  EXPECT_EQ(checker.at(8, 0)[0], 1.0f);
  EXPECT_EQ(checker.at(0, 8)[0], 1.0f);
  EXPECT_EQ(checker.at(8, 8)[0], 0.0f);
  EXPECT_EQ(checker.at(63, 0)[0], 1.0f);  // square 7 of row 0
}

TEST(BuiltinTexture, GridLinesEveryEighthTexel) {
  TextureImage grid = *builtin_texture("grid");
  EXPECT_EQ(grid.at(0, 5)[0], 1.0f);
  EXPECT_EQ(grid.at(5, 16)[0], 1.0f);
  EXPECT_EQ(grid.at(5, 5)[0], 0.0f);
}

TEST(BuiltinTexture, NoiseHashMatchesAnIndependentImplementation) {
  // Values computed with a separate Python implementation of lowbias32 (README's definition).
  EXPECT_EQ(noise_lattice_hash(0, 0, 0), 0x0u);
  EXPECT_EQ(noise_lattice_hash(1, 0, 0), 0x688990c0u);
  EXPECT_EQ(noise_lattice_hash(0, 1, 0), 0xdcafae10u);
  EXPECT_EQ(noise_lattice_hash(5, 7, 0), 0x4abbed93u);
  EXPECT_EQ(noise_lattice_hash(3, 2, 1), 0xb9019dccu);
}

TEST(BuiltinTexture, NoiseIsGreyInUnitRangeAndTiles) {
  TextureImage noise = *builtin_texture("noise");
  ASSERT_EQ(noise.width, 256);
  float low = 1, high = 0;
  for (const Texel& texel : noise.texels) {
    EXPECT_EQ(texel[0], texel[1]);
    EXPECT_EQ(texel[0], texel[2]);
    low = std::min(low, texel[0]);
    high = std::max(high, texel[0]);
  }
  EXPECT_GE(low, 0.0f);
  EXPECT_LT(high, 1.0f);
  EXPECT_GT(high - low, 0.5f);  // varied, not flat
  // Texel 8 of row 8 sits at lattice coordinate (0.53125, 0.53125) of cell (0,0): fade weight
  // w = f²(3 − 2f) with f = 0.53125 → 0.546875·... computed here from the definition independently.
  double f = 8.5 / 16, w = f * f * (3 - 2 * f);
  auto lattice = [](unsigned x, unsigned y) { return (noise_lattice_hash(x, y, 0) >> 8) / 16777216.0; };
  double expected =
      (lattice(0, 0) * (1 - w) + lattice(1, 0) * w) * (1 - w) + (lattice(0, 1) * (1 - w) + lattice(1, 1) * w) * w;
  EXPECT_NEAR(noise.at(8, 8)[0], expected, 1e-7);
}

TEST(BuiltinTexture, BricksMortarAndOffsetCourses) {
  TextureImage bricks = *builtin_texture("bricks");
  EXPECT_EQ(bricks.at(0, 5)[0], 0.8f);    // mortar column of course 0
  EXPECT_EQ(bricks.at(10, 5)[0], 0.6f);   // brick
  EXPECT_EQ(bricks.at(10, 0)[0], 0.8f);   // mortar row
  EXPECT_EQ(bricks.at(16, 21)[0], 0.8f);  // course 1 is shifted by half a brick: 16 + 16 = 32 ≡ 0
  EXPECT_EQ(bricks.at(0, 21)[0], 0.6f);
}

TEST(BuiltinTexture, SkyIsASphereMapWithBlackOutsideTheDisc) {
  TextureImage sky = *builtin_texture("sky");
  EXPECT_EQ(sky.at(0, 0)[0], 0.0f);  // corner: outside the unit disc
  // The centre texel reflects straight back toward +z: elevation ≈ 0 → horizon colour.
  EXPECT_NEAR(sky.at(128, 128)[2], 1.0f, 0.02f);
  // Near the bottom of the disc (y ≈ −0.96) the reflected ray points down: ground colour.
  EXPECT_EQ(sky.at(128, 5)[0], 0.35f);
  // Near the top (y ≈ +0.96) it points up: R.y = 2·√(1 − r²)·y, sky mixed toward the zenith.
  double x = 2 * 128.5 / 256 - 1, y = 2 * 250.5 / 256 - 1;
  double up = 2 * std::sqrt(1 - x * x - y * y) * y;
  EXPECT_NEAR(sky.at(128, 250)[0], 0.85 + (0.2 - 0.85) * up, 1e-6);
}

TEST(BuiltinTexture, WhiteBlackAndUnknown) {
  EXPECT_EQ(builtin_texture("white")->at(0, 0), (Texel{1, 1, 1, 1}));
  EXPECT_EQ(builtin_texture("black")->at(0, 0), (Texel{0, 0, 0, 1}));
  EXPECT_FALSE(builtin_texture("marble"));
  EXPECT_EQ(builtin_texture_names().size(), 8u);
}

}  // namespace
}  // namespace mpshade::scene
