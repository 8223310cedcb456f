// The ray caster agrees with closed forms, and with the GL rasteriser up to tessellation and sampling.
#include "refrender/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "conformance/support/gl_test_environment.h"

namespace mpshade::reference {
namespace {

using scene::GeometryKind;

scene::SceneObject object(GeometryKind kind, scene::Matrix4 transform = scene::Matrix4::identity()) {
  return {kind, transform, {}, {}};
}

TEST(RayCaster, SphereHitFromTheFrontHasClosedFormAttributes) {
  // A ray from (0, 0, 5) down −z meets the unit sphere at (0, 0, 1): distance 4, normal +z, and there
  // φ = atan2(−1, 0) = 3π/2 → s = 0.75, θ = acos(0) = π/2 → t = 0.5.
  auto hit = intersect_object(object(GeometryKind::sphere), {0, 0, 5}, {0, 0, -1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4, 1e-12);
  EXPECT_NEAR(hit->normal.z, 1, 1e-12);
  EXPECT_NEAR(hit->s, 0.75, 1e-12);
  EXPECT_NEAR(hit->t, 0.5, 1e-12);
}

TEST(RayCaster, TransformedSphereMovesAndScales) {
  // Scaled by 2 and moved to x = 3: the ray down −z through x = 3 hits at z = 2, distance 3 from z = 5.
  auto hit = intersect_object(
      object(GeometryKind::sphere, scene::Matrix4::scale(2, 2, 2) * scene::Matrix4::translate(3, 0, 0)), {3, 0, 5},
      {0, 0, -1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 3, 1e-12);
  EXPECT_NEAR(hit->position.z, 2, 1e-12);
  EXPECT_NEAR(hit->normal.z, 1, 1e-12);
}

TEST(RayCaster, TorusHitOnTheOuterEquator) {
  // Along −x from (5, 0, 0) the first surface is the outer equator at x = 0.7 + 0.3 = 1: normal +x,
  // φ = 0 → s = 0, ψ = 0 → t = 0.
  auto hit = intersect_object(object(GeometryKind::torus), {5, 0, 0}, {-1, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 4, 1e-9);
  EXPECT_NEAR(hit->normal.x, 1, 1e-9);
  EXPECT_NEAR(hit->t, 0, 1e-9);
  // Straight down the axis there is no torus: the hole.
  EXPECT_FALSE(intersect_object(object(GeometryKind::torus), {0, 5, 0}, {0, -1, 0}));
}

TEST(RayCaster, CubeCylinderQuadAndPlane) {
  auto cube = intersect_object(object(GeometryKind::cube), {0.5, 0.5, 5}, {0, 0, -1});
  ASSERT_TRUE(cube);
  EXPECT_NEAR(cube->distance, 4, 1e-12);
  EXPECT_NEAR(cube->s, 0.75, 1e-12);  // (x + 1)/2 on the +z face
  auto cap = intersect_object(object(GeometryKind::cylinder), {0, 5, 0}, {0, -1, 0});
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->normal.y, 1, 1e-12);
  EXPECT_NEAR(cap->distance, 4, 1e-12);
  auto quad = intersect_object(object(GeometryKind::quad), {-0.5, 0.5, 3}, {0, 0, -1});
  ASSERT_TRUE(quad);
  EXPECT_NEAR(quad->s, 0.25, 1e-12);
  EXPECT_NEAR(quad->t, 0.75, 1e-12);
  EXPECT_FALSE(intersect_object(object(GeometryKind::quad), {1.5, 0, 3}, {0, 0, -1}));
  auto plane = intersect_object(object(GeometryKind::plane), {2, 3, 0}, {0, -1, 0});
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->s, 0.75, 1e-12);  // (2 + 4)/8
}

TEST(RayCaster, QuadTexcoordsArePixelCentres) {
  scene::Scene scene;
  scene.width = 8;
  scene.height = 4;
  scene.objects.push_back(object(GeometryKind::quad));
  gl::GBuffer g = ray_cast_gbuffer(scene);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_NEAR(g.texcoord[g.pixel(x, y)][0], (x + 0.5) / 8, 1e-7);
      EXPECT_NEAR(g.texcoord[g.pixel(x, y)][1], (y + 0.5) / 4, 1e-7);
    }
}

class RayCastAgreesWithRasteriser : public ::testing::TestWithParam<GeometryKind> {};

TEST_P(RayCastAgreesWithRasteriser, InCoverageNormalsAndDepth) {
  testing::gl_context();
  scene::Scene scene;
  scene.width = 64;
  scene.height = 64;
  scene.camera = scene::default_camera_for(scene::GeometryKind::sphere);
  scene.camera.eye = {2.5, 2.0, 3.0};  // an oblique view, so every shape shows several faces
  scene.objects.push_back(object(GetParam(), scene::Matrix4::rotate(1, 0, 0, 20)));
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  gl::GBuffer raster = gl::rasterize_gbuffer(scene, all);
  gl::GBuffer cast = ray_cast_gbuffer(scene);
  int both = 0, disagree = 0, normal_off = 0, depth_off = 0;
  for (size_t p = 0; p < raster.object_index.size(); ++p) {
    bool a = raster.object_index[p] >= 0, b = cast.object_index[p] >= 0;
    if (a != b) ++disagree;
    if (!(a && b)) continue;
    ++both;
    double dot = raster.normal[p][0] * cast.normal[p][0] + raster.normal[p][1] * cast.normal[p][1] +
                 raster.normal[p][2] * cast.normal[p][2];
    // Tessellated normals lean by up to half a segment (π/96 for the sphere) from the true ones;
    // pixels where raster and ray see different faces (cube edges) are the rare exception.
    if (dot < std::cos(0.06)) ++normal_off;
    // The mesh's chords sit inside the curved surface by at most the sagitta (≈ 0.002 of the radius).
    if (std::abs(raster.depth[p] - cast.depth[p]) > 0.002) ++depth_off;
  }
  ASSERT_GT(both, 400);
  EXPECT_LE(disagree, both / 25) << "silhouette pixels only";
  EXPECT_LE(normal_off, both / 50);
  EXPECT_LE(depth_off, both / 50);
}

INSTANTIATE_TEST_SUITE_P(Shapes, RayCastAgreesWithRasteriser,
                         ::testing::Values(GeometryKind::plane, GeometryKind::sphere, GeometryKind::torus,
                                           GeometryKind::cube, GeometryKind::cylinder),
                         [](const ::testing::TestParamInfo<GeometryKind>& info) {
                           return std::string(scene::geometry_name(info.param));
                         });

}  // namespace
}  // namespace mpshade::reference
