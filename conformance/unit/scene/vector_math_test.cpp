// The scene's matrices follow ISL's row-vector convention (ISL-NOTES.md) and OpenGL's camera formulas.
#include "core/scene/vector_math.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/camera.h"

namespace mpshade::scene {
namespace {

void expect_near(Vec3 actual, Vec3 expected, double tolerance = 1e-12) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(VectorMath, TranslatePutsOffsetInLastRow) {
  Matrix4 m = Matrix4::translate(2, 3, 4);
  EXPECT_EQ(m[3][0], 2);
  EXPECT_EQ(m[3][1], 3);
  EXPECT_EQ(m[3][2], 4);
  expect_near(transform_point({1, 1, 1}, m), {3, 4, 5});
  expect_near(transform_direction({1, 1, 1}, m), {1, 1, 1});
}

TEST(VectorMath, RotateIsCounterClockwiseAboutTheAxis) {
  // 90° about +z takes +x to +y; about +x takes +y to +z; about +y takes +z to +x (right-handed).
  expect_near(transform_direction({1, 0, 0}, Matrix4::rotate(0, 0, 1, 90)), {0, 1, 0});
  expect_near(transform_direction({0, 1, 0}, Matrix4::rotate(1, 0, 0, 90)), {0, 0, 1});
  expect_near(transform_direction({0, 0, 1}, Matrix4::rotate(0, 1, 0, 90)), {1, 0, 0});
}

TEST(VectorMath, ProductAppliesLeftOperandFirst) {
  // p · (S · T): scale by 2, then translate by (1, 0, 0): (1,1,1) → (2,2,2) → (3,2,2).
  Matrix4 m = Matrix4::scale(2, 2, 2) * Matrix4::translate(1, 0, 0);
  expect_near(transform_point({1, 1, 1}, m), {3, 2, 2});
}

TEST(VectorMath, InverseUndoesAGeneralTransform) {
  Matrix4 m = Matrix4::scale(2, 3, 0.5) * Matrix4::rotate(1, 2, 3, 37) * Matrix4::translate(-1, 4, 2);
  Matrix4 product = m * inverse(m);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(product[i][j], i == j ? 1 : 0, 1e-12);
}

TEST(VectorMath, NormalsStayPerpendicularUnderNonUniformScale) {
  // The plane x + y = 0 has normal (1,1,0); scaling x by 2 maps its point (1,-1,0) to (2,-1,0), so the
  // new plane is x/2 + y = 0 with normal ∝ (1, 2, 0).
  Matrix4 m = Matrix4::scale(2, 1, 1);
  Vec3 n = normalize(transform_normal({1, 1, 0}, inverse(m)));
  expect_near(n, normalize({1, 2, 0}));
}

TEST(Camera, DefaultQuadCameraMapsTheQuadOntoTheWholeImage) {
  Camera camera = default_camera_for(GeometryKind::quad);
  Matrix4 to_clip = view_matrix(camera) * projection_matrix(camera, 2.0);  // aspect must not matter
  Vec4 corner = Vec4{-1, -1, 0, 1} * to_clip;
  EXPECT_NEAR(corner.x / corner.w, -1, 1e-12);
  EXPECT_NEAR(corner.y / corner.w, -1, 1e-12);
  Vec4 opposite = Vec4{1, 1, 0, 1} * to_clip;
  EXPECT_NEAR(opposite.x / opposite.w, 1, 1e-12);
  EXPECT_NEAR(opposite.y / opposite.w, 1, 1e-12);
}

TEST(Camera, PerspectiveMatchesTheFieldOfView) {
  // A point at the top edge of a 90° vertical field of view, 2 units in front of the eye, has
  // y = 2·tan(45°) = 2 and lands on NDC y = 1.
  Camera camera;
  camera.projection = Projection::perspective;
  camera.field_of_view_degrees = 90;
  camera.eye = {0, 0, 0};
  camera.target = {0, 0, -1};
  Vec4 clip = Vec4{0, 2, -2, 1} * (view_matrix(camera) * projection_matrix(camera, 1.0));
  EXPECT_NEAR(clip.y / clip.w, 1, 1e-12);
  EXPECT_NEAR(clip.w, 2, 1e-12);  // w is the distance in front of the eye
}

}  // namespace
}  // namespace mpshade::scene
