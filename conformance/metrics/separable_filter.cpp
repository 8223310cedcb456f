// Separable filtering: a horizontal pass over rows padded by edge replication, then a vertical pass that
// accumulates whole rows (contiguous, so the compiler vectorises both inner loops).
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

  Plane rows(width, height);
  std::vector<double> padded(static_cast<std::size_t>(width + 2 * horizontal_radius));
  for (int y = 0; y < height; ++y) {
    const double* source = &input.values[static_cast<std::size_t>(y) * width];
    for (int x = -horizontal_radius; x < width + horizontal_radius; ++x) {
      padded[x + horizontal_radius] = source[std::clamp(x, 0, width - 1)];
    }
    double* target = &rows.values[static_cast<std::size_t>(y) * width];
    for (int x = 0; x < width; ++x) {
      double sum = 0.0;
      for (std::size_t tap = 0; tap < horizontal.size(); ++tap) sum += horizontal[tap] * padded[x + tap];
      target[x] = sum;
    }
  }

  Plane result(width, height);
  for (int y = 0; y < height; ++y) {
    double* target = &result.values[static_cast<std::size_t>(y) * width];
    for (int tap = 0; tap < static_cast<int>(vertical.size()); ++tap) {
      const int source_row = std::clamp(y + tap - vertical_radius, 0, height - 1);
      const double* source = &rows.values[static_cast<std::size_t>(source_row) * width];
      const double weight = vertical[tap];
      for (int x = 0; x < width; ++x) target[x] += weight * source[x];
    }
  }
  return result;
}

}  // namespace mpshade::metrics
