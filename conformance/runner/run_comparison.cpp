// Comparing two conformance runs case by case (see run_comparison.h).
#include "conformance/runner/run_comparison.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace mpshade::conformance {

namespace {

using CaseKey = std::pair<std::string, int>;  // test id, precision

CaseKey key_of(const CaseResult& result) { return {result.test_id, static_cast<int>(result.precision)}; }

// Good in the sense of the run: a good status, or a bad one the baseline expected.
bool counts_as_good(const CaseResult& result) { return !case_outcome_is_unexpected(result.outcome); }

CaseChange change_of(const CaseResult* before, const CaseResult* after) {
  const CaseResult& any = before ? *before : *after;
  CaseChange change;
  change.test_id = any.test_id;
  change.precision = any.precision;
  if (before) change.before_status = case_status_name(before->status);
  if (after) change.after_status = case_status_name(after->status);
  return change;
}

std::vector<MetricDrift> drifts_of(const CaseResult& before, const CaseResult& after, double relative, double floor) {
  std::vector<MetricDrift> drifts;
  if (before.pass_count != after.pass_count)
    drifts.push_back({"passes", static_cast<double>(before.pass_count), static_cast<double>(after.pass_count)});
  if (!before.evaluation || !after.evaluation) return drifts;
  for (const auto& [metric, old_value] : before.evaluation->metrics) {
    auto found = after.evaluation->metrics.find(metric);
    if (found == after.evaluation->metrics.end()) continue;
    const double new_value = found->second;
    if (!std::isfinite(old_value) || !std::isfinite(new_value)) {
      if (std::isfinite(old_value) != std::isfinite(new_value))
        drifts.push_back({std::string(testfile::metric_name(metric)), old_value, new_value});
      continue;
    }
    const double scale = std::max(std::fabs(old_value), std::fabs(new_value));
    if (scale > floor && std::fabs(new_value - old_value) > relative * scale)
      drifts.push_back({std::string(testfile::metric_name(metric)), old_value, new_value});
  }
  return drifts;
}

std::string case_name(const CaseChange& change) {
  return change.test_id + "/" + std::string(precision_name(change.precision));
}

nlohmann::json change_json(const CaseChange& change) {
  nlohmann::json json = {{"case", case_name(change)}};
  if (!change.before_status.empty()) json["before"] = change.before_status;
  if (!change.after_status.empty()) json["after"] = change.after_status;
  if (!change.drifts.empty()) {
    json["drifts"] = nlohmann::json::array();
    for (const MetricDrift& drift : change.drifts)
      json["drifts"].push_back({{"metric", drift.metric}, {"before", drift.before}, {"after", drift.after}});
  }
  return json;
}

}  // namespace

RunComparison compare_runs(const std::vector<CaseResult>& before, const std::vector<CaseResult>& after,
                           double relative_threshold, double absolute_floor) {
  std::map<CaseKey, const CaseResult*> old_cases, new_cases;
  for (const CaseResult& result : before) old_cases[key_of(result)] = &result;
  for (const CaseResult& result : after) new_cases[key_of(result)] = &result;
  RunComparison comparison;
  for (const auto& [key, old_result] : old_cases) {
    auto found = new_cases.find(key);
    if (found == new_cases.end()) {
      comparison.removed.push_back(change_of(old_result, nullptr));
      continue;
    }
    const CaseResult* new_result = found->second;
    ++comparison.compared;
    CaseChange change = change_of(old_result, new_result);
    const bool was_good = counts_as_good(*old_result), is_good = counts_as_good(*new_result);
    if (was_good && !is_good) {
      comparison.regressions.push_back(std::move(change));
    } else if (!was_good && is_good) {
      comparison.fixes.push_back(std::move(change));
    } else if (old_result->status != new_result->status && !was_good) {
      comparison.changed.push_back(std::move(change));
    } else {
      change.drifts = drifts_of(*old_result, *new_result, relative_threshold, absolute_floor);
      if (!change.drifts.empty() || old_result->status != new_result->status)
        comparison.drifted.push_back(std::move(change));
    }
  }
  for (const auto& [key, new_result] : new_cases)
    if (!old_cases.count(key)) comparison.added.push_back(change_of(nullptr, new_result));
  return comparison;
}

std::string comparison_table(const RunComparison& comparison, const std::string& before_name,
                             const std::string& after_name) {
  std::string text = "comparing " + before_name + " (before) with " + after_name +
                     " (after): " + std::to_string(comparison.compared) + " cases in both\n";
  char line[512];
  std::snprintf(line, sizeof line, "%zu fixed, %zu regressed, %zu changed failure, %zu new, %zu removed, %zu drifted\n",
                comparison.fixes.size(), comparison.regressions.size(), comparison.changed.size(),
                comparison.added.size(), comparison.removed.size(), comparison.drifted.size());
  text += line;
  auto section = [&](const char* title, const std::vector<CaseChange>& changes) {
    if (changes.empty()) return;
    text += std::string("\n") + title + ":\n";
    for (const CaseChange& change : changes) {
      std::snprintf(line, sizeof line, "  %-50s %-20s -> %s\n", case_name(change).c_str(),
                    change.before_status.empty() ? "(absent)" : change.before_status.c_str(),
                    change.after_status.empty() ? "(absent)" : change.after_status.c_str());
      text += line;
      for (const MetricDrift& drift : change.drifts) {
        std::snprintf(line, sizeof line, "      %-16s %12.6g -> %-12.6g\n", drift.metric.c_str(), drift.before,
                      drift.after);
        text += line;
      }
    }
  };
  section("regressions", comparison.regressions);
  section("fixes", comparison.fixes);
  section("changed failures", comparison.changed);
  section("new cases", comparison.added);
  section("removed cases", comparison.removed);
  section("drift (same verdict)", comparison.drifted);
  return text;
}

nlohmann::json comparison_json(const RunComparison& comparison, const std::string& before_name,
                               const std::string& after_name) {
  auto list = [](const std::vector<CaseChange>& changes) {
    nlohmann::json array = nlohmann::json::array();
    for (const CaseChange& change : changes) array.push_back(change_json(change));
    return array;
  };
  return {{"before", before_name},
          {"after", after_name},
          {"compared", comparison.compared},
          {"regressions", list(comparison.regressions)},
          {"fixes", list(comparison.fixes)},
          {"changed", list(comparison.changed)},
          {"added", list(comparison.added)},
          {"removed", list(comparison.removed)},
          {"drifted", list(comparison.drifted)}};
}

}  // namespace mpshade::conformance
