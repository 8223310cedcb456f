// The scene of the target tests that read the builtin ramp: a 16 × 4 quad, column x at s = (x + ½)/16.
#pragma once

#include "core/scene/scene.h"

namespace mpshade::select::testing_scenes {

inline scene::Scene ramp_scene() {
  scene::Scene scene;
  scene.width = 16;
  scene.height = 4;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  return scene;
}

// The ramp's value at column x.
inline double ramp(int x) { return (x + 0.5) / 16; }

}  // namespace mpshade::select::testing_scenes
