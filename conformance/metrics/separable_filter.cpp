// Separable filtering: a horizontal pass over rows padded by edge replication, then a vertical pass; both
// accumulate one tap at a time over contiguous rows, so the compiler vectorises the inner loops.
#include "conformance/metrics/separable_filter.h"

#include <algorithm>
#include <string>

#include "core/support/internal_error.h"

namespace mpshade::metrics {

Plane filter_separable(const Plane& input, std::span<const double> horizontal, std::span<const double> vertical) {
  MPSHADE_ASSERT(horizontal.size() % 2 == 1 && vertical.size() % 2 == 1, "filter kernels must have odd sizes, got " +
                                                                             std::to_string(horizontal.size()) +
                                                                             " and " + std::to_string(vertical.size()));
  const int width = input.width;
  const int height = input.height;
  const int horizontal_radius = static_cast<int>(horizontal.size() / 2);
  const int vertical_radius = static_cast<int>(vertical.size() / 2);

  // The intermediate image is scratch kept per thread: a fresh 2 MB buffer per call (512 × 512 doubles) costs
  // more in page faults and zeroing than the filtering itself.
  thread_local std::vector<double> rows;
  rows.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0);
  std::vector<double> padded(static_cast<std::size_t>(width + 2 * horizontal_radius));
  for (int y = 0; y < height; ++y) {
    const double* source = &input.values[static_cast<std::size_t>(y) * width];
    for (int x = -horizontal_radius; x < width + horizontal_radius; ++x) {
      padded[x + horizontal_radius] = source[std::clamp(x, 0, width - 1)];
    }
    // Tap by tap over the whole row (not pixel by pixel over the taps): the inner loop is then an axpy the
    // compiler vectorises, where a per-pixel sum is a reduction it may not reorder.
    double* target = &rows[static_cast<std::size_t>(y) * width];
    for (std::size_t tap = 0; tap < horizontal.size(); ++tap) {
      const double weight = horizontal[tap];
      const double* source = &padded[tap];
      for (int x = 0; x < width; ++x) target[x] += weight * source[x];
    }
  }

  Plane result(width, height);
  for (int y = 0; y < height; ++y) {
    double* target = &result.values[static_cast<std::size_t>(y) * width];
    for (int tap = 0; tap < static_cast<int>(vertical.size()); ++tap) {
      const int source_row = std::clamp(y + tap - vertical_radius, 0, height - 1);
      const double* source = &rows[static_cast<std::size_t>(source_row) * width];
      const double weight = vertical[tap];
      for (int x = 0; x < width; ++x) target[x] += weight * source[x];
    }
  }
  return result;
}

}  // namespace mpshade::metrics
