// The corpus-run options `mpshade conform` and `mpshade sweep` share (which cases, how many workers, the
// per-case limits, the shard), declared once so that both commands spell and check them alike, and the
// progress line both show on a terminal.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "conformance/runner/corpus_run.h"

namespace mpshade::cli {

struct CorpusOptions {
  std::string corpus = "corpus";
  std::string target = "gl12";
  std::vector<std::string> precisions;
  std::string filter;
  bool quick = false;
  int jobs = 1;
  double timeout_seconds = 300;
  double memory_limit_gib = 0;  // 0: a share of the machine's memory (default_memory_limit_bytes)
  std::string shard;            // "I/N"; empty: GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX, else the whole run
  std::string shard_times;      // an earlier run's JSON, to balance the shards by time
};

// Declares --corpus, --target, --precision, --filter, --quick, -j, --timeout, --memory-limit, --shard and
// --shard-times on `app`.
void add_corpus_options(CLI::App& app, CorpusOptions& options);

// Fills the runner's options; a message naming the option (or environment variable, or file) when one is
// wrong in a way CLI11 cannot check (a malformed shard, an unreadable times file).
std::optional<std::string> corpus_run_options(const CorpusOptions& options, conformance::CorpusRunOptions& run);

// The address-space limit of one worker by default: the machine's memory shared among the workers, at most
// 16 GiB (llvmpipe reserves ~1 GiB of address space per context, measured in conformance/runner/README.md).
long long default_memory_limit_bytes(int jobs);

// Whether this mpshade is built with AddressSanitizer (the asan preset).
bool built_with_address_sanitizer();

// One updating line on stderr, "[done/total] N unexpected · ETA m:ss", when stderr is a terminal; silent
// otherwise. Lines printed through it (failures as they happen) appear above the progress line.
class ProgressLine {
 public:
  ProgressLine();
  void update(std::size_t done, std::size_t total, std::size_t unexpected, bool rerun);
  void print_above(const std::string& text);  // on a terminal only
  void finish();
  bool on_terminal() const { return terminal_; }

 private:
  bool terminal_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace mpshade::cli
