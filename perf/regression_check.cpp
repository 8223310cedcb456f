// Comparing runs series by series (see regression_check.h).
#include "perf/regression_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "perf/mann_whitney.h"

namespace mpshade::perf {

namespace {

std::vector<std::string> lowercase_words(const std::string& name) {
  std::vector<std::string> words(1);
  for (char c : name) {
    if (c == '_' || c == '/' || c == '.') {
      if (!words.back().empty()) words.emplace_back();
    } else {
      words.back() += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  if (words.back().empty()) words.pop_back();
  return words;
}

double relative_change(double old_value, double new_value) {
  if (old_value == new_value) return 0;
  if (old_value == 0)
    return new_value > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  return (new_value - old_value) / std::abs(old_value);
}

bool is_worse(Direction direction, double change) {
  return (direction == Direction::lower_is_better && change > 0) ||
         (direction == Direction::higher_is_better && change < 0);
}

std::string percent(double change) {
  if (std::isinf(change)) return change > 0 ? "+inf%" : "-inf%";
  return fmt::format("{:+.1f}%", change * 100.0);
}

std::string series_line(const SeriesComparison& s) {
  std::string line = s.benchmark + " " + s.metric + ": median " + format_value(s.old_median) + " -> " +
                     format_value(s.new_median) + " (" + percent(s.change) + ")";
  if (s.judged_by_count) return line + ", a count (no statistics)";
  if (s.verdict == Verdict::too_few_repetitions)
    return line + fmt::format(", {} vs {} repetitions", s.old_count, s.new_count);
  return line + fmt::format(", p = {:.3g} ({}, {} vs {} repetitions)", s.p_value, s.exact ? "exact" : "normal approx.",
                            s.old_count, s.new_count);
}

std::string pass_count_line(const PassCountChange& change) {
  return change.test + " " + change.target + " " + change.precision + ": " + std::to_string(*change.baseline) + " -> " +
         std::to_string(*change.current) + " passes";
}

}  // namespace

Direction metric_direction(const std::string& metric) {
  const std::vector<std::string> words = lowercase_words(metric);
  if (words.empty()) return Direction::unknown;
  const std::size_t n = words.size();
  if (n >= 2 && words[n - 2] == "per" && (words[n - 1] == "s" || words[n - 1] == "second"))
    return Direction::higher_is_better;
  if (words.front() == "vs") return Direction::higher_is_better;
  static const std::set<std::string> higher = {"fps", "throughput", "speedup"};
  static const std::set<std::string> lower = {"time", "ns",     "us",    "ms",     "s",    "seconds", "passes",
                                              "pass", "pixels", "bytes", "memory", "fail", "error"};
  for (const std::string& word : words)
    if (higher.count(word)) return Direction::higher_is_better;
  for (const std::string& word : words)
    if (lower.count(word)) return Direction::lower_is_better;
  return Direction::unknown;
}

const char* direction_name(Direction direction) {
  switch (direction) {
    case Direction::lower_is_better: return "lower is better";
    case Direction::higher_is_better: return "higher is better";
    case Direction::unknown: return "direction unknown";
  }
  return "";
}

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::unchanged: return "unchanged";
    case Verdict::regression: return "regression";
    case Verdict::improvement: return "improvement";
    case Verdict::changed_without_direction: return "changed";
    case Verdict::too_few_repetitions: return "too few repetitions";
  }
  return "";
}

std::string format_value(double value) {
  if (std::isinf(value) || std::isnan(value)) return fmt::format("{}", value);
  const double magnitude = std::abs(value);
  if (value == 0 || (magnitude >= 1e-3 && magnitude < 1e7)) return fmt::format("{:.4g}", value);
  return fmt::format("{:.3e}", value);
}

SeriesComparison compare_series(const std::string& benchmark, const std::string& metric,
                                const std::vector<double>& old_values, const std::vector<double>& new_values,
                                const CheckSettings& settings) {
  SeriesComparison s;
  s.benchmark = benchmark;
  s.metric = metric;
  s.direction = metric_direction(metric);
  s.old_count = static_cast<int>(old_values.size());
  s.new_count = static_cast<int>(new_values.size());
  s.old_median = median_of(old_values);
  s.new_median = median_of(new_values);
  s.change = relative_change(s.old_median, s.new_median);
  const MannWhitneyResult test = mann_whitney_u(old_values, new_values);
  s.p_value = test.p_value;
  s.exact = test.exact;
  if (s.old_count < settings.minimum_repetitions || s.new_count < settings.minimum_repetitions) {
    s.verdict = Verdict::too_few_repetitions;
  } else if (s.p_value < settings.alpha && std::abs(s.change) >= settings.minimum_effect) {
    if (s.direction == Direction::unknown) {
      s.verdict = Verdict::changed_without_direction;
    } else {
      s.verdict = is_worse(s.direction, s.change) ? Verdict::regression : Verdict::improvement;
    }
  }
  return s;
}

bool is_gated_summary_count(const std::string& metric) {
  return metric == "fail" || metric == "error" || metric == "non_finite_cases";
}

SeriesComparison compare_count(const std::string& benchmark, const std::string& metric, double old_value,
                               double new_value) {
  SeriesComparison s;
  s.benchmark = benchmark;
  s.metric = metric;
  s.direction = Direction::lower_is_better;
  s.old_count = s.new_count = 1;
  s.old_median = old_value;
  s.new_median = new_value;
  s.change = relative_change(old_value, new_value);
  s.p_value = 0;
  s.judged_by_count = true;
  if (new_value > old_value) s.verdict = Verdict::regression;
  if (new_value < old_value) s.verdict = Verdict::improvement;
  return s;
}

int CheckReport::count(Verdict verdict) const {
  int n = 0;
  for (const SeriesComparison& s : series) n += s.verdict == verdict ? 1 : 0;
  return n;
}

void compare_benchmarks(const SeriesValues& old_values, const SeriesValues& new_values, const CheckSettings& settings,
                        CheckReport& report) {
  for (const auto& [key, values] : new_values) {
    auto old = old_values.find(key);
    if (old == old_values.end()) {
      report.only_new.push_back(key);
      continue;
    }
    report.series.push_back(compare_series(key.first, key.second, old->second, values, settings));
  }
  for (const auto& [key, values] : old_values)
    if (new_values.count(key) == 0) report.only_old.push_back(key);
}

void compare_summaries(const SeriesValues& old_values, const SeriesValues& new_values, CheckReport& report) {
  for (const auto& [key, values] : new_values) {
    if (!is_gated_summary_count(key.second)) continue;
    auto old = old_values.find(key);
    if (old == old_values.end() || old->second.empty() || values.empty()) continue;
    report.series.push_back(compare_count(key.first, key.second, old->second.back(), values.back()));
  }
}

void compare_run_pass_counts(const std::vector<PassCount>& old_counts, const std::vector<PassCount>& new_counts,
                             CheckReport& report) {
  const GateResult gate = compare_pass_counts(old_counts, new_counts);
  report.pass_counts_compared = true;
  report.pass_counts_in_common = static_cast<int>(new_counts.size() - gate.added.size());
  report.pass_count_rises = gate.rises;
  report.pass_count_drops = gate.drops;
}

std::string check_report_text(const CheckReport& report, const CheckSettings& settings, bool all_series) {
  std::ostringstream out;
  out << "comparing " << report.new_label << "\n  against " << report.old_label << "\n";
  for (const PassCountChange& change : report.pass_count_rises) out << "REGRESSION " << pass_count_line(change) << "\n";
  for (const SeriesComparison& s : report.series)
    if (s.verdict == Verdict::regression) out << "REGRESSION " << series_line(s) << "\n";
  for (const PassCountChange& change : report.pass_count_drops)
    out << "improvement " << pass_count_line(change) << "\n";
  for (const SeriesComparison& s : report.series)
    if (s.verdict == Verdict::improvement) out << "improvement " << series_line(s) << "\n";
  for (const SeriesComparison& s : report.series)
    if (s.verdict == Verdict::changed_without_direction)
      out << "warning: changed, direction unknown (not judged): " << series_line(s) << "\n";
  for (const SeriesComparison& s : report.series)
    if (s.verdict == Verdict::too_few_repetitions)
      out << "warning: too few repetitions (need " << settings.minimum_repetitions
          << " a side; not judged): " << series_line(s) << "\n";
  if (all_series)
    for (const SeriesComparison& s : report.series)
      if (s.verdict == Verdict::unchanged) out << "unchanged " << series_line(s) << "\n";
  std::set<std::string> new_benchmarks, old_benchmarks;
  for (const SeriesKey& key : report.only_new) new_benchmarks.insert(key.first);
  for (const SeriesKey& key : report.only_old) old_benchmarks.insert(key.first);
  for (const std::string& name : new_benchmarks) out << "note: new (nothing to compare with): " << name << "\n";
  for (const std::string& name : old_benchmarks) out << "note: not in the new run: " << name << "\n";
  const int regressions = report.count(Verdict::regression) + static_cast<int>(report.pass_count_rises.size());
  out << fmt::format(
      "{} series compared: {} regression(s), {} improvement(s), {} with too few repetitions, {} changed "
      "without a direction",
      report.series.size(), regressions,
      report.count(Verdict::improvement) + static_cast<int>(report.pass_count_drops.size()),
      report.count(Verdict::too_few_repetitions), report.count(Verdict::changed_without_direction));
  if (report.pass_counts_compared)
    out << fmt::format("; {} pass counts compared, {} rose, {} fell", report.pass_counts_in_common,
                       report.pass_count_rises.size(), report.pass_count_drops.size());
  out << fmt::format(" (U test at alpha {}, minimum effect {:.0f}% on the median)\n", settings.alpha,
                     settings.minimum_effect * 100.0);
  return out.str();
}

}  // namespace mpshade::perf

