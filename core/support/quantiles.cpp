// Nearest-rank quantiles (see quantiles.h).
#include "core/support/quantiles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mpshade {

double nearest_rank(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  const std::size_t index = std::min(values.size(), std::max<std::size_t>(rank, 1)) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index), values.end());
  return values[index];
}

Quantiles quantiles_of(const std::vector<double>& values) {
  Quantiles q;
  q.count = static_cast<int>(values.size());
  if (values.empty()) return q;
  q.min = *std::min_element(values.begin(), values.end());
  q.median = nearest_rank(values, 0.5);
  q.p95 = nearest_rank(values, 0.95);
  q.max = *std::max_element(values.begin(), values.end());
  return q;
}

}  // namespace mpshade
