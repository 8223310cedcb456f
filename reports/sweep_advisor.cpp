// Pareto fronts, budgets and the cheapest adequate configuration of a sweep (see sweep_advisor.h).
#include "reports/sweep_advisor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "conformance/runner/case_report.h"

namespace mpshade::reports {

namespace {

using conformance::CaseResult;
using conformance::CaseStatus;

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  return parts;
}

// Each value once, none empty; `parse_one` gives the value or nullopt.
template <typename Value, typename Parse>
std::variant<std::vector<Value>, std::string> parse_list(const std::string& text, const char* what,
                                                         const std::string& expected, Parse parse_one) {
  std::vector<Value> values;
  std::set<std::string> seen;
  if (text.empty()) return std::string("empty list: give ") + expected;
  for (const std::string& part : split_commas(text)) {
    if (part.empty()) return std::string("an empty ") + what + " in '" + text + "': give " + expected;
    std::optional<Value> value = parse_one(part);
    if (!value) return "'" + part + "' is not a " + what + ": give " + expected;
    if (!seen.insert(part).second) return "'" + part + "' is given twice";
    values.push_back(*value);
  }
  return values;
}

std::optional<double> parse_number(const std::string& text) {
  double value = 0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

int precision_rank(Precision precision) {
  return precision == Precision::rgba8 ? 0 : precision == Precision::fp16 ? 1 : 2;
}

}  // namespace

std::variant<Budget, std::string> parse_budget(const std::string& text) {
  Budget budget;
  if (text.empty()) return std::string("empty budget: give METRIC=VALUE, e.g. flip-mean=0.01");
  for (const std::string& part : split_commas(text)) {
    std::size_t equals = part.find('=');
    if (equals == std::string::npos)
      return "'" + part + "': give METRIC=VALUE (metrics: max-abs, mean-abs, rmse, flip-mean, stored-max-abs)";
    std::string name = part.substr(0, equals);
    std::optional<testfile::Metric> metric = testfile::parse_metric(name);
    if (!metric) return "'" + name + "' is not a metric: give max-abs, mean-abs, rmse, flip-mean or stored-max-abs";
    std::optional<double> value = parse_number(part.substr(equals + 1));
    if (!value || *value < 0) return "'" + part.substr(equals + 1) + "' (for " + name + "): give a number ≥ 0";
    if (!budget.bounds.emplace(*metric, *value).second) return "'" + name + "' is given twice";
  }
  return budget;
}

std::string budget_text(const Budget& budget) {
  if (budget.bounds.empty()) return "the tests' [expect] bounds";
  std::string text;
  for (const auto& [metric, value] : budget.bounds) {
    char number[32];
    std::snprintf(number, sizeof number, "%g", value);
    text += (text.empty() ? "" : ",") + std::string(testfile::metric_name(metric)) + "=" + number;
  }
  return text;
}

std::variant<std::vector<Precision>, std::string> parse_precision_list(const std::string& text) {
  return parse_list<Precision>(text, "precision", "rgba8, fp16 or fp32, comma-separated",
                               [](const std::string& part) { return parse_precision(part); });
}

std::variant<std::vector<int>, std::string> parse_lut_size_list(const std::string& text) {
  return parse_list<int>(text, "table size", "whole numbers from 2 to 65536, comma-separated",
                         [](const std::string& part) -> std::optional<int> {
                           std::optional<double> value = parse_number(part);
                           if (!value || *value != std::floor(*value) || *value < 2 || *value > 65536)
                             return std::nullopt;
                           return static_cast<int>(*value);
                         });
}

std::variant<std::vector<select::CostModel>, std::string> parse_cost_model_list(const std::string& text) {
  return parse_list<select::CostModel>(text, "cost model", "passes or time, comma-separated",
                                       [](const std::string& part) { return select::parse_cost_model(part); });
}

std::variant<std::vector<std::string>, std::string> parse_target_list(const std::string& text) {
  return parse_list<std::string>(text, "target", select::target_names_text() + ", comma-separated",
                                 [](const std::string& part) -> std::optional<std::string> {
                                   if (select::find_target(part)) return part;
                                   return std::nullopt;
                                 });
}

double CategoryAdvice::share(Precision precision) const {
  return tests > 0
             ? static_cast<double>(cheapest_precision[static_cast<std::size_t>(precision_rank(precision))]) / tests
             : 0;
}

bool dominates(const ConfigurationPoint& a, const ConfigurationPoint& b) {
  return a.flip_mean <= b.flip_mean && a.time_ms <= b.time_ms && (a.flip_mean < b.flip_mean || a.time_ms < b.time_ms);
}

std::vector<std::size_t> pareto_front(const std::vector<ConfigurationPoint>& points) {
  auto candidate = [](const ConfigurationPoint& point) {
    return point.rendered && point.folded_into.empty() && std::isfinite(point.flip_mean) &&
           std::isfinite(point.time_ms);
  };
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!candidate(points[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j)
      dominated = j != i && candidate(points[j]) && dominates(points[j], points[i]);
    if (!dominated) front.push_back(i);
  }
  std::stable_sort(front.begin(), front.end(),
                   [&](std::size_t a, std::size_t b) { return points[a].time_ms < points[b].time_ms; });
  return front;
}

bool meets_budget(const CaseResult& result, const Budget& budget) {
  if (!result.evaluation) return false;
  if (budget.bounds.empty()) return result.status == CaseStatus::pass;
  if (result.evaluation->census.failures > 0) return false;
  for (const auto& [metric, bound] : budget.bounds) {
    auto found = result.evaluation->metrics.find(metric);
    if (found == result.evaluation->metrics.end() || !(found->second <= bound)) return false;
  }
  return true;
}

std::optional<std::size_t> cheapest_adequate(const std::vector<ConfigurationPoint>& points, double time_tolerance) {
  std::optional<double> fastest;
  for (const ConfigurationPoint& point : points)
    if (point.adequate && (!fastest || point.time_ms < *fastest)) fastest = point.time_ms;
  if (!fastest) return std::nullopt;
  std::optional<std::size_t> best;
  auto key = [&](std::size_t i) {
    return std::make_tuple(precision_rank(points[i].configuration.precision), points[i].passes, points[i].memory_bytes,
                           i);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].adequate || points[i].time_ms > *fastest * (1 + time_tolerance)) continue;
    if (!best || key(i) < key(*best)) best = i;
  }
  return best;
}

