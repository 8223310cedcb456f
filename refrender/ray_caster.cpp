// Ray intersections with the analytic shapes of core/scene/README.md, in object space.
#include "refrender/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mpshade::reference {

namespace {

using scene::Vec3;

constexpr double epsilon = 1e-9;
constexpr double two_pi = 2 * std::numbers::pi;
constexpr double torus_major = 0.7, torus_minor = 0.3, plane_half_size = 4;

// Angle around +y measured from +x toward −z, in [0, 2π): the φ of the sphere, torus and cylinder.
double around_y(double x, double z) {
  double phi = std::atan2(-z, x);
  return phi < 0 ? phi + two_pi : phi;
}

Vec3 tangent_around_y(double phi) { return {-std::sin(phi), 0, -std::cos(phi)}; }

struct LocalHit {
  double lambda;
  Vec3 position, normal, tangent;
  double s, t;
};

void keep_nearest(std::optional<LocalHit>& best, const LocalHit& candidate) {
  if (candidate.lambda > epsilon && (!best || candidate.lambda < best->lambda)) best = candidate;
}

std::optional<LocalHit> flat_square(Vec3 o, Vec3 d, int axis, double level, double half, Vec3 normal, Vec3 tangent,
                                    double (*s_of)(Vec3), double (*t_of)(Vec3)) {
  double oc[3] = {o.x, o.y, o.z}, dc[3] = {d.x, d.y, d.z};
  if (std::abs(dc[axis]) < 1e-300) return std::nullopt;
  double lambda = (level - oc[axis]) / dc[axis];
  Vec3 p = o + d * lambda;
  double pc[3] = {p.x, p.y, p.z};
  for (int a = 0; a < 3; ++a)
    if (a != axis && std::abs(pc[a]) > half) return std::nullopt;
  return LocalHit{lambda, p, normal, tangent, s_of(p), t_of(p)};
}

std::optional<LocalHit> intersect_sphere(Vec3 o, Vec3 d) {
  double b = scene::dot(o, d), c = scene::dot(o, o) - 1, a = scene::dot(d, d);
  double discriminant = b * b - a * c;
  if (discriminant < 0) return std::nullopt;
  std::optional<LocalHit> best;
  for (double sign : {-1.0, 1.0}) {
    double lambda = (-b + sign * std::sqrt(discriminant)) / a;
    Vec3 p = o + d * lambda;
    double phi = around_y(p.x, p.z);
    double theta = std::acos(std::clamp(-p.y, -1.0, 1.0));
    keep_nearest(best, {lambda, p, scene::normalize(p), tangent_around_y(phi), phi / two_pi, theta / std::numbers::pi});
  }
  return best;
}

double torus_function(Vec3 p) {
  double ring = std::hypot(p.x, p.z) - torus_major;
  return ring * ring + p.y * p.y - torus_minor * torus_minor;
}

std::optional<LocalHit> intersect_torus(Vec3 o, Vec3 d) {
  // March along the ray in steps shorter than the tube can hide in, then bisect the first sign change:
  // robust where a closed-form quartic loses digits, and exact to 1e-12 in λ.
  double length = scene::length(d);
  // Only the part of the ray inside the torus's bounding sphere (radius 1) can hit it.
  double b = scene::dot(o, d), a = scene::dot(d, d), c = scene::dot(o, o) - 1.0;
  double discriminant = b * b - a * c;
  if (discriminant < 0) return std::nullopt;
  double enter = std::max(epsilon, (-b - std::sqrt(discriminant)) / a), leave = (-b + std::sqrt(discriminant)) / a;
  if (leave <= enter) return std::nullopt;
  double step = 0.01 / length;
  double previous_lambda = enter, previous_value = torus_function(o + d * enter);
  for (double lambda = enter + step; lambda <= leave + step; lambda += step) {
    double value = torus_function(o + d * lambda);
    if ((previous_value > 0) != (value > 0)) {
      double low = previous_lambda, high = lambda;
      for (int iteration = 0; iteration < 80; ++iteration) {
        double middle = 0.5 * (low + high);
        if ((torus_function(o + d * middle) > 0) == (previous_value > 0))
          low = middle;
        else
          high = middle;
      }
      double hit = 0.5 * (low + high);
      Vec3 p = o + d * hit;
      double phi = around_y(p.x, p.z);
      Vec3 around{std::cos(phi), 0, -std::sin(phi)};
      Vec3 from_core = p - around * torus_major;
      double psi = std::atan2(from_core.y, scene::dot(from_core, around));
      if (psi < 0) psi += two_pi;
      return LocalHit{hit, p, scene::normalize(from_core), tangent_around_y(phi), phi / two_pi, psi / two_pi};
    }
    previous_lambda = lambda;
    previous_value = value;
  }
  return std::nullopt;
}

std::optional<LocalHit> intersect_cube(Vec3 o, Vec3 d) {
  std::optional<LocalHit> best;
  auto face = [&](int axis, double sign, Vec3 normal, Vec3 tangent, double (*s_of)(Vec3), double (*t_of)(Vec3)) {
    if (auto hit = flat_square(o, d, axis, sign, 1.0, normal, tangent, s_of, t_of)) keep_nearest(best, *hit);
  };
  face(
      2, 1, {0, 0, 1}, {1, 0, 0}, [](Vec3 p) { return (p.x + 1) / 2; }, [](Vec3 p) { return (p.y + 1) / 2; });
  face(
      2, -1, {0, 0, -1}, {-1, 0, 0}, [](Vec3 p) { return (1 - p.x) / 2; }, [](Vec3 p) { return (p.y + 1) / 2; });
  face(
      0, 1, {1, 0, 0}, {0, 0, -1}, [](Vec3 p) { return (1 - p.z) / 2; }, [](Vec3 p) { return (p.y + 1) / 2; });
  face(
      0, -1, {-1, 0, 0}, {0, 0, 1}, [](Vec3 p) { return (p.z + 1) / 2; }, [](Vec3 p) { return (p.y + 1) / 2; });
  face(
      1, 1, {0, 1, 0}, {1, 0, 0}, [](Vec3 p) { return (p.x + 1) / 2; }, [](Vec3 p) { return (1 - p.z) / 2; });
  face(
      1, -1, {0, -1, 0}, {1, 0, 0}, [](Vec3 p) { return (p.x + 1) / 2; }, [](Vec3 p) { return (p.z + 1) / 2; });
  return best;
}

std::optional<LocalHit> intersect_cylinder(Vec3 o, Vec3 d) {
  std::optional<LocalHit> best;
  double a = d.x * d.x + d.z * d.z, b = o.x * d.x + o.z * d.z, c = o.x * o.x + o.z * o.z - 1;
  double discriminant = b * b - a * c;
  if (a > 1e-300 && discriminant >= 0) {
    for (double sign : {-1.0, 1.0}) {
      double lambda = (-b + sign * std::sqrt(discriminant)) / a;
      Vec3 p = o + d * lambda;
      if (std::abs(p.y) > 1) continue;
      double phi = around_y(p.x, p.z);
      keep_nearest(best,
                   {lambda, p, scene::normalize({p.x, 0, p.z}), tangent_around_y(phi), phi / two_pi, (p.y + 1) / 2});
    }
  }
  for (double level : {1.0, -1.0}) {
    if (std::abs(d.y) < 1e-300) break;
    double lambda = (level - o.y) / d.y;
    Vec3 p = o + d * lambda;
    if (p.x * p.x + p.z * p.z > 1) continue;
    double t = level > 0 ? (1 - p.z) / 2 : (p.z + 1) / 2;
    keep_nearest(best, {lambda, p, {0, level, 0}, {1, 0, 0}, (p.x + 1) / 2, t});
  }
  return best;
}

}  // namespace

