// Splitting a corpus run across machines: `mpshade conform --shard I/N` runs the I-th of N disjoint parts
// that together are the whole run, so that N jobs of a CI system (GitLab `parallel:`, a GitHub Actions
// matrix) share the corpus and `mpshade conform --merge` joins their results.
//
// The unit is a test (all its precisions go to one shard, so its reference is rendered once). Without
// times the tests are dealt round-robin in corpus order: the parts differ by at most one test. With the
// case times of an earlier run (`--shard-times RUN.json`), the longest tests are placed first, each on the
// part with the least time so far (longest-processing-time-first); tests the earlier run lacks count as its
// median. Both are deterministic: every job computes the same partition from the same corpus and file.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace mpshade::conformance {

struct Shard {
  int index = 1;  // 1-based
  int count = 1;
};

// "I/N" with 1 ≤ I ≤ N; otherwise a message saying what is wrong.
std::variant<Shard, std::string> parse_shard(const std::string& text);

// GoogleTest's GTEST_TOTAL_SHARDS and GTEST_SHARD_INDEX (0-based), when both are set: the convention
// test runners and CI systems already use. A message when they are set but malformed.
std::variant<std::optional<Shard>, std::string> shard_from_environment();

// The shard (1-based) of each test, in the order given (the corpus order). `seconds_by_test` may be empty.
std::vector<int> assign_shards(const std::vector<std::string>& test_ids, int shard_count,
                               const std::map<std::string, double>& seconds_by_test);

}  // namespace mpshade::conformance
