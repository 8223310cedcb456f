// Per-pixel fp64 surface samples (see surface_samples.h).
#include "refrender/surface_samples.h"

#include <optional>

#include "refrender/ray_caster.h"

namespace mpshade::reference {

SurfaceSamples widen_gbuffer(const gl::GBuffer& g) {
  SurfaceSamples out;
  out.width = g.width;
  out.height = g.height;
  out.object_index = g.object_index;
  out.attributes.position = !g.position.empty();
  out.attributes.normal = !g.normal.empty();
  out.attributes.texcoord = !g.texcoord.empty();
  for (const auto& p : g.position) out.position.push_back({p[0], p[1], p[2]});
  for (const auto& n : g.normal) out.normal.push_back(scene::normalize({n[0], n[1], n[2]}));
  for (const auto& st : g.texcoord) out.texcoord.push_back({st[0], st[1]});
  return out;
}

SurfaceSamples ray_cast_samples(const scene::Scene& scene) {
  SurfaceSamples out;
  out.width = scene.width;
  out.height = scene.height;
  out.attributes = {true, true, false, true, false};
  const scene::Matrix4 unproject = clip_to_world(scene);
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      PixelHit pixel = cast_primary_ray(scene, unproject, x, y);
      const std::optional<RayHit>& nearest = pixel.hit;
      int nearest_object = pixel.object;
      out.object_index.push_back(nearest_object);
      RayHit hit = nearest.value_or(RayHit{});
      out.position.push_back(hit.position);
      out.normal.push_back(hit.normal);
      out.texcoord.push_back({hit.s, hit.t});
    }
  return out;
}

}  // namespace mpshade::reference