namespace mpshade::perf {

std::string run_label(const RunInfo& run) {
  return "run " + std::to_string(run.id) + " (commit " + run.commit + ", " + run.date + ", machine " + run.machine +
         ", " + run.build_configuration + ")";
}

std::variant<CheckReport, std::string> check_history(const HistoryDatabase& database,
                                                     const HistoryCheckOptions& options,
                                                     const CheckSettings& settings) {
  const std::vector<RunInfo> runs = database.runs();
  if (runs.empty()) throw HistoryError("the perf history holds no run (record one: mpshade perf record)");
  auto find_run = [&](long long id, const char* option) {
    for (const RunInfo& run : runs)
      if (run.id == id) return run;
    throw HistoryError(std::string(option) + " " + std::to_string(id) + ": no such run (the history holds runs " +
                       std::to_string(runs.front().id) + " to " + std::to_string(runs.back().id) + ")");
  };
  const RunInfo current = options.run ? find_run(options.run, "--run") : runs.back();
  std::vector<RunInfo> candidates;  // newest first
  if (options.against) {
    candidates.push_back(find_run(options.against, "--against"));
  } else {
    for (auto run = runs.rbegin(); run != runs.rend(); ++run)
      if (run->id < current.id && run->machine == current.machine &&
          run->build_configuration == current.build_configuration)
        candidates.push_back(*run);
  }
  if (candidates.empty())
    return run_label(current) + " is the first on machine " + current.machine + " with a " +
           current.build_configuration + " build: nothing to compare it with";

  const std::vector<InputKind> benchmark_kind = {InputKind::benchmark};
  const std::vector<InputKind> summary_kinds = {InputKind::conform, InputKind::sweep};
  struct Loaded {
    SeriesValues benchmarks, summaries;
    std::vector<PassCount> pass_counts;
  };
  // Candidates are read when first needed: most series are found in the newest one.
  std::vector<std::optional<Loaded>> cache(candidates.size());
  auto loaded = [&](std::size_t i) -> const Loaded& {
    if (!cache[i])
      cache[i] =
          Loaded{database.samples_of(candidates[i].id, benchmark_kind),
                 database.samples_of(candidates[i].id, summary_kinds), database.pass_counts_of(candidates[i].id)};
    return *cache[i];
  };
  std::set<long long> used;
  const std::size_t window = options.against ? 1 : static_cast<std::size_t>(std::max(1, options.window));

  // Each series' old values: pooled over the `window` most recent candidates that have it.
  auto old_series = [&](const SeriesValues& fresh, SeriesValues Loaded::*part, std::size_t depth) {
    SeriesValues old;
    for (const auto& [key, values] : fresh) {
      std::size_t found = 0;
      for (std::size_t i = 0; i < candidates.size() && found < depth; ++i) {
        const SeriesValues& earlier = loaded(i).*part;
        auto hit = earlier.find(key);
        if (hit == earlier.end()) continue;
        std::vector<double>& pooled = old[key];
        pooled.insert(pooled.end(), hit->second.begin(), hit->second.end());
        used.insert(candidates[i].id);
        ++found;
      }
    }
    return old;
  };

  CheckReport report;
  report.new_label = run_label(current);
  const SeriesValues new_benchmarks = database.samples_of(current.id, benchmark_kind);
  compare_benchmarks(old_series(new_benchmarks, &Loaded::benchmarks, window), new_benchmarks, settings, report);
  report.only_old.clear();
  for (const auto& [key, values] : loaded(0).benchmarks)
    if (new_benchmarks.count(key) == 0) report.only_old.push_back(key);
  const SeriesValues new_summaries = database.samples_of(current.id, summary_kinds);
  compare_summaries(old_series(new_summaries, &Loaded::summaries, 1), new_summaries, report);
  const std::vector<PassCount> new_counts = database.pass_counts_of(current.id);
  if (!new_counts.empty()) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (loaded(i).pass_counts.empty()) continue;
      compare_run_pass_counts(loaded(i).pass_counts, new_counts, report);
      used.insert(candidates[i].id);
      break;
    }
  }
  if (used.empty()) {
    report.old_label = "nothing: no earlier run shares a series with it";
  } else {
    std::string ids;
    for (long long id : used) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    const RunInfo& newest_used = find_run(*used.rbegin(), "run");
    report.old_label =
        (used.size() == 1 ? run_label(newest_used) : "runs " + ids + " (newest: " + run_label(newest_used) + ")");
    if (window > 1) report.old_label += ", each series pooled over up to " + std::to_string(window) + " runs";
  }
  return report;
}

}  // namespace mpshade::perf
