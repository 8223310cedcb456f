// Camera matrices, written out from the OpenGL definitions of gluLookAt, glFrustum and glOrtho.
#include "core/scene/camera.h"

#include <numbers>

#include "core/support/internal_error.h"

namespace mpshade::scene {

Camera default_camera_for(GeometryKind geometry) {
  Camera camera;
  if (geometry == GeometryKind::quad) {
    camera.projection = Projection::orthographic;
    camera.eye = {0, 0, 3};
  } else {
    camera.projection = Projection::perspective;
    camera.eye = geometry == GeometryKind::plane ? Vec3{0, 4, 3} : Vec3{0, 0, 4};
    camera.field_of_view_degrees = 45;
  }
  return camera;
}

Matrix4 view_matrix(const Camera& camera) {
  Vec3 forward = normalize(camera.target - camera.eye);
  Vec3 side = normalize(cross(forward, camera.up));
  MPSHADE_ASSERT(length(side) > 0, "camera up vector is parallel to the view direction");
  Vec3 up = cross(side, forward);
  // Rows of the rotation are the camera axes as columns (row-vector form), then the eye is moved to 0.
  Matrix4 rotation = Matrix4::identity();
  rotation[0] = {side.x, up.x, -forward.x, 0};
  rotation[1] = {side.y, up.y, -forward.y, 0};
  rotation[2] = {side.z, up.z, -forward.z, 0};
  return Matrix4::translate(-camera.eye.x, -camera.eye.y, -camera.eye.z) * rotation;
}

Matrix4 projection_matrix(const Camera& camera, double aspect) {
  double n = camera.near_plane, f = camera.far_plane;
  Matrix4 result;
  if (camera.projection == Projection::perspective) {
    double cot = 1.0 / std::tan(camera.field_of_view_degrees * std::numbers::pi / 360.0);
    // Transpose of gluPerspective's column-vector matrix.
    result[0][0] = cot / aspect;
    result[1][1] = cot;
    result[2][2] = (f + n) / (n - f);
    result[2][3] = -1;
    result[3][2] = 2 * f * n / (n - f);
  } else {
    double l = camera.left, r = camera.right, b = camera.bottom, t = camera.top;
    result[0][0] = 2 / (r - l);
    result[1][1] = 2 / (t - b);
    result[2][2] = -2 / (f - n);
    result[3] = {-(r + l) / (r - l), -(t + b) / (t - b), -(f + n) / (f - n), 1};
  }
  return result;
}

}  // namespace mpshade::scene
