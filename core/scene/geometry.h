// The geometries a test can name, as analytic shapes and as tessellated triangle meshes.
//
// Each shape is defined once, in object space, by a parametric surface P(u, v) with u, v ∈ [0, 1];
// the mesh samples it on a grid and the reference ray caster (later) intersects the same analytic
// shape. Texture coordinates are the parameters themselves (s = u, t = v) except where noted; the
// tangent is ∂P/∂s normalised, the normal the outward unit normal. Exact definitions: core/scene/README.md.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene/vector_math.h"

namespace mpshade::scene {

enum class GeometryKind { quad, plane, sphere, torus, cube, cylinder };

// "quad", "plane", …
std::string_view geometry_name(GeometryKind kind);
std::optional<GeometryKind> parse_geometry(std::string_view name);
// Prints the name (for test output and messages).
std::ostream& operator<<(std::ostream& out, GeometryKind kind);
// Every name parse_geometry accepts, comma-separated, for error messages.
std::string geometry_names();

struct Vertex {
  Vec3 position;
  Vec3 normal;
  Vec3 tangent;
  double s = 0, t = 0;
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<unsigned> indices;  // counter-clockwise triangles seen from outside
};

// Grid resolution of the tessellation: `segments` around the main direction, `rings` across it.
struct Tessellation {
  int segments = 96;
  int rings = 48;
};

// The object-space mesh of a shape.
Mesh tessellate(GeometryKind kind, const Tessellation& tessellation = {});

// The same mesh with positions transformed by `object_to_world`, normals by its inverse transpose and
// tangents as directions (both renormalised).
Mesh transform_mesh(const Mesh& mesh, const Matrix4& object_to_world);

}  // namespace mpshade::scene
