// Compile time per shader over the corpus: every *.shader_test below the corpus folder (the repository's
// corpus/, or --corpus DIR) compiled for gl12 at each precision through the one compile pipeline (front end,
// lowering, selection; render::compile_request), each test timed on its own. Reading the files is outside
// the timing. Counters: tests compiled, tests the compiler refuses (counted, not timed), and the median,
// 95th percentile (nearest rank) and maximum per test in milliseconds. Run: build/bin/compile_benchmark [--corpus DIR].
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "conformance/runner/corpus_index.h"
#include "core/support/quantiles.h"
#include "perf/benchmark_main.h"
#include "perf/corpus_cases.h"

namespace {

using namespace mpshade;
using Clock = std::chrono::steady_clock;

std::string corpus_folder = perf::source_corpus();

void compile_corpus(benchmark::State& state, Precision precision) {
  conformance::CorpusListing listing = conformance::list_corpus(corpus_folder);
  if (!listing.errors.empty() || listing.entries.empty()) {
    state.SkipWithError(listing.errors.empty() ? ("no tests in " + corpus_folder).c_str()
                                               : listing.errors.front().c_str());
    return;
  }
  std::vector<perf::LoadedCase> cases;
  for (const conformance::CorpusEntry& entry : listing.entries) {
    auto loaded = perf::load_case(entry.path);
    if (auto* ok = std::get_if<perf::LoadedCase>(&loaded)) cases.push_back(std::move(*ok));
  }
  std::vector<double> milliseconds;
  int refused = 0;
  for (auto _ : state) {
    milliseconds.clear();
    refused = 0;
    double total = 0;
    for (const perf::LoadedCase& loaded : cases) {
      const Clock::time_point start = Clock::now();
      auto compiled = perf::compile_case(loaded, precision);
      const double elapsed = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      benchmark::DoNotOptimize(compiled);
      if (std::holds_alternative<std::string>(compiled)) {
        ++refused;
        continue;
      }
      milliseconds.push_back(elapsed);
      total += elapsed;
    }
    state.SetIterationTime(total / 1e3);
  }
  const Quantiles q = quantiles_of(milliseconds);
  state.counters["tests"] = q.count;
  state.counters["refused"] = refused;
  state.counters["median_ms"] = q.median;
  state.counters["p95_ms"] = q.p95;
  state.counters["max_ms"] = q.max;
}

}  // namespace

int main(int argc, char** argv) {
  // --corpus DIR is ours; everything else goes to Google Benchmark.
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--corpus") == 0 && i + 1 < argc) {
      corpus_folder = argv[++i];
    } else if (std::strncmp(argv[i], "--corpus=", 9) == 0) {
      corpus_folder = argv[i] + 9;
    } else {
      arguments.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(arguments.size());
  for (Precision precision : all_precisions)
    benchmark::RegisterBenchmark(("compile/corpus/" + std::string(precision_name(precision))).c_str(), compile_corpus,
                                 precision)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1);
  return perf::run_registered_benchmarks(count, arguments.data());
}
