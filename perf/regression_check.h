// The regression check of `mpshade perf check` and `mpshade perf compare`: per benchmark and metric, the
// repetitions of a new run against those of an old one (or several), judged by a two-sided Mann-Whitney U test
// (perf/mann_whitney.h) at α = 0.05 with at least 9 repetitions a side and a minimum effect of 5% on the median,
// in the direction the metric counts as worse; and, with no statistics, counts that must not rise (pass counts,
// conformance failures). perf/README.md, "Regression check", argues each threshold.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "perf/history_database.h"
#include "perf/pass_count_gate.h"

namespace mpshade::perf {

enum class Direction { lower_is_better, higher_is_better, unknown };
// From the metric's name (perf/README.md lists the rule): real_time, cpu_time, *_us*, *_ms*, passes, pixels,
// bytes → lower is better; *_per_s, *_per_second, fps, vs_* → higher is better; anything else unknown.
Direction metric_direction(const std::string& metric);
const char* direction_name(Direction direction);

struct CheckSettings {
  double alpha = 0.05;           // two-sided significance level of the U test
  double minimum_effect = 0.05;  // |relative change of the median| below this is never a regression
  int minimum_repetitions = 9;   // per side; fewer is "too few repetitions", not a pass
};

enum class Verdict { unchanged, regression, improvement, changed_without_direction, too_few_repetitions };
const char* verdict_name(Verdict verdict);

struct SeriesComparison {
  std::string benchmark, metric;
  Direction direction = Direction::unknown;
  int old_count = 0, new_count = 0;
  double old_median = 0, new_median = 0;
  double change = 0;             // (new − old) / |old| of the medians; ±inf when old is 0 and new is not
  double p_value = 1;            // two-sided U test
  bool exact = false;            // the exact distribution gave p
  bool judged_by_count = false;  // a count compared without statistics (no p)
  Verdict verdict = Verdict::unchanged;
};

SeriesComparison compare_series(const std::string& benchmark, const std::string& metric,
                                const std::vector<double>& old_values, const std::vector<double>& new_values,
                                const CheckSettings& settings);

// A count that must not rise (conform/sweep summaries' fail, error and non_finite_cases; one value a side).
SeriesComparison compare_count(const std::string& benchmark, const std::string& metric, double old_value,
                               double new_value);
// Whether a summary metric is such a count (the other summary figures are recorded for the dashboard only).
bool is_gated_summary_count(const std::string& metric);

struct CheckReport {
  std::string old_label, new_label;           // what was compared, for the report's heading
  std::vector<SeriesComparison> series;       // in benchmark, metric order
  std::vector<SeriesKey> only_old, only_new;  // series on one side only
  bool pass_counts_compared = false;
  int pass_counts_in_common = 0;
  std::vector<PassCountChange> pass_count_rises, pass_count_drops;

  int count(Verdict verdict) const;
  bool has_regression() const { return count(Verdict::regression) > 0 || !pass_count_rises.empty(); }
};

// Every benchmark series on both sides compared with compare_series.
void compare_benchmarks(const SeriesValues& old_values, const SeriesValues& new_values, const CheckSettings& settings,
                        CheckReport& report);
// Every gated count of the summaries on both sides compared with compare_count.
void compare_summaries(const SeriesValues& old_values, const SeriesValues& new_values, CheckReport& report);
void compare_run_pass_counts(const std::vector<PassCount>& old_counts, const std::vector<PassCount>& new_counts,
                             CheckReport& report);

// The report as text: regressions, improvements, warnings, then one summary line; `all_series` lists the
// unchanged series too.
std::string check_report_text(const CheckReport& report, const CheckSettings& settings, bool all_series);

// A number as the reports print it (four significant digits, no exponent in the usual range).
std::string format_value(double value);

}  // namespace mpshade::perf

namespace mpshade::perf {

struct HistoryCheckOptions {
  long long run = 0;      // 0: the latest run
  long long against = 0;  // 0: earlier runs on the same machine and build configuration
  int window = 1;         // with against = 0: each series' values pooled over this many earlier runs that have it
};

// The check of one recorded run: each series against the most recent earlier run(s) that have it (or against
// `against`). A run with nothing before it gives the string alternative (a message; not a failure). A --run or
// --against that names no run throws HistoryError.
std::variant<CheckReport, std::string> check_history(const HistoryDatabase& database,
                                                     const HistoryCheckOptions& options, const CheckSettings& settings);

// "run 4 (commit abc1234, 2026-12-16T19:30:00Z, machine dev, Release)".
std::string run_label(const RunInfo& run);

}  // namespace mpshade::perf
