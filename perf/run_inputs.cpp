// Reading the files of a perf run (see run_inputs.h). Every field is checked where it is read, so that a
// malformed file is reported by the path of the field (benchmarks[3].real_time) rather than by a JSON
// library's message about some value.
#include "perf/run_inputs.h"

#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "conformance/runner/case_report.h"
#include "reports/precision_sweep.h"

namespace mpshade::perf {

namespace {

[[noreturn]] void malformed(const std::string& path, const std::string& field, const std::string& problem) {
  throw InputError(path + ": " + field + ": " + problem);
}

const nlohmann::json& field_of(const nlohmann::json& object, const char* key, const std::string& path,
                               const std::string& where) {
  auto found = object.find(key);
  if (found == object.end()) malformed(path, where + key, "missing");
  return *found;
}

std::string string_field(const nlohmann::json& object, const char* key, const std::string& path,
                         const std::string& where) {
  const nlohmann::json& value = field_of(object, key, path, where);
  if (!value.is_string()) malformed(path, where + key, "expected a string, found " + value.dump());
  return value.get<std::string>();
}

double number_field(const nlohmann::json& object, const char* key, const std::string& path, const std::string& where) {
  const nlohmann::json& value = field_of(object, key, path, where);
  if (!value.is_number()) malformed(path, where + key, "expected a number, found " + value.dump());
  return value.get<double>();
}

// Milliseconds per one unit of Google Benchmark's time_unit.
double milliseconds_per(const std::string& unit, const std::string& path, const std::string& field) {
  if (unit == "ns") return 1e-6;
  if (unit == "us") return 1e-3;
  if (unit == "ms") return 1.0;
  if (unit == "s") return 1e3;
  malformed(path, field, "unknown time unit \"" + unit + "\" (expected ns, us, ms or s)");
}

// Fields of a Google Benchmark entry that describe the run rather than measure it.
const std::set<std::string>& descriptive_fields() {
  static const std::set<std::string> fields = {
      "name",           "run_name",         "run_type", "family_index",   "per_family_instance_index",
      "repetitions",    "repetition_index", "threads",  "iterations",     "time_unit",
      "aggregate_name", "aggregate_unit",   "label",    "error_occurred", "error_message",
      "big_o",          "complexity_n",     "rms",      "real_time",      "cpu_time"};
  return fields;
}

void read_benchmarks(const nlohmann::json& document, const std::string& path, RunInput& input) {
  input.kind = InputKind::benchmark;
  if (document.contains("context")) {
    if (!document["context"].is_object()) malformed(path, "context", "expected an object");
    input.context = document["context"];
  }
  const nlohmann::json& benchmarks = document["benchmarks"];
  if (!benchmarks.is_array()) malformed(path, "benchmarks", "expected an array");
  std::map<std::string, int> repetitions_seen;  // for files without repetition_index
  int aggregates = 0;
  for (std::size_t i = 0; i < benchmarks.size(); ++i) {
    const nlohmann::json& entry = benchmarks[i];
    const std::string where = "benchmarks[" + std::to_string(i) + "].";
    if (!entry.is_object()) malformed(path, "benchmarks[" + std::to_string(i) + "]", "expected an object");
    const std::string name = string_field(entry, "name", path, where);
    const std::string run_type =
        entry.contains("run_type") ? string_field(entry, "run_type", path, where) : "iteration";
    if (run_type == "aggregate") {
      ++aggregates;  // mean, median, stddev, cv: derived from the repetitions, which are kept instead
      continue;
    }
    if (run_type != "iteration")
      malformed(path, where + "run_type", "expected \"iteration\" or \"aggregate\", found \"" + run_type + "\"");
    const std::string benchmark =
        tracked_benchmark_name(entry.contains("run_name") ? string_field(entry, "run_name", path, where) : name);
    if (entry.contains("error_occurred")) {
      const nlohmann::json& flag = entry["error_occurred"];
      if (!flag.is_boolean()) malformed(path, where + "error_occurred", "expected true or false");
      if (flag.get<bool>()) {
        std::string message = entry.contains("error_message") && entry["error_message"].is_string()
                                  ? entry["error_message"].get<std::string>()
                                  : "no message";
        input.notes.push_back(path + ": " + benchmark + " reported an error and was skipped: " + message);
        continue;
      }
    }
    int repetition = repetitions_seen[benchmark]++;
    if (entry.contains("repetition_index")) {
      const nlohmann::json& index = entry["repetition_index"];
      if (!index.is_number_integer() || index.get<long long>() < 0)
        malformed(path, where + "repetition_index", "expected a non-negative integer, found " + index.dump());
      repetition = index.get<int>();
    }
    const std::string unit = entry.contains("time_unit") ? string_field(entry, "time_unit", path, where) : "ns";
    const double to_milliseconds = milliseconds_per(unit, path, where + "time_unit");
    for (const char* time : {"real_time", "cpu_time"})
      input.samples.push_back({benchmark, time, repetition, number_field(entry, time, path, where) * to_milliseconds});
    for (const auto& [key, value] : entry.items()) {
      if (descriptive_fields().count(key) > 0) continue;
      if (value.is_number()) {
        input.samples.push_back({benchmark, key, repetition, value.get<double>()});
      } else if (!value.is_string()) {
        // Counters are numbers; strings are labels. Anything else is not what Google Benchmark writes.
        malformed(path, where + key, "expected a number (a counter), found " + value.dump());
      }
    }
  }
  if (input.samples.empty() && aggregates > 0)
    malformed(path, "benchmarks",
              "holds only aggregates; run the benchmark without --benchmark_report_aggregates_only so that every "
              "repetition is kept");
}

void read_pass_counts(const nlohmann::json& document, const std::string& path, RunInput& input) {
  input.kind = InputKind::passcount;
  input.context = {{"corpus", string_field(document, "corpus", path, "")}};
  const nlohmann::json& counts = field_of(document, "counts", path, "");
  if (!counts.is_array()) malformed(path, "counts", "expected an array");
  std::set<std::tuple<std::string, std::string, std::string>> seen;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const std::string where = "counts[" + std::to_string(i) + "].";
    const nlohmann::json& entry = counts[i];
    if (!entry.is_object()) malformed(path, "counts[" + std::to_string(i) + "]", "expected an object");
    PassCount count{string_field(entry, "test", path, where), string_field(entry, "target", path, where),
                    string_field(entry, "precision", path, where), 0};
    const nlohmann::json& passes = field_of(entry, "passes", path, where);
    if (!passes.is_number_integer() || passes.get<long long>() < 0)
      malformed(path, where + "passes", "expected a non-negative integer, found " + passes.dump());
    count.passes = passes.get<int>();
    if (!seen.insert({count.test, count.target, count.precision}).second)
      malformed(path, where + "test", "a second count for " + count.test + " " + count.target + " " + count.precision);
    input.pass_counts.push_back(count);
  }
}

// Every number of a summary row, nested quantiles flattened ("flip_mean" {"median": …} → "flip_mean_median").
void add_row_samples(const nlohmann::json& row, const std::string& prefix, const std::string& metric_prefix,
                     const std::string& path, const std::string& where, const std::string& benchmark, RunInput& input) {
  for (const auto& [key, value] : row.items()) {
    if (key == "category" || key == "precision" || key == "count") continue;
    if (value.is_number()) {
      input.samples.push_back({benchmark, metric_prefix + key, 0, value.get<double>()});
    } else if (value.is_object()) {
      add_row_samples(value, prefix, metric_prefix + key + "_", path, where + key + ".", benchmark, input);
    } else {
      malformed(path, where + key, "expected a number, found " + value.dump());
    }
  }
}

void read_summary_rows(const nlohmann::json& document, const std::string& path, const std::string& prefix,
                       RunInput& input) {
  for (const char* section : {"totals", "categories"}) {
    const nlohmann::json& rows = field_of(document, section, path, "");
    if (!rows.is_array()) malformed(path, section, "expected an array");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string where = std::string(section) + "[" + std::to_string(i) + "].";
      const nlohmann::json& row = rows[i];
      if (!row.is_object()) malformed(path, where.substr(0, where.size() - 1), "expected an object");
      const std::string benchmark =
          prefix + "/" + string_field(row, "category", path, where) + "/" + string_field(row, "precision", path, where);
      add_row_samples(row, prefix, "", path, where, benchmark, input);
    }
  }
}

