// Nearest-rank quantiles of a list of measurements: the one definition used by every summary mpshade
// prints (frame times of render --frames, the sweep report's error quantiles, the benchmarks' spreads).
#pragma once

#include <vector>

namespace mpshade {

// The p-quantile (0 < p ≤ 1) by nearest rank: the ⌈p·n⌉-th smallest value; 0 for no values. The median of
// an even count is therefore the lower of the two middle values, always one of the measurements.
double nearest_rank(std::vector<double> values, double p);

struct Quantiles {
  int count = 0;
  double min = 0, median = 0, p95 = 0, max = 0;  // all 0 for no values
};

Quantiles quantiles_of(const std::vector<double>& values);

}  // namespace mpshade