std::optional<RayHit> intersect_object(const scene::SceneObject& object, Vec3 origin, Vec3 direction) {
  scene::Matrix4 world_to_object = scene::inverse(object.object_to_world);
  Vec3 o = scene::transform_point(origin, world_to_object);
  Vec3 d = scene::transform_direction(direction, world_to_object);  // not unit: λ stays the world distance
  std::optional<LocalHit> local;
  switch (object.geometry) {
    case scene::GeometryKind::quad:
      local = flat_square(
          o, d, 2, 0, 1, {0, 0, 1}, {1, 0, 0}, [](Vec3 p) { return (p.x + 1) / 2; },
          [](Vec3 p) { return (p.y + 1) / 2; });
      break;
    case scene::GeometryKind::plane:
      local = flat_square(
          o, d, 1, 0, plane_half_size, {0, 1, 0}, {1, 0, 0},
          [](Vec3 p) { return (p.x + plane_half_size) / (2 * plane_half_size); },
          [](Vec3 p) { return (plane_half_size - p.z) / (2 * plane_half_size); });
      break;
    case scene::GeometryKind::sphere: local = intersect_sphere(o, d); break;
    case scene::GeometryKind::torus: local = intersect_torus(o, d); break;
    case scene::GeometryKind::cube: local = intersect_cube(o, d); break;
    case scene::GeometryKind::cylinder: local = intersect_cylinder(o, d); break;
  }
  if (!local || local->lambda <= epsilon) return std::nullopt;
  RayHit hit;
  hit.distance = local->lambda;
  hit.position = scene::transform_point(local->position, object.object_to_world);
  hit.normal = scene::normalize(scene::transform_normal(local->normal, world_to_object));
  hit.tangent = scene::normalize(scene::transform_direction(local->tangent, object.object_to_world));
  hit.s = local->s;
  hit.t = local->t;
  return hit;
}