void read_conform(const nlohmann::json& document, const std::string& path, RunInput& input) {
  input.kind = InputKind::conform;
  const nlohmann::json& cases = document["cases"];
  if (!cases.is_array()) malformed(path, "cases", "expected an array");
  std::vector<conformance::CaseResult> results;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      results.push_back(conformance::case_from_json(cases[i]));
    } catch (const nlohmann::json::exception& failure) {
      malformed(path, "cases[" + std::to_string(i) + "]", failure.what());
    }
  }
  std::string corpus = document.contains("corpus") && document["corpus"].is_string()
                           ? document["corpus"].get<std::string>()
                           : std::string();
  input.context = {{"corpus", corpus}, {"cases", results.size()}};
  // The same per category × precision rows as the sweep report, so conform and sweep files read alike.
  read_summary_rows(reports::sweep_json(reports::summarise_sweep(results, 0), corpus), path, "conform", input);
}

}  // namespace

const char* input_kind_name(InputKind kind) {
  switch (kind) {
    case InputKind::benchmark: return "benchmark";
    case InputKind::passcount: return "passcount";
    case InputKind::conform: return "conform";
    case InputKind::sweep: return "sweep";
  }
  return "unknown";
}

std::string tracked_benchmark_name(const std::string& name) {
  static const std::regex repeats("/repeats:[0-9]+");
  return std::regex_replace(name, repeats, "");
}

RunInput run_input_from_json(const nlohmann::json& document, const std::string& path) {
  RunInput input;
  input.path = path;
  if (!document.is_object()) malformed(path, "(top level)", "expected a JSON object");
  if (document.contains("benchmarks")) {
    read_benchmarks(document, path, input);
  } else if (document.contains("format") && document["format"] == "mpshade-passcount") {
    read_pass_counts(document, path, input);
  } else if (document.contains("cases")) {
    read_conform(document, path, input);
  } else if (document.contains("totals") && document.contains("categories")) {
    input.kind = InputKind::sweep;
    input.context = {{"corpus", document.contains("corpus") ? document["corpus"] : nlohmann::json("")}};
    read_summary_rows(document, path, "sweep", input);
  } else {
    malformed(path, "(top level)",
              "not a Google Benchmark, `mpshade perf passcount --json`, `mpshade conform --json` or `mpshade sweep` "
              "file (it has no 'benchmarks', 'format', 'cases' or 'totals' field)");
  }
  return input;
}

RunInput read_run_input(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the file");
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& failure) {
    throw InputError(path + ": not valid JSON: " + failure.what());
  }
  return run_input_from_json(document, path);
}

nlohmann::json pass_count_json(const std::vector<PassCount>& counts, const std::string& corpus) {
  nlohmann::json list = nlohmann::json::array();
  for (const PassCount& count : counts)
    list.push_back(
        {{"test", count.test}, {"target", count.target}, {"precision", count.precision}, {"passes", count.passes}});
  return {{"format", "mpshade-passcount"}, {"version", 1}, {"corpus", corpus}, {"counts", list}};
}

}  // namespace mpshade::perf
