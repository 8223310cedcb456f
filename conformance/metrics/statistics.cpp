// Pooling of an error map (definitions in statistics.h).
#include "conformance/metrics/statistics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/support/internal_error.h"

namespace mpshade::metrics {

namespace {

double weighted_quantile_of_sorted(const std::vector<double>& sorted, double total, double p) {
  if (total <= 0) return 0;
  double running = 0;
  for (double value : sorted) {
    running += value;
    if (running > p * total) return value;
  }
  return sorted.back();  // only reachable through rounding at p = 1
}

}  // namespace

double weighted_quantile(const Plane& error_map, double p) {
  std::vector<double> sorted = error_map.values;
  std::sort(sorted.begin(), sorted.end());
  double total = 0;
  for (double value : sorted) total += value;
  return weighted_quantile_of_sorted(sorted, total, p);
}

ErrorStatistics summarize(const Plane& error_map) {
  MPSHADE_ASSERT(!error_map.values.empty(), "statistics of an empty error map");
  std::vector<double> sorted = error_map.values;
  std::sort(sorted.begin(), sorted.end());
  ErrorStatistics statistics;
  double total = 0;
  for (double value : sorted) {
    total += value;
    const int bin = std::clamp(static_cast<int>(std::floor(value * 100.0)), 0, 99);
    ++statistics.histogram[bin];
  }
  statistics.mean = total / static_cast<double>(sorted.size());
  statistics.min = sorted.front();
  statistics.max = sorted.back();
  statistics.weighted_median = weighted_quantile_of_sorted(sorted, total, 0.5);
  statistics.q1 = weighted_quantile_of_sorted(sorted, total, 0.25);
  statistics.q3 = weighted_quantile_of_sorted(sorted, total, 0.75);
  return statistics;
}

}  // namespace mpshade::metrics
