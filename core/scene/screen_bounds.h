// The screen rectangle an object covers: where the executor and the simulator run bounding-box passes.
//
// Both oracles must touch exactly the same pixels, so the rectangle is computed once, here, from the
// object's world-space mesh and the camera.
#pragma once

#include "core/scene/geometry.h"
#include "core/scene/vector_math.h"

namespace mpshade::scene {

struct ScreenRectangle {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // window pixels; x1 and y1 are exclusive
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// The extent of the projected vertices, widened to whole pixels and clipped to the image. A mesh with a
// vertex on or behind the eye plane gets the whole image (its projection is unbounded).
ScreenRectangle screen_bounds(const Mesh& world_mesh, const Matrix4& world_to_clip, int width, int height);

}  // namespace mpshade::scene
