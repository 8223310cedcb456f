// FLIP's colour transforms (formulas in flip_color.h).
#include "conformance/metrics/flip_color.h"

#include <cmath>

namespace mpshade::metrics::flip_color {

namespace {

Triple multiply(const Matrix& matrix, const Triple& vector) {
  Triple result{};
  for (int row = 0; row < 3; ++row) {
    result[row] = matrix[row][0] * vector[0] + matrix[row][1] * vector[1] + matrix[row][2] * vector[2];
  }
  return result;
}

double lab_f(double t) {
  constexpr double delta = 6.0 / 29.0;
  if (t > delta * delta * delta) return std::cbrt(t);
  return t / (3.0 * delta * delta) + 4.0 / 29.0;
}

}  // namespace

Triple d65_white() { return linear_rgb_to_xyz({1.0, 1.0, 1.0}); }

Triple linear_rgb_to_xyz(const Triple& rgb) { return multiply(linear_rgb_to_xyz_matrix, rgb); }
Triple xyz_to_linear_rgb(const Triple& xyz) { return multiply(xyz_to_linear_rgb_matrix, xyz); }

Triple xyz_to_ycxcz(const Triple& xyz) {
  const Triple white = d65_white();
  const double x = xyz[0] / white[0], y = xyz[1] / white[1], z = xyz[2] / white[2];
  return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Triple ycxcz_to_xyz(const Triple& ycxcz) {
  const Triple white = d65_white();
  const double y = (ycxcz[0] + 16.0) / 116.0;
  const double x = y + ycxcz[1] / 500.0;
  const double z = y - ycxcz[2] / 200.0;
  return {x * white[0], y * white[1], z * white[2]};
}

Triple xyz_to_cielab(const Triple& xyz) {
  const Triple white = d65_white();
  const double fx = lab_f(xyz[0] / white[0]), fy = lab_f(xyz[1] / white[1]), fz = lab_f(xyz[2] / white[2]);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Triple hunt_adjust(const Triple& lab) { return {lab[0], 0.01 * lab[0] * lab[1], 0.01 * lab[0] * lab[2]}; }

double hyab(const Triple& first, const Triple& second) {
  return std::abs(first[0] - second[0]) + std::hypot(first[1] - second[1], first[2] - second[2]);
}

Triple linear_rgb_to_hunt_lab(const Triple& rgb) { return hunt_adjust(xyz_to_cielab(linear_rgb_to_xyz(rgb))); }

double maximum_colour_difference(double qc) {
  return std::pow(hyab(linear_rgb_to_hunt_lab({0.0, 1.0, 0.0}), linear_rgb_to_hunt_lab({0.0, 0.0, 1.0})), qc);
}

}  // namespace mpshade::metrics::flip_color
