// The sphere-map formula of environment() (see sphere_map.h).
#include "refrender/sphere_map.h"

#include <cmath>

namespace mpshade::reference {

SphereMapCoordinates sphere_map_coordinates(const scene::Camera& camera, const scene::Matrix4& world_to_view,
                                            scene::Vec3 position, scene::Vec3 normal) {
  scene::Vec3 eye_position = scene::transform_point(position, world_to_view);
  scene::Vec3 u =
      camera.projection == scene::Projection::orthographic ? scene::Vec3{0, 0, -1} : scene::normalize(eye_position);
  scene::Vec3 n = scene::normalize(scene::transform_direction(normal, world_to_view));
  scene::Vec3 r = u - n * (2 * scene::dot(n, u));
  double m = 2 * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1) * (r.z + 1));
  return {r.x / m + 0.5, r.y / m + 0.5};
}

}  // namespace mpshade::reference
