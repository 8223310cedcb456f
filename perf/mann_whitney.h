// The two-sided Mann-Whitney U test (Wilcoxon rank-sum test) of two independent samples, as `mpshade perf check`
// and `mpshade perf compare` use it to decide whether a benchmark's repetitions moved: the exact permutation
// distribution of the rank sum (ties included) for small samples, the normal approximation with tie and
// continuity corrections for larger ones.
#pragma once

#include <vector>

namespace mpshade::perf {

struct MannWhitneyResult {
  double u_first = 0;   // U of the first sample: pairs (x, y) with x > y, ties counting one half
  double u_second = 0;  // U of the second sample; u_first + u_second = n_first · n_second
  double p_value = 1;   // two-sided
  bool exact = false;   // the exact permutation distribution was used (else the normal approximation)
};

// Samples of at most this many values in total use the exact distribution.
inline constexpr int mann_whitney_exact_limit = 50;

// The test of `first` against `second`. Both must be non-empty and hold no NaN (MPSHADE_ASSERT).
// p is 1 when every value is equal (nothing to rank).
MannWhitneyResult mann_whitney_u(const std::vector<double>& first, const std::vector<double>& second);

// The same, choosing the method: exact (any size; the cost grows as n_total³) or the normal approximation.
MannWhitneyResult mann_whitney_u(const std::vector<double>& first, const std::vector<double>& second, bool exact);

// The median (the mean of the two middle values for an even count); MPSHADE_ASSERT on an empty sample.
double median_of(std::vector<double> values);

}  // namespace mpshade::perf
