// A single-channel image of doubles: one per-pixel quantity (a colour channel, a FLIP map, a filter result).
// Same layout as core/image/image.h: row by row, top row first. Double, not float, because FLIP takes the
// square root of feature differences: a float rounding residue of 1e-8 in a derivative filter over a flat
// area would become a feature term of 1e-4, and a visible bias in the mean.
#pragma once

#include <cstddef>
#include <vector>

namespace mpshade::metrics {

struct Plane {
  int width = 0;
  int height = 0;
  std::vector<double> values;

  Plane() = default;
  Plane(int plane_width, int plane_height, double fill = 0.0)
      : width(plane_width),
        height(plane_height),
        values(static_cast<std::size_t>(plane_width) * static_cast<std::size_t>(plane_height), fill) {}

  // Gives the plane this size, keeping its storage when the size is already right (the values are then
  // stale: callers overwrite every one). Lets a workspace reuse memory across images of one size.
  void reshape(int plane_width, int plane_height) {
    if (plane_width == width && plane_height == height) return;
    *this = Plane(plane_width, plane_height);
  }

  double& at(int x, int y) { return values[static_cast<std::size_t>(y) * width + x]; }
  double at(int x, int y) const { return values[static_cast<std::size_t>(y) * width + x]; }
};

}  // namespace mpshade::metrics
