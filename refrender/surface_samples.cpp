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
  double aspect = static_cast<double>(scene.width) / scene.height;
  scene::Matrix4 world_to_clip = scene::view_matrix(scene.camera) * scene::projection_matrix(scene.camera, aspect);
  scene::Matrix4 clip_to_world = scene::inverse(world_to_clip);
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      // The pixel centre on the near and far planes, unprojected (as ray_cast_gbuffer does).
      double ndc_x = 2 * (x + 0.5) / scene.width - 1, ndc_y = 2 * (y + 0.5) / scene.height - 1;
      scene::Vec3 near_point = scene::transform_point({ndc_x, ndc_y, -1}, clip_to_world);
      scene::Vec3 far_point = scene::transform_point({ndc_x, ndc_y, 1}, clip_to_world);
      scene::Vec3 direction = scene::normalize(far_point - near_point);
      std::optional<RayHit> nearest;
      int nearest_object = -1;
      for (size_t index = 0; index < scene.objects.size(); ++index) {
        std::optional<RayHit> hit = intersect_object(scene.objects[index], near_point, direction);
        if (hit && (!nearest || hit->distance < nearest->distance)) {
          nearest = hit;
          nearest_object = static_cast<int>(index);
        }
      }
      out.object_index.push_back(nearest_object);
      RayHit hit = nearest.value_or(RayHit{});
      out.position.push_back(hit.position);
      out.normal.push_back(hit.normal);
      out.texcoord.push_back({hit.s, hit.t});
    }
  return out;
}

}  // namespace mpshade::reference