PixelHit cast_primary_ray(const scene::Scene& scene, const scene::Matrix4& clip_to_world, int x, int y) {
  // The pixel centre on the near and far planes, unprojected: the primary ray of that pixel.
  double ndc_x = 2 * (x + 0.5) / scene.width - 1, ndc_y = 2 * (y + 0.5) / scene.height - 1;
  Vec3 near_point = scene::transform_point({ndc_x, ndc_y, -1}, clip_to_world);
  Vec3 far_point = scene::transform_point({ndc_x, ndc_y, 1}, clip_to_world);
  Vec3 direction = scene::normalize(far_point - near_point);
  PixelHit nearest;
  for (size_t index = 0; index < scene.objects.size(); ++index) {
    std::optional<RayHit> hit = intersect_object(scene.objects[index], near_point, direction);
    if (hit && (!nearest.hit || hit->distance < nearest.hit->distance)) {
      nearest.hit = hit;
      nearest.object = static_cast<int>(index);
    }
  }
  return nearest;
}

scene::Matrix4 clip_to_world(const scene::Scene& scene) {
  double aspect = static_cast<double>(scene.width) / scene.height;
  return scene::inverse(scene::view_matrix(scene.camera) * scene::projection_matrix(scene.camera, aspect));
}

gl::GBuffer ray_cast_gbuffer(const scene::Scene& scene) {
  gl::GBuffer g;
  g.width = scene.width;
  g.height = scene.height;
  g.attributes = {true, true, true, true, true};
  double aspect = static_cast<double>(scene.width) / scene.height;
  const scene::Matrix4 world_to_clip =  // for the window depth of each hit
      scene::view_matrix(scene.camera) * scene::projection_matrix(scene.camera, aspect);
  const scene::Matrix4 unproject = clip_to_world(scene);
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      PixelHit pixel = cast_primary_ray(scene, unproject, x, y);
      const std::optional<RayHit>& nearest = pixel.hit;
      int nearest_object = pixel.object;
      g.object_index.push_back(nearest_object);
      auto f = [](double v) { return static_cast<float>(v); };
      if (!nearest) {
        g.position.push_back({0, 0, 0});
        g.normal.push_back({0, 0, 0});
        g.tangent.push_back({0, 0, 0});
        g.texcoord.push_back({0, 0});
        g.depth.push_back(1.0f);
        continue;
      }
      g.position.push_back({f(nearest->position.x), f(nearest->position.y), f(nearest->position.z)});
      g.normal.push_back({f(nearest->normal.x), f(nearest->normal.y), f(nearest->normal.z)});
      g.tangent.push_back({f(nearest->tangent.x), f(nearest->tangent.y), f(nearest->tangent.z)});
      g.texcoord.push_back({f(nearest->s), f(nearest->t)});
      scene::Vec4 clip = scene::Vec4{nearest->position.x, nearest->position.y, nearest->position.z, 1} * world_to_clip;
      g.depth.push_back(f((clip.z / clip.w + 1) / 2));  // glDepthRange(0, 1)
    }
  return g;
}

}  // namespace mpshade::reference
