// Separable filtering: a horizontal pass over rows padded by edge replication, then a vertical pass; both
// accumulate one tap at a time over contiguous rows, so the compiler vectorises the inner loops.
#include "conformance/metrics/separable_filter.h"

#include <algorithm>
#include <string>

#include "core/support/internal_error.h"

namespace mpshade::metrics {

void filter_separable(const Plane& input, std::span<const double> horizontal, std::span<const double> vertical,
                      Plane& output) {
  MPSHADE_ASSERT(horizontal.size() % 2 == 1 && vertical.size() % 2 == 1, "filter kernels must have odd sizes, got " +
                                                                             std::to_string(horizontal.size()) +
                                                                             " and " + std::to_string(vertical.size()));
  MPSHADE_ASSERT(&input != &output, "filter_separable cannot filter a plane in place");
  const int width = input.width;
  const int height = input.height;
  const std::size_t row_length = static_cast<std::size_t>(width);
  const int horizontal_radius = static_cast<int>(horizontal.size() / 2);
  const int vertical_radius = static_cast<int>(vertical.size() / 2);

  // The intermediate image is scratch kept per thread: a fresh 2 MB buffer per call (512 × 512 doubles) costs
  // more in page faults and zeroing than the filtering itself.
  thread_local std::vector<double> rows;
  rows.resize(row_length * static_cast<std::size_t>(height));
  std::vector<double> padded(static_cast<std::size_t>(width + 2 * horizontal_radius));
  for (int y = 0; y < height; ++y) {
    const double* source = &input.values[static_cast<std::size_t>(y) * row_length];
    for (int x = -horizontal_radius; x < width + horizontal_radius; ++x) {
      padded[x + horizontal_radius] = source[std::clamp(x, 0, width - 1)];
    }
    // Tap by tap over the whole row (not pixel by pixel over the taps): the inner loop is then an axpy the
    // compiler vectorises, where a per-pixel sum is a reduction it may not reorder. The first tap assigns.
    double* target = &rows[static_cast<std::size_t>(y) * row_length];
    for (std::size_t tap = 0; tap < horizontal.size(); ++tap) {
      const double weight = horizontal[tap];
      const double* shifted = &padded[tap];
      if (tap == 0) {
        for (int x = 0; x < width; ++x) target[x] = weight * shifted[x];
      } else {
        for (int x = 0; x < width; ++x) target[x] += weight * shifted[x];
      }
    }
  }

  output.reshape(width, height);
  for (int y = 0; y < height; ++y) {
    double* target = &output.values[static_cast<std::size_t>(y) * row_length];
    for (int tap = 0; tap < static_cast<int>(vertical.size()); ++tap) {
      const int source_row = std::clamp(y + tap - vertical_radius, 0, height - 1);
      const double* source = &rows[static_cast<std::size_t>(source_row) * row_length];
      const double weight = vertical[tap];
      if (tap == 0) {
        for (int x = 0; x < width; ++x) target[x] = weight * source[x];
      } else {
        for (int x = 0; x < width; ++x) target[x] += weight * source[x];
      }
    }
  }
}

Plane filter_separable(const Plane& input, std::span<const double> horizontal, std::span<const double> vertical) {
  Plane output;
  filter_separable(input, horizontal, vertical, output);
  return output;
}

}  // namespace mpshade::metrics
