// The CPU ray caster: per-pixel geometric inputs computed from the analytic shapes, not from meshes.
//
// The GL G-buffer (core/gl/gbuffer.h) rasterises tessellated meshes; whole-scene checks against an
// independent renderer (POV-Ray, which also ray-traces analytic shapes) need the shapes themselves.
// One primary ray per pixel centre, no anti-aliasing; the result has the same layout as the GL G-buffer
// so the reference interpreter can shade either.
#pragma once

#include <optional>

#include "core/gl/gbuffer.h"
#include "core/scene/scene.h"

namespace mpshade::reference {

struct RayHit {
  double distance = 0;  // along the (unit) world-space ray
  scene::Vec3 position;
  scene::Vec3 normal;   // outward, unit
  scene::Vec3 tangent;  // ∂P/∂s, unit
  double s = 0, t = 0;
};

// The nearest hit of the ray origin + λ·direction (λ > 0, direction of unit length) with one object.
std::optional<RayHit> intersect_object(const scene::SceneObject& object, scene::Vec3 origin, scene::Vec3 direction);

// The nearest hit over all objects of the primary ray through pixel (x, y)'s centre (row 0 at the
// bottom), with `clip_to_world` the inverse of the camera's world-to-clip matrix. object is −1 on a miss.
struct PixelHit {
  int object = -1;
  std::optional<RayHit> hit;
};
PixelHit cast_primary_ray(const scene::Scene& scene, const scene::Matrix4& clip_to_world, int x, int y);
// The inverse of the scene camera's world-to-clip matrix for the scene's image aspect.
scene::Matrix4 clip_to_world(const scene::Scene& scene);

// Every pixel's nearest hit over all objects, with all attributes filled (position, normal, tangent,
// texcoord, window depth as OpenGL would compute it for that point).
gl::GBuffer ray_cast_gbuffer(const scene::Scene& scene);

}  // namespace mpshade::reference
