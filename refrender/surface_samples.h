// The per-pixel geometric inputs the reference interpreter reads, in fp64: either widened from a
// G-buffer (GL-rasterised at binary32, core/gl/gbuffer.h) or computed by the analytic ray caster
// without the binary32 storage step, so that closed-form checks (Lambert on a sphere to 1e-9) see the
// analytic normals themselves.
#pragma once

#include <array>
#include <vector>

#include "core/gl/gbuffer.h"
#include "core/scene/scene.h"

namespace mpshade::reference {

struct SurfaceSamples {
  int width = 0;
  int height = 0;
  gl::AttributeSet attributes;  // which of position, normal, texcoord are filled
  // Row-major, bottom row first, as the G-buffer. object_index −1: no surface.
  std::vector<int> object_index;
  std::vector<scene::Vec3> position;            // world space
  std::vector<scene::Vec3> normal;              // world space, unit
  std::vector<std::array<double, 2>> texcoord;  // s, t

  size_t pixel(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  }
};

// The G-buffer's values widened to fp64; normals renormalised in fp64.
SurfaceSamples widen_gbuffer(const gl::GBuffer& gbuffer);

// One primary ray per pixel centre through the scene's camera (the rays of ray_cast_gbuffer), the
// nearest analytic hit kept in fp64: position, normal and s, t exactly as intersect_object gives them.
SurfaceSamples ray_cast_samples(const scene::Scene& scene);

}  // namespace mpshade::reference