ConfigurationPoint configuration_point(const CaseResult& result, const Budget& budget) {
  ConfigurationPoint point;
  point.configuration = result.configuration();
  point.label = conformance::configuration_label(point.configuration);
  point.folded_into = result.folded_into;
  point.status = result.status;
  point.passes = result.pass_count;
  point.pixels_filled = result.pixels_filled;
  point.memory_bytes = result.texture_bytes + result.framebuffer_bytes;
  point.time_ms = result.warm ? result.warm->wall_median : result.gpu_milliseconds;
  if (result.evaluation) {
    point.rendered = true;
    const auto& metrics = result.evaluation->metrics;
    auto value = [&](testfile::Metric metric) {
      auto found = metrics.find(metric);
      return found == metrics.end() ? 0.0 : found->second;
    };
    point.flip_mean = value(testfile::Metric::flip_mean);
    point.max_abs = value(testfile::Metric::max_abs);
    point.result_nan = result.evaluation->census.test_nan;
    point.result_inf = result.evaluation->census.test_inf;
    point.non_finite_failures = result.evaluation->census.failures;
  }
  if (result.extra) {
    point.flip_max = result.extra->flip_max;
    point.psnr = result.extra->psnr;
    point.ulp_max = result.extra->ulp_max;
  }
  point.adequate = meets_budget(result, budget);
  return point;
}

SweepAdvice advise(const std::vector<CaseResult>& results, const AdvisorSettings& settings) {
  SweepAdvice advice;
  std::map<std::string, std::size_t> index_of_test;
  for (const CaseResult& result : results) {
    auto [found, inserted] = index_of_test.emplace(result.test_id, advice.tests.size());
    if (inserted) {
      advice.tests.emplace_back();
      advice.tests.back().test_id = result.test_id;
      advice.tests.back().category = conformance::category_of(result.test_id);
    }
    advice.tests[found->second].points.push_back(configuration_point(result, settings.budget));
  }
  std::map<std::string, CategoryAdvice> categories;
  for (TestAdvice& test : advice.tests) {
    test.pareto = pareto_front(test.points);
    test.cheapest = cheapest_adequate(test.points, settings.time_tolerance);
    for (std::size_t i = 0; i < test.points.size() && !test.fp32_baseline; ++i)
      if (test.points[i].configuration.precision == Precision::fp32 && test.points[i].rendered) test.fp32_baseline = i;
    for (const std::string& name : {test.category, std::string("(all)")}) {
      CategoryAdvice& category = categories[name];
      category.category = name;
      ++category.tests;
      if (!test.cheapest) {
        ++category.without_adequate;
        continue;
      }
      const ConfigurationPoint& chosen = test.points[*test.cheapest];
      ++category.cheapest_precision[static_cast<std::size_t>(precision_rank(chosen.configuration.precision))];
      ++category.cheapest_target[chosen.configuration.target];
      if (!test.fp32_baseline) continue;
      const ConfigurationPoint& fp32 = test.points[*test.fp32_baseline];
      ++category.compared;
      category.chosen_ms += chosen.time_ms;
      category.fp32_ms += fp32.time_ms;
      category.chosen_bytes += chosen.memory_bytes;
      category.fp32_bytes += fp32.memory_bytes;
    }
  }
  for (auto& [name, category] : categories)
    if (name != "(all)") advice.categories.push_back(category);
  if (categories.count("(all)")) advice.categories.push_back(categories["(all)"]);
  return advice;
}

}  // namespace mpshade::reports
