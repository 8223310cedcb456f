// Matrix operations of the scene model (row-vector convention, see vector_math.h).
#include "core/scene/vector_math.h"

#include <numbers>
#include <utility>

#include "core/support/internal_error.h"

namespace mpshade::scene {

Matrix4 Matrix4::identity() {
  Matrix4 result;
  for (int i = 0; i < 4; ++i) result[i][i] = 1;
  return result;
}

Matrix4 Matrix4::translate(double x, double y, double z) {
  Matrix4 result = identity();
  result[3] = {x, y, z, 1};
  return result;
}

Matrix4 Matrix4::scale(double x, double y, double z) {
  Matrix4 result = identity();
  result[0][0] = x;
  result[1][1] = y;
  result[2][2] = z;
  return result;
}

Matrix4 Matrix4::rotate(double x, double y, double z, double degrees) {
  Vec3 axis = normalize({x, y, z});
  MPSHADE_ASSERT(length(axis) > 0, "rotation about a zero axis");
  double radians = degrees * std::numbers::pi / 180.0;
  double c = std::cos(radians), s = std::sin(radians), t = 1 - c;
  // The column-vector rotation matrix R (Rodrigues); row vectors need its transpose.
  double r[3][3] = {{t * axis.x * axis.x + c, t * axis.x * axis.y - s * axis.z, t * axis.x * axis.z + s * axis.y},
                    {t * axis.x * axis.y + s * axis.z, t * axis.y * axis.y + c, t * axis.y * axis.z - s * axis.x},
                    {t * axis.x * axis.z - s * axis.y, t * axis.y * axis.z + s * axis.x, t * axis.z * axis.z + c}};
  Matrix4 result = identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) result[i][j] = r[j][i];
  return result;
}

Matrix4 operator*(const Matrix4& a, const Matrix4& b) {
  Matrix4 result;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      double sum = 0;
      for (int j = 0; j < 4; ++j) sum += a[i][j] * b[j][k];
      result[i][k] = sum;
    }
  return result;
}

Vec4 operator*(const Vec4& v, const Matrix4& m) {
  double in[4] = {v.x, v.y, v.z, v.w};
  double out[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j) out[k] += in[j] * m[j][k];
  return {out[0], out[1], out[2], out[3]};
}

Matrix4 transpose(const Matrix4& m) {
  Matrix4 result;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) result[i][j] = m[j][i];
  return result;
}

Matrix4 inverse(const Matrix4& input) {
  Matrix4 a = input;
  Matrix4 result = Matrix4::identity();
  for (int column = 0; column < 4; ++column) {
    int pivot = column;
    for (int row = column + 1; row < 4; ++row)
      if (std::abs(a[row][column]) > std::abs(a[pivot][column])) pivot = row;
    MPSHADE_ASSERT(std::abs(a[pivot][column]) > 1e-300, "inverse of a singular matrix");
    std::swap(a.m[static_cast<size_t>(pivot)], a.m[static_cast<size_t>(column)]);
    std::swap(result.m[static_cast<size_t>(pivot)], result.m[static_cast<size_t>(column)]);
    double scale = 1.0 / a[column][column];
    for (int j = 0; j < 4; ++j) {
      a[column][j] *= scale;
      result[column][j] *= scale;
    }
    for (int row = 0; row < 4; ++row) {
      if (row == column) continue;
      double factor = a[row][column];
      if (factor == 0) continue;
      for (int j = 0; j < 4; ++j) {
        a[row][j] -= factor * a[column][j];
        result[row][j] -= factor * result[column][j];
      }
    }
  }
  return result;
}

Vec3 transform_point(Vec3 p, const Matrix4& m) {
  Vec4 r = Vec4{p.x, p.y, p.z, 1} * m;
  return {r.x / r.w, r.y / r.w, r.z / r.w};
}

Vec3 transform_direction(Vec3 v, const Matrix4& m) {
  Vec4 r = Vec4{v.x, v.y, v.z, 0} * m;
  return {r.x, r.y, r.z};
}

Vec3 transform_normal(Vec3 n, const Matrix4& inverse_of_m) {
  // n' = n · (M⁻¹)ᵀ, i.e. n'_k = Σ_j n_j · inverse[k][j].
  return {n.x * inverse_of_m[0][0] + n.y * inverse_of_m[0][1] + n.z * inverse_of_m[0][2],
          n.x * inverse_of_m[1][0] + n.y * inverse_of_m[1][1] + n.z * inverse_of_m[1][2],
          n.x * inverse_of_m[2][0] + n.y * inverse_of_m[2][1] + n.z * inverse_of_m[2][2]};
}

}  // namespace mpshade::scene
