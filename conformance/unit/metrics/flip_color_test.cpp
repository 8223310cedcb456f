// FLIP's colour transforms against the published matrices and hand-computed CIELAB, Hunt and HyAB values.
#include "conformance/metrics/flip_color.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mpshade::metrics::flip_color {
namespace {

TEST(FlipColor, MatrixIsTheSrgbD65MatrixOfIec61966) {
  // IEC 61966-2-1 gives the matrix to four decimals. FLIP's fractions agree to 1e-4 except the last entry,
  // 70074185/73733382 = 0.950373 against IEC's 0.9505 (FLIP derives it from the D65 white 1.088900371).
  const double published[3][3] = {{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) {
      EXPECT_NEAR(linear_rgb_to_xyz_matrix[row][column], published[row][column], 1.3e-4) << row << "," << column;
    }
  }
}

TEST(FlipColor, PublishedInverseIsTheInverseToSevenDigits) {
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) {
      double product = 0;
      for (int k = 0; k < 3; ++k) product += xyz_to_linear_rgb_matrix[row][k] * linear_rgb_to_xyz_matrix[k][column];
      EXPECT_NEAR(product, row == column ? 1.0 : 0.0, 2e-7) << row << "," << column;
    }
  }
}

TEST(FlipColor, WhiteIsD65) {
  // Row sums of the matrix: 23359437/24577794, 1, 80288307/73733382.
  const Triple white = d65_white();
  EXPECT_NEAR(white[0], 0.950428545, 1e-9);
  EXPECT_NEAR(white[1], 1.0, 1e-15);
  EXPECT_NEAR(white[2], 1.088900371, 1e-9);
}

TEST(FlipColor, YcxczOfGreysAndItsInverse) {
  // Grey g has x = y = z = g after the white division: Y = 116·g − 16, Cx = Cz = 0.
  for (double grey : {0.0, 0.5, 1.0}) {
    const Triple ycxcz = xyz_to_ycxcz(linear_rgb_to_xyz({grey, grey, grey}));
    EXPECT_NEAR(ycxcz[0], 116.0 * grey - 16.0, 1e-12);
    EXPECT_NEAR(ycxcz[1], 0.0, 1e-12);
    EXPECT_NEAR(ycxcz[2], 0.0, 1e-12);
  }
  const Triple colour = {0.2, 0.7, 0.05};
  const Triple back = xyz_to_linear_rgb(ycxcz_to_xyz(xyz_to_ycxcz(linear_rgb_to_xyz(colour))));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], colour[c], 1e-7);
}

TEST(FlipColor, CielabAboveAndBelowTheCubeRootThreshold) {
  // Grey 0.5: L = 116·0.5^(1/3) − 16 = 116·0.7937005260 − 16 = 76.0692610.
  EXPECT_NEAR(xyz_to_cielab(linear_rgb_to_xyz({0.5, 0.5, 0.5}))[0], 76.06926101, 1e-7);
  // Grey 0.001 < (6/29)³ = 0.008856: f = 0.001·(29/6)²/3 + 4/29 = 0.0077870 + 0.1379310, L = 0.9033 (κ·Y).
  EXPECT_NEAR(xyz_to_cielab(linear_rgb_to_xyz({0.001, 0.001, 0.001}))[0], 0.9032963, 1e-6);
  // The sRGB primaries' CIELAB (D65), as tabulated for instance by Lindbloom: green (87.7347, −86.1827,
  // 83.1793), blue (32.2970, 79.1875, −107.8602). Those use the four-decimal IEC matrix; FLIP's differs in
  // the fourth decimal (test above), which moves a and b by up to 0.007.
  const Triple green = xyz_to_cielab(linear_rgb_to_xyz({0, 1, 0}));
  const Triple blue = xyz_to_cielab(linear_rgb_to_xyz({0, 0, 1}));
  EXPECT_NEAR(green[0], 87.7347, 2e-3);
  EXPECT_NEAR(green[1], -86.1827, 1e-2);
  EXPECT_NEAR(green[2], 83.1793, 1e-2);
  EXPECT_NEAR(blue[0], 32.2970, 2e-3);
  EXPECT_NEAR(blue[1], 79.1875, 1e-2);
  EXPECT_NEAR(blue[2], -107.8602, 1e-2);
}

TEST(FlipColor, HuntScalesChromaByLightness) {
  const Triple adjusted = hunt_adjust({50.0, 20.0, -10.0});  // 0.01·50 = 0.5
  EXPECT_DOUBLE_EQ(adjusted[0], 50.0);
  EXPECT_DOUBLE_EQ(adjusted[1], 10.0);
  EXPECT_DOUBLE_EQ(adjusted[2], -5.0);
}

TEST(FlipColor, HyabIsCityBlockInLightnessAndEuclideanInChroma) {
  EXPECT_DOUBLE_EQ(hyab({50, 10, -5}, {40, 13, -1}), 10.0 + 5.0);  // |50 − 40| + √(3² + 4²)
  EXPECT_DOUBLE_EQ(hyab({40, 13, -1}, {50, 10, -5}), 15.0);        // symmetric
  EXPECT_DOUBLE_EQ(hyab({1, 2, 3}, {1, 2, 3}), 0.0);
}

TEST(FlipColor, MaximumColourDifferenceFromGreenAndBlue) {
  // From the tabulated Lab above: Hunt green = (87.7347, −75.6122, 72.9772), Hunt blue = (32.2970, 25.5752,
  // −34.8356); HyAB = 55.4377 + √(101.1874² + 107.8128²) = 55.4377 + 147.8597 = 203.2974;
  // cmax = 203.2974^0.7 = 41.2761.
  EXPECT_NEAR(maximum_colour_difference(0.7), 41.2761, 2e-3);
}

}  // namespace
}  // namespace mpshade::metrics::flip_color
