// The fp64 lighting formulas (refrender/README.md, "Lighting").
#include "refrender/lighting.h"

#include <cmath>

namespace mpshade::reference {

using scene::Vec3;

Vec3 direction_to_light(const scene::Light& light, Vec3 position) {
  switch (light.kind) {
    case scene::LightKind::ambient: return {0, 0, 0};
    case scene::LightKind::distant: {
      const auto& row = light.shadermatrix[2];
      return scene::normalize({row[0], row[1], row[2]});
    }
    case scene::LightKind::point: {
      const auto& row = light.shadermatrix[3];
      return scene::normalize(Vec3{row[0], row[1], row[2]} - position);
    }
  }
  return {0, 0, 0};
}

Vec3 direction_to_viewer(const scene::Camera& camera, Vec3 position) {
  if (camera.projection == scene::Projection::orthographic) return scene::normalize(camera.eye - camera.target);
  return scene::normalize(camera.eye - position);
}

namespace {
void accumulate(LightingResult& sum, const scene::Light& light, double weight) {
  sum.r += light.colour.x * light.intensity * weight;
  sum.g += light.colour.y * light.intensity * weight;
  sum.b += light.colour.z * light.intensity * weight;
}
}  // namespace

LightingResult ambient_light(const std::vector<scene::Light>& lights) {
  LightingResult sum;
  for (const scene::Light& light : lights)
    if (light.kind == scene::LightKind::ambient) accumulate(sum, light, 1);
  return sum;
}

LightingResult diffuse_light(const std::vector<scene::Light>& lights, Vec3 position, Vec3 normal) {
  LightingResult sum;
  for (const scene::Light& light : lights) {
    if (light.kind == scene::LightKind::ambient) continue;
    accumulate(sum, light, std::fmax(0.0, scene::dot(normal, direction_to_light(light, position))));
  }
  return sum;
}

LightingResult specular_light(const std::vector<scene::Light>& lights, const scene::Camera& camera, Vec3 position,
                              Vec3 normal, double exponent) {
  LightingResult sum;
  Vec3 to_viewer = direction_to_viewer(camera, position);
  for (const scene::Light& light : lights) {
    if (light.kind == scene::LightKind::ambient) continue;
    Vec3 to_light = direction_to_light(light, position);
    if (scene::dot(normal, to_light) <= 0) continue;
    Vec3 half = scene::normalize(to_light + to_viewer);
    accumulate(sum, light, std::pow(std::fmax(0.0, scene::dot(normal, half)), exponent));
  }
  return sum;
}

}  // namespace mpshade::reference
