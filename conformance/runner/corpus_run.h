// Runs a whole corpus, or the part a filter and a shard keep, at chosen precisions, in supervised worker
// processes (supervised_run.h: a crash, a hang or a runaway allocation is that case's verdict, and the run
// goes on), then judges every result against a baseline and reruns unexpected failures once to tell flakes
// from failures (baseline.h). `mpshade conform` and `mpshade sweep` both run cases through this one function.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/baseline.h"
#include "conformance/runner/case_runner.h"
#include "conformance/runner/shard.h"
#include "conformance/runner/supervised_run.h"

namespace mpshade::conformance {

struct CorpusRunOptions {
  std::string corpus = "corpus";
  std::string target = "gl12";
  std::vector<Precision> precisions;  // empty: all three
  // The sweep's other axes: every precision runs at each table size and each cost model, in this order
  // (empty: the precision's default table size; the `passes` model).
  std::vector<int> lut_sizes;
  std::vector<select::CostModel> cost_models;
  std::vector<std::string> targets;             // the sweep's target axis (empty: `target` alone)
  int warm_frames = 0;                          // warm frames timed after each case's cold one
  bool fold_identical_programs = false;         // CaseRunnerOptions::fold_identical_programs
  std::string image_directory;                  // CaseRunnerOptions::image_directory
  std::string filter;                           // ECMAScript regex over "ID/PRECISION"; empty keeps every case
  std::vector<std::string> test_ids;            // when not empty, only these tests (ids below the corpus root)
  bool quick = false;                           // only the tests marked quick
  std::string artifacts;                        // failure images are written below it (none when empty)
  int jobs = 1;                                 // worker processes
  double timeout_seconds = 300;                 // per case (0: none)
  long long memory_limit_bytes = 0;             // per worker (0: none)
  std::optional<Baseline> baseline;             // expected failures and known flakes
  bool rerun_failures = true;                   // rerun unexpected failures once; passing then makes them flakes
  std::vector<Shard> shards;                    // only this part of the selected tests: each shard of the one before
  std::map<std::string, double> shard_seconds;  // seconds per test id from an earlier run, to balance shards
  // Called as each case's result arrives (the first run's, then the reruns'), with the count done and in
  // all of that run: progress and failure reports.
  std::function<void(const CaseResult& result, std::size_t done, std::size_t total, bool rerun)> on_result;
  CaseFunctionFactory case_function;  // how a worker runs a case; empty: the real CaseRunner
};

// The results in corpus order, or what made the run impossible (a bad filter, an unreadable corpus, no case
// selected, no worker process could start), as one message naming the option or file.
std::variant<std::vector<CaseResult>, std::string> run_corpus(const CorpusRunOptions& options);

// The outcome of one result given its baseline rule (or none), before any rerun.
CaseOutcome outcome_against_baseline(const CaseResult& result, const BaselineRule* rule);

}  // namespace mpshade::conformance
