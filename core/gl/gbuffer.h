// The G-buffer: per-pixel geometric inputs of shading, rasterised once by OpenGL at binary32.
//
// The reference interpreter shades from these values, and the executor draws the same meshes with the
// same matrices, so geometry (rasterisation rules, tessellation, interpolation) cannot hide a shading
// difference. Only the attributes a scene's shaders use are rasterised and stored: an unused attribute
// costs neither a render target nor memory.
#pragma once

#include <array>
#include <vector>

#include "core/scene/scene.h"

namespace mpshade::gl {

struct AttributeSet {
  bool position = false;  // world-space surface point
  bool normal = false;    // world-space unit normal (interpolated, renormalised)
  bool tangent = false;   // world-space unit tangent ∂P/∂s (interpolated, renormalised)
  bool texcoord = false;  // s, t
  bool depth = false;     // window-space depth in [0, 1]
};

struct GBuffer {
  int width = 0;
  int height = 0;
  AttributeSet attributes;
  // Index of the scene object seen at each pixel, −1 where no surface is; always present.
  std::vector<int> object_index;
  // Each of the following is empty unless its attribute was requested. Pixels are row-major, bottom
  // row first (OpenGL order); pixel (x, y) has its centre at window coordinates (x + 0.5, y + 0.5).
  std::vector<std::array<float, 3>> position;
  std::vector<std::array<float, 3>> normal;
  std::vector<std::array<float, 3>> tangent;
  std::vector<std::array<float, 2>> texcoord;
  std::vector<float> depth;

  size_t pixel(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  }
  bool covered(int x, int y) const { return object_index[pixel(x, y)] >= 0; }
};

// Rasterises every object of the scene (or only scene.objects[only_object]) with the scene's camera into
// a width × height G-buffer. Requires a current OffscreenContext. Back faces are not culled (closed
// shapes hide them by depth). The pass simulator uses one G-buffer per object, each drawn alone, to
// replay the executor's per-object depth pre-pass.
GBuffer rasterize_gbuffer(const scene::Scene& scene, const AttributeSet& wanted, int only_object = -1);

}  // namespace mpshade::gl
