// The sweep advisor: from every test × configuration of a sweep, per test the Pareto front of error against
// time and the cheapest configuration that is good enough (a budget, or the test's own [expect] bounds), and
// per category the share of tests whose cheapest adequate precision is rgba8, fp16 or fp32 (and, over a sweep of
// several targets, whose cheapest adequate target is each one) with what that choice saves against always fp32. Pure:
// no GL, no files (its rules are tested on hand-made results).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_runner.h"

namespace mpshade::reports {

// Upper bounds on metrics ("flip-mean=0.01,max-abs=0.1"); empty: each test's own [expect] bounds decide.
struct Budget {
  std::map<testfile::Metric, double> bounds;
};
// Parses "METRIC=VALUE[,METRIC=VALUE...]" (metric names as in test files: max-abs, mean-abs, rmse, flip-mean,
// stored-max-abs; values ≥ 0); a message naming the part that is wrong otherwise.
std::variant<Budget, std::string> parse_budget(const std::string& text);
std::string budget_text(const Budget& budget);  // "flip-mean=0.01", or "the tests' [expect] bounds"

// The comma-separated axes of `mpshade sweep` (each value once; a message naming the bad value otherwise).
std::variant<std::vector<Precision>, std::string> parse_precision_list(const std::string& text);
std::variant<std::vector<int>, std::string> parse_lut_size_list(const std::string& text);  // 2 … 65536
std::variant<std::vector<select::CostModel>, std::string> parse_cost_model_list(const std::string& text);
std::variant<std::vector<std::string>, std::string> parse_target_list(const std::string& text);  // gl12 only

struct AdvisorSettings {
  Budget budget;
  // Times within this fraction of the fastest adequate configuration count as equally fast (timing noise on a
  // shared machine); among them the lowest precision wins, then the fewest passes, then the least memory.
  double time_tolerance = 0.05;
};

// One configuration of one test, as the advisor sees it.
struct ConfigurationPoint {
  conformance::CaseConfiguration configuration;
  std::string label;        // conformance::configuration_label
  std::string folded_into;  // not empty: the configuration's program is that one's (same figures)
  conformance::CaseStatus status = conformance::CaseStatus::error;
  bool rendered = false;  // it has metrics
  double flip_mean = 0, flip_max = 0, max_abs = 0, psnr = 0, ulp_max = 0;
  std::size_t result_nan = 0, result_inf = 0, non_finite_failures = 0;
  double time_ms = 0;  // warm-frame wall median; the cold frame's GPU time when no warm frames were timed
  int passes = 0;
  long long pixels_filled = 0;
  long long memory_bytes = 0;  // texture variables, tables and scratch plus the colour framebuffer
  bool adequate = false;       // meets the budget (or the test's bounds)
};

struct TestAdvice {
  std::string test_id, category;
  std::vector<ConfigurationPoint> points;    // in the sweep's order
  std::vector<std::size_t> pareto;           // indices of points on the error-time front, fastest first
  std::optional<std::size_t> cheapest;       // the cheapest adequate configuration
  std::optional<std::size_t> fp32_baseline;  // the first fp32 configuration (what "always fp32" runs)
};

struct CategoryAdvice {
  std::string category;  // "(all)" for the row over every category
  int tests = 0;
  std::array<int, 3> cheapest_precision{};     // tests whose cheapest adequate precision is rgba8, fp16, fp32
  std::map<std::string, int> cheapest_target;  // tests whose cheapest adequate configuration is on each target
  int without_adequate = 0;                    // tests no configuration of the sweep is adequate for
  // Over the tests with a choice and an fp32 configuration: summed time and memory of the choice and of fp32.
  int compared = 0;
  double chosen_ms = 0, fp32_ms = 0;
  long long chosen_bytes = 0, fp32_bytes = 0;
  double share(Precision precision) const;  // of `tests`; 0 when there are none
};

struct SweepAdvice {
  std::vector<TestAdvice> tests;           // in the results' test order
  std::vector<CategoryAdvice> categories;  // in name order, then "(all)"
};

// `a` dominates `b` when it is no worse in error and time and better in one (the Pareto order).
bool dominates(const ConfigurationPoint& a, const ConfigurationPoint& b);
// The indices of the points no other point dominates: rendered ones that were not folded, fastest first.
std::vector<std::size_t> pareto_front(const std::vector<ConfigurationPoint>& points);
// Whether a point meets the budget: every bound holds and no value is non-finite where the reference is
// finite; with no bounds, the test's own verdict (status pass; a declared divergence is not adequate).
bool meets_budget(const conformance::CaseResult& result, const Budget& budget);
// The cheapest adequate point (AdvisorSettings::time_tolerance), or none.
std::optional<std::size_t> cheapest_adequate(const std::vector<ConfigurationPoint>& points, double time_tolerance);

ConfigurationPoint configuration_point(const conformance::CaseResult& result, const Budget& budget);
SweepAdvice advise(const std::vector<conformance::CaseResult>& results, const AdvisorSettings& settings);

}  // namespace mpshade::reports
