// The Mann-Whitney U test (see mann_whitney.h). Both methods work on doubled mid-ranks, which are integers
// (a tie group at positions i..j, counted from 1, has mid-rank (i + j) / 2), so the exact distribution is a
// count over integer sums and no rank is rounded.
#include "perf/mann_whitney.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "core/support/internal_error.h"

namespace mpshade::perf {

namespace {

struct Ranking {
  std::vector<long long> doubled_ranks;  // per value of the combined sample, first sample first
  double tie_term = 0;                   // Σ (t³ − t) over tie groups of size t
};

Ranking rank_combined(const std::vector<double>& first, const std::vector<double>& second) {
  std::vector<std::pair<double, std::size_t>> values;
  values.reserve(first.size() + second.size());
  for (double value : first) values.emplace_back(value, values.size());
  for (double value : second) values.emplace_back(value, values.size());
  std::sort(values.begin(), values.end());
  Ranking ranking;
  ranking.doubled_ranks.resize(values.size());
  for (std::size_t start = 0; start < values.size();) {
    std::size_t end = start;
    while (end + 1 < values.size() && values[end + 1].first == values[start].first) ++end;
    // Positions start+1 … end+1 share the mid-rank (start + end + 2) / 2.
    const auto doubled = static_cast<long long>(start + end + 2);
    for (std::size_t k = start; k <= end; ++k) ranking.doubled_ranks[values[k].second] = doubled;
    const double t = static_cast<double>(end - start + 1);
    ranking.tie_term += t * t * t - t;
    start = end + 1;
  }
  return ranking;
}

// Two-sided p of the doubled rank sum `observed` of the first n1 values under the permutation distribution:
// every n1-subset of the N doubled ranks is equally likely. counts[k][s] = subsets of size k with sum s.
double exact_p_value(const Ranking& ranking, std::size_t n1, long long observed) {
  long long total = 0;
  for (long long rank : ranking.doubled_ranks) total += rank;
  std::vector<std::vector<double>> counts(n1 + 1, std::vector<double>(static_cast<std::size_t>(total) + 1, 0.0));
  counts[0][0] = 1;
  std::size_t seen = 0;
  for (long long rank : ranking.doubled_ranks) {
    ++seen;
    const std::size_t r = static_cast<std::size_t>(rank);
    for (std::size_t k = std::min(seen, n1); k >= 1; --k) {
      std::vector<double>& with = counts[k];
      const std::vector<double>& without = counts[k - 1];
      for (std::size_t s = with.size() - 1; s >= r; --s) {
        with[s] += without[s - r];
        if (s == r) break;
      }
    }
  }
  double all = 0, at_most = 0, at_least = 0;
  for (std::size_t s = 0; s < counts[n1].size(); ++s) {
    const double ways = counts[n1][s];
    all += ways;
    if (static_cast<long long>(s) <= observed) at_most += ways;
    if (static_cast<long long>(s) >= observed) at_least += ways;
  }
  return std::min(1.0, 2.0 * std::min(at_most, at_least) / all);
}

// The normal approximation: U has mean n1·n2/2 and, with ties, variance n1·n2/12 · (N + 1 − Σ(t³ − t)/(N(N − 1)))
// (e.g. Lehmann, Nonparametrics, 1975, §1.4; the form scipy.stats.mannwhitneyu uses); a continuity correction
// of ½ moves |U − mean| toward zero.
double normal_p_value(const Ranking& ranking, double n1, double n2, double u) {
  const double n = n1 + n2;
  const double variance = n1 * n2 / 12.0 * ((n + 1.0) - ranking.tie_term / (n * (n - 1.0)));
  if (variance <= 0) return 1.0;
  const double z = (std::abs(u - n1 * n2 / 2.0) - 0.5) / std::sqrt(variance);
  return std::min(1.0, std::erfc(z / std::sqrt(2.0)));
}

}  // namespace

MannWhitneyResult mann_whitney_u(const std::vector<double>& first, const std::vector<double>& second, bool exact) {
  MPSHADE_ASSERT(!first.empty() && !second.empty(), "the U test needs a value on each side");
  for (const std::vector<double>* sample : {&first, &second})
    for (double value : *sample) MPSHADE_ASSERT(!std::isnan(value), "the U test cannot rank NaN");
  const Ranking ranking = rank_combined(first, second);
  long long doubled_sum = 0;
  for (std::size_t i = 0; i < first.size(); ++i) doubled_sum += ranking.doubled_ranks[i];
  const double n1 = static_cast<double>(first.size()), n2 = static_cast<double>(second.size());
  MannWhitneyResult result;
  result.u_first = static_cast<double>(doubled_sum) / 2.0 - n1 * (n1 + 1.0) / 2.0;
  result.u_second = n1 * n2 - result.u_first;
  result.exact = exact;
  result.p_value =
      exact ? exact_p_value(ranking, first.size(), doubled_sum) : normal_p_value(ranking, n1, n2, result.u_first);
  return result;
}

MannWhitneyResult mann_whitney_u(const std::vector<double>& first, const std::vector<double>& second) {
  const bool small = first.size() + second.size() <= static_cast<std::size_t>(mann_whitney_exact_limit);
  return mann_whitney_u(first, second, small);
}

double median_of(std::vector<double> values) {
  MPSHADE_ASSERT(!values.empty(), "the median of no values");
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle));
  return (lower + upper) / 2.0;
}

}  // namespace mpshade::perf
