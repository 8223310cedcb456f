// Writing the perf dashboard (see dashboard.h). The page's script (perf/dashboard/dashboard.js) draws
// everything from the data assembled here, so this file decides what is shown and the script how.
#include "perf/dashboard.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/support/output_file.h"
#include "perf/mann_whitney.h"
#include "perf/regression_check.h"
#include "reports/chart_js.h"

namespace mpshade::perf {

namespace {

// The summary figures worth a trend: of the "(all)" rows, per precision.
const std::set<std::string>& summary_metrics_shown() {
  static const std::set<std::string> metrics = {"pass",        "expected_divergence", "fail",   "error",
                                                "passes",      "pixels_filled",       "gpu_ms", "flip_mean_p95",
                                                "max_abs_p95", "non_finite_cases"};
  return metrics;
}

bool summary_shown(const SeriesKey& key) {
  return key.first.find("/(all)/") != std::string::npos && summary_metrics_shown().count(key.second) > 0;
}

nlohmann::json pass_count_data(const HistoryDatabase& database, const std::vector<RunInfo>& runs) {
  using Key = std::tuple<std::string, std::string, std::string>;
  nlohmann::json totals = nlohmann::json::array();
  std::map<Key, int> previous;     // the count in the previous run with pass counts
  std::map<Key, long long> since;  // the run from which the current count holds
  std::map<Key, std::optional<int>> delta;
  std::vector<PassCount> latest;
  long long latest_run = 0;
  for (const RunInfo& run : runs) {
    std::vector<PassCount> counts = database.pass_counts_of(run.id);
    if (counts.empty()) continue;
    std::map<std::string, long long> per_precision;
    std::map<Key, int> current;
    for (const PassCount& count : counts) {
      per_precision[count.precision] += count.passes;
      const Key key{count.test, count.target, count.precision};
      current[key] = count.passes;
      auto before = previous.find(key);
      if (before == previous.end()) {
        since[key] = run.id;
        delta[key] = std::nullopt;
      } else {
        if (before->second != count.passes) since[key] = run.id;
        delta[key] = count.passes - before->second;
      }
    }
    for (const auto& [precision, passes] : per_precision)
      totals.push_back({{"run", run.id}, {"precision", precision}, {"passes", passes}});
    previous = std::move(current);
    latest = std::move(counts);
    latest_run = run.id;
  }
  std::vector<nlohmann::json> rows;
  for (const PassCount& count : latest) {
    const Key key{count.test, count.target, count.precision};
    nlohmann::json row = {{"test", count.test},
                          {"target", count.target},
                          {"precision", count.precision},
                          {"passes", count.passes},
                          {"changed_run", since[key]}};
    row["delta"] = delta[key] ? nlohmann::json(*delta[key]) : nlohmann::json(nullptr);
    rows.push_back(row);
  }
  // Counts that changed in the latest run first (rises before falls), then those changed earlier (most recent
  // first), then the rest; by test within each group.
  const long long first_run = totals.empty() ? 0 : totals.front()["run"].get<long long>();
  std::stable_sort(rows.begin(), rows.end(), [first_run](const nlohmann::json& a, const nlohmann::json& b) {
    auto rank = [first_run](const nlohmann::json& row) -> std::pair<int, long long> {
      if (!row["delta"].is_null() && row["delta"].get<int>() > 0) return {0, 0};
      if (!row["delta"].is_null() && row["delta"].get<int>() < 0) return {1, 0};
      const long long since_run = row["changed_run"].get<long long>();
      if (since_run != first_run) return {2, -since_run};
      return {3, 0};
    };
    return rank(a) < rank(b);
  });
  return {{"run", latest_run}, {"rows", rows}, {"totals", totals}};
}

}  // namespace

nlohmann::json dashboard_data(const HistoryDatabase& database, const std::string& database_path) {
  const std::vector<RunInfo> runs = database.runs();
  const CheckSettings settings;

  // Each run checked as `mpshade perf check --run R` would: the regressions it flags.
  std::map<SeriesKey, std::vector<long long>> flagged;
  nlohmann::json latest_check = {{"text", "no run recorded yet"}, {"regressions", nlohmann::json::array()}};
  for (const RunInfo& run : runs) {
    HistoryCheckOptions options;
    options.run = run.id;
    auto outcome = check_history(database, options, settings);
    const bool latest = run.id == runs.back().id;
    if (const auto* message = std::get_if<std::string>(&outcome)) {
      if (latest) latest_check["text"] = *message;
      continue;
    }
    const CheckReport& report = std::get<CheckReport>(outcome);
    for (const SeriesComparison& s : report.series)
      if (s.verdict == Verdict::regression) flagged[{s.benchmark, s.metric}].push_back(run.id);
    if (!latest) continue;
    latest_check["text"] = check_report_text(report, settings, false);
    for (const SeriesComparison& s : report.series)
      if (s.verdict == Verdict::regression)
        latest_check["regressions"].push_back(
            {{"benchmark", s.benchmark},
             {"metric", s.metric},
             {"old_median", s.old_median},
             {"new_median", s.new_median},
             {"change", std::isinf(s.change) ? 1e308 : s.change},
             {"p", s.judged_by_count ? nlohmann::json("count") : nlohmann::json(s.p_value)}});
    for (const PassCountChange& change : report.pass_count_rises)
      latest_check["regressions"].push_back(
          {{"benchmark", change.test + " " + change.target + " " + change.precision},
           {"metric", "passes"},
           {"old_median", *change.baseline},
           {"new_median", *change.current},
           {"change", double(*change.current - *change.baseline) / std::max(1, *change.baseline)},
           {"p", "count"}});
  }

  // Every series: per run the median, min and max of its repetitions and their number.
  struct Series {
    std::string kind;
    nlohmann::json points = nlohmann::json::array();
  };
  std::map<SeriesKey, Series> series;
  nlohmann::json run_list = nlohmann::json::array();
  for (const RunInfo& run : runs) {
    std::string files;
    for (const auto& [path, kind] : database.inputs_of(run.id))
      files += (files.empty() ? "" : ", ") + std::filesystem::path(path).filename().string() + " (" + kind + ")";
    run_list.push_back({{"id", run.id},
                        {"commit", run.commit},
                        {"date", run.date},
                        {"machine", run.machine},
                        {"build", run.build_configuration},
                        {"files", files}});
    for (const auto& [kinds, kind_name] :
         {std::pair{std::vector<InputKind>{InputKind::benchmark}, "benchmark"},
          std::pair{std::vector<InputKind>{InputKind::conform, InputKind::sweep}, "summary"}}) {
      for (const auto& [key, values] : database.samples_of(run.id, kinds)) {
        if (std::string(kind_name) == "summary" && !summary_shown(key)) continue;
        Series& entry = series[key];
        entry.kind = kind_name;
        entry.points.push_back({run.id, median_of(values), *std::min_element(values.begin(), values.end()),
                                *std::max_element(values.begin(), values.end()), values.size()});
      }
    }
  }
  nlohmann::json series_list = nlohmann::json::array();
  for (const auto& [key, entry] : series) {
    series_list.push_back(
        {{"benchmark", key.first},
         {"metric", key.second},
         {"kind", entry.kind},
         {"direction", direction_name(metric_direction(key.second))},
         {"points", entry.points},
         {"regressions", flagged.count(key) ? nlohmann::json(flagged[key]) : nlohmann::json::array()}});
  }
  return {{"generated", utc_now()}, {"database", database_path},    {"runs", run_list},
          {"series", series_list},  {"latest_check", latest_check}, {"pass_counts", pass_count_data(database, runs)}};
}

std::string write_dashboard(const HistoryDatabase& database, const std::string& database_path,
                            const std::string& folder) {
  const reports::ChartJs chart_js = reports::read_chart_js();
  if (!chart_js.problem.empty()) return chart_js.problem;

  const std::string data = "window.MPSHADE_PERF = " + dashboard_data(database, database_path).dump() + ";\n";
  std::error_code failure;
  std::filesystem::create_directories(folder, failure);
  if (!std::filesystem::is_directory(folder, failure)) return "-o '" + folder + "': cannot create the folder";
  const std::filesystem::path root(folder);
  std::vector<std::pair<std::string, std::string>> files = {{"chart.min.js", chart_js.text}, {"data.js", data}};
  for (const DashboardAsset& asset : dashboard_assets()) files.emplace_back(asset.name, asset.text);
  for (const auto& [name, text] : files)
    if (!write_text_file_atomically(root / name, text)) return "-o '" + folder + "': cannot write " + name;
  return "";
}

}  // namespace mpshade::perf
