// GL's sphere-map texture coordinates (OpenGL 4.5 compatibility profile §12.1.1, GL_SPHERE_MAP) on the
// eye-space reflection vector: the one formula of ISL's environment() shared by the reference
// interpreter and the pass simulator (the executor's GLSL program in core/gl/pass_executor.cpp spells
// the same steps at binary32).
#pragma once

#include "core/scene/camera.h"
#include "core/scene/vector_math.h"

namespace mpshade::reference {

struct SphereMapCoordinates {
  double s = 0, t = 0;
};

// With u the unit eye-space direction from the eye to the point (the constant (0, 0, −1) for an
// orthographic camera), n the unit eye-space normal and r = u − 2(n·u)n, m = 2·√(r.x² + r.y² + (r.z + 1)²):
// s = r.x/m + ½, t = r.y/m + ½. `position` and `normal` are in world space; `world_to_view` is
// scene::view_matrix(camera).
SphereMapCoordinates sphere_map_coordinates(const scene::Camera& camera, const scene::Matrix4& world_to_view,
                                            scene::Vec3 position, scene::Vec3 normal);

}  // namespace mpshade::reference
