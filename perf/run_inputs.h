// The files one perf run is made of, read into one shape: Google Benchmark JSON (every repetition of every
// benchmark and metric), `mpshade perf passcount --json` (a pass count per test × target × precision), and the
// JSON of `mpshade conform --json` and `mpshade sweep` (summaries per category × precision). `mpshade perf
// record` stores them, `mpshade perf compare` compares two Google Benchmark files directly.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpshade::perf {

// A malformed input file; what() reads "FILE: FIELD: problem" (FIELD a path such as benchmarks[3].real_time).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class InputKind { benchmark, passcount, conform, sweep };
const char* input_kind_name(InputKind kind);

// One value of a metric of a benchmark. Times (real_time, cpu_time) are in milliseconds whatever the file's
// time_unit; counters keep their own units. Summaries of conform/sweep files are benchmarks named
// "conform/CATEGORY/PRECISION" or "sweep/CATEGORY/PRECISION" (CATEGORY "(all)" for the totals), repetition 0.
struct Sample {
  std::string benchmark;
  std::string metric;
  int repetition = 0;
  double value = 0;
};

struct PassCount {
  std::string test;       // corpus id, e.g. "language/add_beyond_one"
  std::string target;     // "gl12"
  std::string precision;  // "rgba8", "fp16", "fp32"
  int passes = 0;
  bool operator==(const PassCount&) const = default;
};

struct RunInput {
  std::string path;
  InputKind kind = InputKind::benchmark;
  nlohmann::json context = nlohmann::json::object();  // Google Benchmark's context; the corpus folder otherwise
  std::vector<Sample> samples;
  std::vector<PassCount> pass_counts;
  std::vector<std::string> notes;  // entries skipped on purpose (benchmarks that reported an error)
};

// Reads one file; throws InputError naming the file and the field for anything malformed.
RunInput read_run_input(const std::string& path);
// The same from a parsed document (`path` only names it in messages).
RunInput run_input_from_json(const nlohmann::json& document, const std::string& path);

// The name a benchmark is tracked under: Google Benchmark's run_name without a "/repeats:N" part, so that
// changing the repetition count keeps the history of a benchmark.
std::string tracked_benchmark_name(const std::string& name);

// The document `mpshade perf passcount --json` writes and read_run_input reads back.
nlohmann::json pass_count_json(const std::vector<PassCount>& counts, const std::string& corpus);

}  // namespace mpshade::perf
