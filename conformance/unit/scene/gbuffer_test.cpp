// The G-buffer holds exactly the requested attributes, with values the geometry's definition implies.
#include "core/gl/gbuffer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/support/gl_test_environment.h"

namespace mpshade {
namespace {

scene::Scene single_object_scene(scene::GeometryKind geometry, int width, int height) {
  scene::Scene scene;
  scene.width = width;
  scene.height = height;
  scene.camera = scene::default_camera_for(geometry);
  scene.objects.push_back({geometry, scene::Matrix4::identity(), {}, {}});
  return scene;
}

TEST(GBuffer, QuadTexcoordsAreThePixelCentres) {
  testing::gl_context();
  gl::AttributeSet wanted;
  wanted.texcoord = true;
  gl::GBuffer g = gl::rasterize_gbuffer(single_object_scene(scene::GeometryKind::quad, 16, 8), wanted);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      ASSERT_TRUE(g.covered(x, y));
      // The quad fills the image: s = (x + 0.5)/W, t = (y + 0.5)/H, up to binary32 interpolation.
      EXPECT_NEAR(g.texcoord[g.pixel(x, y)][0], (x + 0.5) / 16, 1e-6);
      EXPECT_NEAR(g.texcoord[g.pixel(x, y)][1], (y + 0.5) / 8, 1e-6);
    }
}

TEST(GBuffer, OnlyRequestedAttributesAreStored) {
  testing::gl_context();
  gl::AttributeSet wanted;
  wanted.normal = true;
  gl::GBuffer g = gl::rasterize_gbuffer(single_object_scene(scene::GeometryKind::quad, 4, 4), wanted);
  EXPECT_EQ(g.object_index.size(), 16u);
  EXPECT_EQ(g.normal.size(), 16u);
  EXPECT_TRUE(g.position.empty());
  EXPECT_TRUE(g.tangent.empty());
  EXPECT_TRUE(g.texcoord.empty());
  EXPECT_TRUE(g.depth.empty());
  EXPECT_FLOAT_EQ(g.normal[5][2], 1.0f);
}

TEST(GBuffer, SphereCentreFacesTheCameraAndCornersAreEmpty) {
  testing::gl_context();
  gl::AttributeSet wanted;
  wanted.position = wanted.normal = wanted.depth = true;
  gl::GBuffer g = gl::rasterize_gbuffer(single_object_scene(scene::GeometryKind::sphere, 32, 32), wanted);
  EXPECT_FALSE(g.covered(0, 0));
  EXPECT_FALSE(g.covered(31, 31));
  EXPECT_EQ(g.depth[g.pixel(0, 0)], 1.0f);  // cleared depth
  ASSERT_TRUE(g.covered(16, 16));
  // The pixel just off-centre sees the front of the unit sphere: position ≈ normal ≈ (0, 0, 1),
  // within the tessellation's sagitta (1 − cos(π/48) ≈ 0.002 for 96 × 48 segments).
  const auto& normal = g.normal[g.pixel(16, 16)];
  const auto& position = g.position[g.pixel(16, 16)];
  EXPECT_NEAR(normal[2], 1.0, 0.01);
  EXPECT_NEAR(position[2], 1.0, 0.01);
  EXPECT_NEAR(std::hypot(normal[0], normal[1], normal[2]), 1.0, 1e-6);
  EXPECT_LT(g.depth[g.pixel(16, 16)], 1.0f);
}

TEST(GBuffer, NearerObjectWinsTheDepthTest) {
  testing::gl_context();
  scene::Scene scene = single_object_scene(scene::GeometryKind::quad, 4, 4);
  // A second quad half as wide, in front of the first (toward the camera at z = 3).
  scene.objects.push_back(
      {scene::GeometryKind::quad, scene::Matrix4::scale(0.5, 1, 1) * scene::Matrix4::translate(0, 0, 1), {}, {}});
  gl::GBuffer g = gl::rasterize_gbuffer(scene, {});
  EXPECT_EQ(g.object_index[g.pixel(0, 0)], 0);  // x ∈ [-1, -0.5]: only the back quad
  EXPECT_EQ(g.object_index[g.pixel(1, 2)], 1);  // x ∈ [-0.5, 0]: the front quad
  EXPECT_EQ(g.object_index[g.pixel(2, 2)], 1);
  EXPECT_EQ(g.object_index[g.pixel(3, 3)], 0);
}

}  // namespace
}  // namespace mpshade
