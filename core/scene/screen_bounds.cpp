// Projects a mesh's vertices and takes their pixel extent.
#include "core/scene/screen_bounds.h"

#include <algorithm>
#include <cmath>

namespace mpshade::scene {

ScreenRectangle screen_bounds(const Mesh& world_mesh, const Matrix4& world_to_clip, int width, int height) {
  double low_x = 1, low_y = 1, high_x = -1, high_y = -1;
  for (const Vertex& vertex : world_mesh.vertices) {
    Vec4 clip = Vec4{vertex.position.x, vertex.position.y, vertex.position.z, 1} * world_to_clip;
    if (clip.w <= 0) return {0, 0, width, height};
    low_x = std::min(low_x, clip.x / clip.w);
    high_x = std::max(high_x, clip.x / clip.w);
    low_y = std::min(low_y, clip.y / clip.w);
    high_y = std::max(high_y, clip.y / clip.w);
  }
  auto to_pixels = [](double ndc, int size) { return (std::clamp(ndc, -1.0, 1.0) + 1) / 2 * size; };
  ScreenRectangle r;
  r.x0 = static_cast<int>(std::floor(to_pixels(low_x, width)));
  r.x1 = static_cast<int>(std::ceil(to_pixels(high_x, width)));
  r.y0 = static_cast<int>(std::floor(to_pixels(low_y, height)));
  r.y1 = static_cast<int>(std::ceil(to_pixels(high_y, height)));
  if (r.x1 <= r.x0 || r.y1 <= r.y0) return {};
  return r;
}

}  // namespace mpshade::scene
