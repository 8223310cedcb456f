// The lighting built-ins ambient(), diffuse() and specular(e): one set of formulas, in fp64, that the
// reference interpreter and the pass simulator evaluate and the executor's fragment-lighting program
// (core/gl) implements in GLSL. The formulas are written out in refrender/README.md ("Lighting").
#pragma once

#include <vector>

#include "core/scene/camera.h"
#include "core/scene/scene.h"

namespace mpshade::reference {

struct LightingResult {
  double r = 0, g = 0, b = 0, a = 1;
};

// The direction toward the light at surface point `position` (unit length; zero for an ambient light,
// or when a point light sits exactly at the surface point).
scene::Vec3 direction_to_light(const scene::Light& light, scene::Vec3 position);
// The direction toward the viewer: toward the eye for a perspective camera, the constant −(view
// direction) for an orthographic one.
scene::Vec3 direction_to_viewer(const scene::Camera& camera, scene::Vec3 position);

// Σ over ambient lights of colour · intensity.
LightingResult ambient_light(const std::vector<scene::Light>& lights);
// Σ over distant and point lights of colour · intensity · max(0, N·L).
LightingResult diffuse_light(const std::vector<scene::Light>& lights, scene::Vec3 position, scene::Vec3 normal);
// Σ over distant and point lights with N·L > 0 of colour · intensity · max(0, N·H)^exponent, with
// H = normalize(L + V).
LightingResult specular_light(const std::vector<scene::Light>& lights, const scene::Camera& camera,
                              scene::Vec3 position, scene::Vec3 normal, double exponent);

}  // namespace mpshade::reference
