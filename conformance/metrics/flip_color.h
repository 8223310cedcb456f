// The colour spaces of FLIP (Andersson et al., HPG 2020), computed in double precision.
//
// linear RGB (sRGB primaries, D65) → XYZ with the matrix of the FLIP reference, whose entries are the
// exact fractions below; XYZ → YCxCz (opponent space, linear in XYZ): with (x, y, z) = XYZ / white,
//   Y = 116·y − 16,  Cx = 500·(x − y),  Cz = 200·(y − z);
// XYZ → CIELAB with f(t) = t^(1/3) above δ³ (δ = 6/29), t/(3δ²) + 4/29 below:
//   L = 116·f(y) − 16,  a = 500·(f(x) − f(y)),  b = 200·(f(y) − f(z));
// the Hunt adjustment scales a and b by 0.01·L; HyAB(p, q) = |L_p − L_q| + √((a_p − a_q)² + (b_p − b_q)²).
// The white is the XYZ of linear RGB (1, 1, 1): (0.950428545…, 1, 1.088900371…).
#pragma once

#include <array>

namespace mpshade::metrics::flip_color {

using Triple = std::array<double, 3>;
using Matrix = std::array<Triple, 3>;

// Rows of the linear-RGB → XYZ matrix (FLIP reference: fractions of the sRGB primaries and D65 white).
inline constexpr Matrix linear_rgb_to_xyz_matrix = {{
    {10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0},
    {2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0},
    {1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0},
}};
// XYZ → linear RGB as the FLIP reference publishes it (nine decimals; its product with the matrix above is
// the identity to 1e-7, which is what the reference computes with).
inline constexpr Matrix xyz_to_linear_rgb_matrix = {{
    {3.241003275, -1.537398934, -0.498615861},
    {-0.969224334, 1.875930071, 0.041554224},
    {0.055639423, -0.204011202, 1.057148933},
}};
// XYZ of linear RGB white (1, 1, 1).
Triple d65_white();

Triple linear_rgb_to_xyz(const Triple& rgb);
Triple xyz_to_linear_rgb(const Triple& xyz);
Triple xyz_to_ycxcz(const Triple& xyz);
Triple ycxcz_to_xyz(const Triple& ycxcz);
Triple xyz_to_cielab(const Triple& xyz);
// (L, a, b) → (L, 0.01·L·a, 0.01·L·b).
Triple hunt_adjust(const Triple& lab);
double hyab(const Triple& first, const Triple& second);

// Hunt-adjusted CIELAB of a linear RGB colour: the space in which FLIP's colour difference is measured.
Triple linear_rgb_to_hunt_lab(const Triple& rgb);
// cmax = HyAB(Hunt(Lab(green)), Hunt(Lab(blue)))^qc: the largest colour difference FLIP expects.
double maximum_colour_difference(double qc);

}  // namespace mpshade::metrics::flip_color
