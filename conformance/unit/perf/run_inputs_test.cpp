// Reading the files of a perf run: Google Benchmark JSON (repetitions kept, aggregates dropped, units), the
// pass-count JSON, conform JSON summaries, and errors that name the file and the field.
#include "perf/run_inputs.h"

#include <gtest/gtest.h>

namespace mpshade::perf {
namespace {

// The shape Google Benchmark 1.7 writes with --benchmark_repetitions=2 (two iterations and their aggregates).
const char* two_repetitions = R"json({
  "context": {"date": "2026-12-16T19:00:00+00:00", "host_name": "dev", "library_build_type": "release"},
  "benchmarks": [
    {"name": "fill/constant/fp16/repeats:2", "run_name": "fill/constant/fp16/repeats:2", "run_type": "iteration",
     "repetitions": 2, "repetition_index": 0, "threads": 1, "iterations": 40, "real_time": 1500.0,
     "cpu_time": 1000.0, "time_unit": "us", "MPix_per_s": 43.5, "label": "a label"},
    {"name": "fill/constant/fp16/repeats:2", "run_name": "fill/constant/fp16/repeats:2", "run_type": "iteration",
     "repetitions": 2, "repetition_index": 1, "threads": 1, "iterations": 40, "real_time": 1700.0,
     "cpu_time": 1100.0, "time_unit": "us", "MPix_per_s": 38.4},
    {"name": "fill/constant/fp16/repeats:2_mean", "run_name": "fill/constant/fp16/repeats:2", "run_type": "aggregate",
     "aggregate_name": "mean", "repetitions": 2, "threads": 1, "iterations": 2, "real_time": 1600.0,
     "cpu_time": 1050.0, "time_unit": "us", "MPix_per_s": 41.0},
    {"name": "broken", "run_type": "iteration", "error_occurred": true, "error_message": "no context",
     "iterations": 0, "real_time": 0, "cpu_time": 0, "time_unit": "ns"}
  ]
})json";

TEST(RunInputs, GoogleBenchmarkRepetitionsAreKeptInMilliseconds) {
  RunInput input = run_input_from_json(nlohmann::json::parse(two_repetitions), "b.json");
  EXPECT_EQ(input.kind, InputKind::benchmark);
  // 2 repetitions × (real_time, cpu_time, MPix_per_s); the aggregate and the failed benchmark are not samples.
  ASSERT_EQ(input.samples.size(), 6u);
  const Sample& first = input.samples[0];
  EXPECT_EQ(first.benchmark, "fill/constant/fp16");  // "/repeats:2" dropped
  EXPECT_EQ(first.metric, "real_time");
  EXPECT_DOUBLE_EQ(first.value, 1.5);  // 1500 us
  EXPECT_EQ(input.samples[3].repetition, 1);
  EXPECT_EQ(input.samples[5].metric, "MPix_per_s");
  EXPECT_DOUBLE_EQ(input.samples[5].value, 38.4);
  ASSERT_EQ(input.notes.size(), 1u);
  EXPECT_NE(input.notes[0].find("broken reported an error"), std::string::npos);
  EXPECT_EQ(input.context["host_name"], "dev");
}

void expect_error(const std::string& json, const std::string& expected) {
  try {
    run_input_from_json(nlohmann::json::parse(json), "f.json");
    ADD_FAILURE() << "no error for " << json;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

TEST(RunInputs, MalformedFilesNameTheFileAndField) {
  expect_error(R"({"benchmarks": [{"name": "a", "real_time": "fast", "cpu_time": 1}]})",
               "f.json: benchmarks[0].real_time: expected a number");
  expect_error(R"({"benchmarks": [{"real_time": 1, "cpu_time": 1}]})", "f.json: benchmarks[0].name: missing");
  expect_error(R"({"benchmarks": [{"name": "a", "real_time": 1, "cpu_time": 1, "time_unit": "fortnight"}]})",
               "benchmarks[0].time_unit: unknown time unit");
  expect_error(R"({"benchmarks": [{"name": "a", "real_time": 1, "cpu_time": 1, "MPix_per_s": [1]}]})",
               "benchmarks[0].MPix_per_s: expected a number");
  expect_error(R"({"benchmarks": [{"name": "a_mean", "run_type": "aggregate", "real_time": 1, "cpu_time": 1}]})",
               "holds only aggregates");
  expect_error(R"({"benchmarks": {}})", "f.json: benchmarks: expected an array");
  expect_error(R"({"something": 1})", "not a Google Benchmark");
  expect_error(R"({"format": "mpshade-passcount", "corpus": "c", "counts": [{"test": "a", "target": "gl12",
                   "precision": "fp16", "passes": -1}]})",
               "counts[0].passes: expected a non-negative integer");
}

TEST(RunInputs, PassCountJsonReadsBack) {
  std::vector<PassCount> counts = {{"a/b", "gl12", "rgba8", 3}, {"a/b", "gl12", "fp16", 4}};
  RunInput input = run_input_from_json(pass_count_json(counts, "corpus"), "p.json");
  EXPECT_EQ(input.kind, InputKind::passcount);
  EXPECT_EQ(input.pass_counts, counts);
}

TEST(RunInputs, ConformCasesBecomeSummaryRows) {
  // Two cases of one category at fp16, one passing and one failing: the summary row counts 1 and 1 and sums
  // the passes 3 + 5 = 8.
  const char* conform = R"json({"corpus": "corpus", "cases": [
    {"test": "language/a", "precision": "fp16", "status": "pass", "message": "", "passes": 3, "pixels_filled": 10,
     "reference_ms": 1, "render_ms": 2, "gpu_ms": 0.5, "metrics_ms": 1, "reproduce": ""},
    {"test": "language/b", "precision": "fp16", "status": "fail", "message": "", "passes": 5, "pixels_filled": 20,
     "reference_ms": 1, "render_ms": 2, "gpu_ms": 0.5, "metrics_ms": 1, "reproduce": ""}]})json";
  RunInput input = run_input_from_json(nlohmann::json::parse(conform), "c.json");
  EXPECT_EQ(input.kind, InputKind::conform);
  std::map<std::string, double> all;
  for (const Sample& sample : input.samples)
    if (sample.benchmark == "conform/(all)/fp16") all[sample.metric] = sample.value;
  EXPECT_DOUBLE_EQ(all["pass"], 1);
  EXPECT_DOUBLE_EQ(all["fail"], 1);
  EXPECT_DOUBLE_EQ(all["passes"], 8);
  EXPECT_DOUBLE_EQ(all["pixels_filled"], 30);
  expect_error(R"({"cases": [{"test": "x"}]})", "f.json: cases[0]:");
}

}  // namespace
}  // namespace mpshade::perf
