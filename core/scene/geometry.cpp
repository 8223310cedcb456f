// Tessellation of the analytic shapes (definitions in core/scene/README.md, "Geometry").
#include "core/scene/geometry.h"

#include <array>
#include <functional>
#include <numbers>

#include "core/support/internal_error.h"

namespace mpshade::scene {

namespace {

constexpr double two_pi = 2 * std::numbers::pi;
constexpr double torus_major_radius = 0.7;
constexpr double torus_minor_radius = 0.3;
constexpr double plane_half_size = 4;

struct NamedKind {
  GeometryKind kind;
  std::string_view name;
};
constexpr std::array<NamedKind, 6> kinds = {{{GeometryKind::quad, "quad"},
                                             {GeometryKind::plane, "plane"},
                                             {GeometryKind::sphere, "sphere"},
                                             {GeometryKind::torus, "torus"},
                                             {GeometryKind::cube, "cube"},
                                             {GeometryKind::cylinder, "cylinder"}}};

// A parametric patch: the vertex at parameters (u, v) ∈ [0,1]².
using Patch = std::function<Vertex(double u, double v)>;

// Samples a patch on a (columns+1) × (rows+1) grid and appends two triangles per cell.
void append_patch(Mesh& mesh, int columns, int rows, const Patch& patch) {
  unsigned base = static_cast<unsigned>(mesh.vertices.size());
  for (int row = 0; row <= rows; ++row)
    for (int column = 0; column <= columns; ++column)
      mesh.vertices.push_back(patch(static_cast<double>(column) / columns, static_cast<double>(row) / rows));
  unsigned stride = static_cast<unsigned>(columns + 1);
  for (unsigned row = 0; row < static_cast<unsigned>(rows); ++row)
    for (unsigned column = 0; column < static_cast<unsigned>(columns); ++column) {
      unsigned a = base + row * stride + column;
      unsigned b = a + 1, c = a + stride, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
}

// A flat square face: origin + u·edge_u + v·edge_v, with s = u and t = v.
Patch flat_face(Vec3 origin, Vec3 edge_u, Vec3 edge_v) {
  Vec3 normal = normalize(cross(edge_u, edge_v));
  Vec3 tangent = normalize(edge_u);
  return [=](double u, double v) { return Vertex{origin + edge_u * u + edge_v * v, normal, tangent, u, v}; };
}

Vertex sphere_vertex(double u, double v) {
  // φ = 2πu around +y starting at +x toward −z (so s grows to the right seen from +z); θ = πv from the
  // south pole: t = 0 at y = −1, t = 1 at y = +1.
  double phi = two_pi * u, theta = std::numbers::pi * v;
  double ring = std::sin(theta);
  Vec3 position{ring * std::cos(phi), -std::cos(theta), -ring * std::sin(phi)};
  Vec3 tangent{-std::sin(phi), 0, -std::cos(phi)};
  return {position, position, tangent, u, v};
}

Vertex torus_vertex(double u, double v) {
  // Around the y axis by φ = 2πu (as the sphere), around the tube by ψ = 2πv starting outside.
  double phi = two_pi * u, psi = two_pi * v;
  Vec3 around{std::cos(phi), 0, -std::sin(phi)};
  Vec3 normal = around * std::cos(psi) + Vec3{0, std::sin(psi), 0};
  Vec3 position = around * torus_major_radius + normal * torus_minor_radius;
  Vec3 tangent{-std::sin(phi), 0, -std::cos(phi)};
  return {position, normal, tangent, u, v};
}

Vertex cylinder_side_vertex(double u, double v) {
  double phi = two_pi * u;
  Vec3 normal{std::cos(phi), 0, -std::sin(phi)};
  Vec3 position{normal.x, 2 * v - 1, normal.z};
  return {position, normal, Vec3{-std::sin(phi), 0, -std::cos(phi)}, u, v};
}

}  // namespace

std::string_view geometry_name(GeometryKind kind) {
  for (const NamedKind& entry : kinds)
    if (entry.kind == kind) return entry.name;
  MPSHADE_UNREACHABLE("unknown GeometryKind");
}

std::ostream& operator<<(std::ostream& out, GeometryKind kind) { return out << geometry_name(kind); }

std::optional<GeometryKind> parse_geometry(std::string_view name) {
  for (const NamedKind& entry : kinds)
    if (entry.name == name) return entry.kind;
  return std::nullopt;
}

std::string geometry_names() {
  std::string names;
  for (const NamedKind& entry : kinds) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

Mesh tessellate(GeometryKind kind, const Tessellation& tessellation) {
  MPSHADE_ASSERT(tessellation.segments >= 3 && tessellation.rings >= 2, "tessellation too coarse");
  Mesh mesh;
  switch (kind) {
    case GeometryKind::quad:
      // Exactly two triangles: the quad is the screen-filling test surface, so no interior vertices.
      append_patch(mesh, 1, 1, flat_face({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}));
      break;
    case GeometryKind::plane:
      append_patch(
          mesh, 1, 1,
          flat_face({-plane_half_size, 0, plane_half_size}, {2 * plane_half_size, 0, 0}, {0, 0, -2 * plane_half_size}));
      break;
    case GeometryKind::sphere: append_patch(mesh, tessellation.segments, tessellation.rings, sphere_vertex); break;
    case GeometryKind::torus: append_patch(mesh, tessellation.segments, tessellation.rings, torus_vertex); break;
    case GeometryKind::cube:
      // Six faces of [-1,1]³, each with s, t ∈ [0,1] running right and up as seen from outside.
      append_patch(mesh, 1, 1, flat_face({-1, -1, 1}, {2, 0, 0}, {0, 2, 0}));   // +z
      append_patch(mesh, 1, 1, flat_face({1, -1, -1}, {-2, 0, 0}, {0, 2, 0}));  // −z
      append_patch(mesh, 1, 1, flat_face({1, -1, 1}, {0, 0, -2}, {0, 2, 0}));   // +x
      append_patch(mesh, 1, 1, flat_face({-1, -1, -1}, {0, 0, 2}, {0, 2, 0}));  // −x
      append_patch(mesh, 1, 1, flat_face({-1, 1, 1}, {2, 0, 0}, {0, 0, -2}));   // +y
      append_patch(mesh, 1, 1, flat_face({-1, -1, -1}, {2, 0, 0}, {0, 0, 2}));  // −y
      break;
    case GeometryKind::cylinder:
      // Radius 1 around y, y ∈ [-1, 1], with flat caps (s, t = (x+1)/2 and (1 − z)/2 on the top cap).
      append_patch(mesh, tessellation.segments, 1, cylinder_side_vertex);
      append_patch(mesh, tessellation.segments, 1, [](double u, double v) {
        // The radius shrinks with v so that the grid winds counter-clockwise seen from above.
        double phi = two_pi * u, radius = 1 - v;
        Vec3 position{radius * std::cos(phi), 1, -radius * std::sin(phi)};
        return Vertex{position, {0, 1, 0}, {1, 0, 0}, (position.x + 1) / 2, (1 - position.z) / 2};
      });
      append_patch(mesh, tessellation.segments, 1, [](double u, double v) {
        double phi = two_pi * u, radius = v;
        Vec3 position{radius * std::cos(phi), -1, -radius * std::sin(phi)};
        return Vertex{position, {0, -1, 0}, {1, 0, 0}, (position.x + 1) / 2, (position.z + 1) / 2};
      });
      break;
  }
  return mesh;
}

Mesh transform_mesh(const Mesh& mesh, const Matrix4& object_to_world) {
  Matrix4 inverse_matrix = inverse(object_to_world);
  Mesh result = mesh;
  for (Vertex& vertex : result.vertices) {
    vertex.position = transform_point(vertex.position, object_to_world);
    vertex.normal = normalize(transform_normal(vertex.normal, inverse_matrix));
    vertex.tangent = normalize(transform_direction(vertex.tangent, object_to_world));
  }
  return result;
}

}  // namespace mpshade::scene
