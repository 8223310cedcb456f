// Every tessellated shape lies on its analytic surface, faces outward, and has consistent frames.
#include "core/scene/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace mpshade::scene {
namespace {

class EveryGeometry : public ::testing::TestWithParam<GeometryKind> {};

TEST_P(EveryGeometry, TrianglesWindCounterClockwiseSeenFromTheNormal) {
  Mesh mesh = tessellate(GetParam(), {24, 12});
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  int non_degenerate = 0;
  for (size_t i = 0; i < mesh.indices.size(); i += 3) {
    const Vertex& a = mesh.vertices[mesh.indices[i]];
    const Vertex& b = mesh.vertices[mesh.indices[i + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[i + 2]];
    Vec3 face = cross(b.position - a.position, c.position - a.position);
    if (length(face) < 1e-12) continue;  // pole and cap-centre triangles collapse to a line
    ++non_degenerate;
    Vec3 mean_normal = a.normal + b.normal + c.normal;
    EXPECT_GT(dot(face, mean_normal), 0) << "triangle " << i / 3;
  }
  EXPECT_GT(non_degenerate, 0);
}

TEST_P(EveryGeometry, FramesAreUnitAndOrthogonalAndTexcoordsInUnitSquare) {
  for (const Vertex& v : tessellate(GetParam(), {24, 12}).vertices) {
    EXPECT_NEAR(length(v.normal), 1, 1e-12);
    EXPECT_NEAR(length(v.tangent), 1, 1e-12);
    EXPECT_NEAR(dot(v.normal, v.tangent), 0, 1e-12);
    EXPECT_GE(v.s, 0);
    EXPECT_LE(v.s, 1);
    EXPECT_GE(v.t, 0);
    EXPECT_LE(v.t, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryGeometry,
                         ::testing::Values(GeometryKind::quad, GeometryKind::plane, GeometryKind::sphere,
                                           GeometryKind::torus, GeometryKind::cube, GeometryKind::cylinder),
                         [](const ::testing::TestParamInfo<GeometryKind>& info) {
                           return std::string(geometry_name(info.param));
                         });

TEST(Geometry, QuadIsTwoTrianglesCoveringMinusOneToOne) {
  Mesh mesh = tessellate(GeometryKind::quad);
  EXPECT_EQ(mesh.indices.size(), 6u);
  for (const Vertex& v : mesh.vertices) {
    EXPECT_EQ(v.s, (v.position.x + 1) / 2);  // s = 0 at the left edge, 1 at the right
    EXPECT_EQ(v.t, (v.position.y + 1) / 2);  // t = 0 at the bottom, 1 at the top
    EXPECT_EQ(v.normal, (Vec3{0, 0, 1}));
  }
}

TEST(Geometry, SphereVerticesLieOnTheUnitSphereWithNormalEqualToPosition) {
  for (const Vertex& v : tessellate(GeometryKind::sphere, {16, 8}).vertices) {
    EXPECT_NEAR(length(v.position), 1, 1e-12);
    EXPECT_NEAR(length(v.normal - v.position), 0, 1e-12);
    EXPECT_NEAR(v.position.y, -std::cos(M_PI * v.t), 1e-12);  // t = 0 at the south pole
  }
}

TEST(Geometry, TorusVerticesLieAtMinorRadiusFromTheCoreCircle) {
  for (const Vertex& v : tessellate(GeometryKind::torus, {16, 8}).vertices) {
    double from_axis = std::hypot(v.position.x, v.position.z);
    EXPECT_NEAR(std::hypot(from_axis - 0.7, v.position.y), 0.3, 1e-12);
  }
}

// The normals of the meshes are the reference's and the executor's alike (both shade from the G-buffer the
// meshes rasterise into), so a wrong normal is invisible to the image comparisons: it is checked here against
// what the shapes are, independently of how geometry.cpp builds them (and by the winding test above).

// Torus: the outward normal at a surface point p is the normalised gradient of its implicit function
// F(p) = (√(x² + z²) − R)² + y² − r² (R = 0.7, r = 0.3, core/scene/README.md):
// ∇F = 2(ρ − R)·(x/ρ, 0, z/ρ) + (0, 2y, 0), ρ = √(x² + z²). F < 0 inside, so ∇F points out.
TEST(Geometry, TorusNormalsAreTheOutwardGradientOfItsImplicitFunction) {
  for (const Vertex& v : tessellate(GeometryKind::torus, {24, 12}).vertices) {
    double rho = std::hypot(v.position.x, v.position.z);
    Vec3 gradient{2 * (rho - 0.7) * v.position.x / rho, 2 * v.position.y, 2 * (rho - 0.7) * v.position.z / rho};
    EXPECT_NEAR(dot(v.normal, normalize(gradient)), 1, 1e-12)
        << "at (" << v.position.x << ", " << v.position.y << ", " << v.position.z << ")";
  }
}

TEST(Geometry, CubeIsTwelveTriangles) { EXPECT_EQ(tessellate(GeometryKind::cube).indices.size(), 36u); }

TEST(Geometry, NamesRoundTrip) {
  for (GeometryKind kind : {GeometryKind::quad, GeometryKind::plane, GeometryKind::sphere, GeometryKind::torus,
                            GeometryKind::cube, GeometryKind::cylinder})
    EXPECT_EQ(parse_geometry(geometry_name(kind)), kind);
  EXPECT_FALSE(parse_geometry("teapot"));
}

TEST(Geometry, TransformMeshMovesPositionsAndKeepsNormalsUnit) {
  Mesh moved = transform_mesh(tessellate(GeometryKind::quad), Matrix4::scale(2, 1, 1) * Matrix4::translate(0, 0, 5));
  for (const Vertex& v : moved.vertices) {
    EXPECT_EQ(v.position.z, 5);
    EXPECT_EQ(std::abs(v.position.x), 2);
    EXPECT_NEAR(length(v.normal - Vec3{0, 0, 1}), 0, 1e-12);
  }
}

}  // namespace
}  // namespace mpshade::scene
