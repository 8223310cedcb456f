// Partitioning a corpus run into shards (see shard.h).
#include "conformance/runner/shard.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>

namespace mpshade::conformance {

namespace {

std::optional<int> whole_number(const std::string& text) {
  if (text.empty() || text.size() > 6 || !std::all_of(text.begin(), text.end(), ::isdigit)) return std::nullopt;
  return std::atoi(text.c_str());
}

}  // namespace

std::variant<Shard, std::string> parse_shard(const std::string& text) {
  std::size_t slash = text.find('/');
  std::optional<int> index = slash == std::string::npos ? std::nullopt : whole_number(text.substr(0, slash));
  std::optional<int> count = slash == std::string::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!index || !count) return "--shard '" + text + "': write I/N, e.g. 2/3 for the second of three shards";
  if (*count < 1 || *index < 1 || *index > *count)
    return "--shard '" + text + "': the shard number must be between 1 and the shard count";
  return Shard{*index, *count};
}

std::variant<std::optional<Shard>, std::string> shard_from_environment() {
  const char* total = std::getenv("GTEST_TOTAL_SHARDS");
  const char* index = std::getenv("GTEST_SHARD_INDEX");
  if (!total || !index || !*total || !*index) return std::optional<Shard>{};
  std::optional<int> count = whole_number(total), zero_based = whole_number(index);
  if (!count || !zero_based || *count < 1 || *zero_based >= *count)
    return std::string("GTEST_TOTAL_SHARDS=") + total + " and GTEST_SHARD_INDEX=" + index +
           ": the index must be a whole number below the total (GoogleTest's convention, 0-based)";
  return std::optional<Shard>{Shard{*zero_based + 1, *count}};
}

std::vector<int> assign_shards(const std::vector<std::string>& test_ids, int shard_count,
                               const std::map<std::string, double>& seconds_by_test) {
  std::vector<int> shards(test_ids.size(), 1);
  if (shard_count <= 1) return shards;
  if (seconds_by_test.empty()) {
    for (std::size_t i = 0; i < test_ids.size(); ++i) shards[i] = static_cast<int>(i % shard_count) + 1;
    return shards;
  }
  std::vector<double> known;
  for (const auto& [id, seconds] : seconds_by_test) known.push_back(seconds);
  std::nth_element(known.begin(), known.begin() + static_cast<std::ptrdiff_t>(known.size() / 2), known.end());
  const double median = known[known.size() / 2];
  std::vector<double> seconds(test_ids.size());
  for (std::size_t i = 0; i < test_ids.size(); ++i) {
    auto found = seconds_by_test.find(test_ids[i]);
    seconds[i] = found == seconds_by_test.end() ? median : found->second;
  }
  std::vector<std::size_t> order(test_ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (seconds[a] != seconds[b]) return seconds[a] > seconds[b];
    return test_ids[a] < test_ids[b];
  });
  std::vector<double> load(static_cast<std::size_t>(shard_count), 0.0);
  for (std::size_t i : order) {
    std::size_t lightest = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[lightest] += seconds[i];
    shards[i] = static_cast<int>(lightest) + 1;
  }
  return shards;
}

}  // namespace mpshade::conformance
