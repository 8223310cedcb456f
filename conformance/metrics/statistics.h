// Pooling a per-pixel error map into the numbers FLIP reports.
//
// mean, min, max; the weighted median and weighted first and third quartiles, in which each pixel weighs
// its own error (so they tell where the visible error mass is, not where most pixels are): with the values
// sorted ascending, the weighted p-quantile is the first v_k whose running sum v_1 + … + v_k exceeds
// p·(v_1 + … + v_n), and 0 when every value is 0 (as the FLIP tool computes it); and a 100-bin histogram
// of [0,1] (bin ⌊100·v⌋, 1.0 in the last bin).
#pragma once

#include <array>
#include <cstddef>

#include "conformance/metrics/plane.h"

namespace mpshade::metrics {

struct ErrorStatistics {
  double mean = 0, weighted_median = 0, q1 = 0, q3 = 0, min = 0, max = 0;
  std::array<std::size_t, 100> histogram{};
};

ErrorStatistics summarize(const Plane& error_map);
double weighted_quantile(const Plane& error_map, double p);

}  // namespace mpshade::metrics
