// The main() of every benchmark that registers its cases at run time: Google Benchmark's own sequence.
#pragma once

namespace mpshade::perf {

// Parses Google Benchmark's options, runs every registered benchmark; returns main's exit status (1 for an
// unrecognised option).
int run_registered_benchmarks(int argc, char** argv);

}  // namespace mpshade::perf
