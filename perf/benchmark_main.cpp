// Google Benchmark's run sequence for benchmarks registered at run time (see benchmark_main.h).
#include "perf/benchmark_main.h"

#include <benchmark/benchmark.h>

namespace mpshade::perf {

int run_registered_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mpshade::perf
