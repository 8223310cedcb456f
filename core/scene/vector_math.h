// Small fp64 vector and matrix types for the scene model, in ISL's convention: row vectors, p' = p · M.
//
// ISL (and ISL-NOTES.md) writes matrices row-major acting on row vectors: translate(x,y,z) puts x, y, z
// in the last row. The scene model uses the same convention everywhere so that `shadermatrix` and
// object transforms need no transposition. A row-major array of such a matrix is, read column-major,
// the column-vector matrix OpenGL expects, so matrices go to GL unchanged.
#pragma once

#include <array>
#include <cmath>

namespace mpshade::scene {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
  friend Vec3 operator*(double s, Vec3 a) { return a * s; }
  friend bool operator==(Vec3 a, Vec3 b) = default;
};

inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
// Unit vector along a; the zero vector stays zero (callers that need a direction check for it first).
inline Vec3 normalize(Vec3 a) {
  double l = length(a);
  return l > 0 ? a * (1.0 / l) : a;
}

struct Vec4 {
  double x = 0, y = 0, z = 0, w = 0;
};

// Row-major 4×4 matrix acting on row vectors.
struct Matrix4 {
  std::array<std::array<double, 4>, 4> m{};

  static Matrix4 identity();
  static Matrix4 translate(double x, double y, double z);
  static Matrix4 scale(double x, double y, double z);
  // Rotation by `degrees` about the axis (x, y, z), counter-clockwise looking down the axis toward the
  // origin (right-handed), as ISL's rotate(x, y, z, angle).
  static Matrix4 rotate(double x, double y, double z, double degrees);

  std::array<double, 4>& operator[](int row) { return m[static_cast<size_t>(row)]; }
  const std::array<double, 4>& operator[](int row) const { return m[static_cast<size_t>(row)]; }
  friend bool operator==(const Matrix4&, const Matrix4&) = default;
};

// a · b: apply a first, then b (row-vector convention).
Matrix4 operator*(const Matrix4& a, const Matrix4& b);
Vec4 operator*(const Vec4& v, const Matrix4& m);
// Inverse by Gauss-Jordan elimination with partial pivoting; a singular matrix is an internal error.
Matrix4 inverse(const Matrix4& m);
Matrix4 transpose(const Matrix4& m);

// [p, 1] · M, divided by w.
Vec3 transform_point(Vec3 p, const Matrix4& m);
// [v, 0] · M (directions; no translation).
Vec3 transform_direction(Vec3 v, const Matrix4& m);
// Normals transform by the inverse transpose: n' = n · (M⁻¹)ᵀ for the upper 3×3 part.
Vec3 transform_normal(Vec3 n, const Matrix4& inverse_of_m);

}  // namespace mpshade::scene
