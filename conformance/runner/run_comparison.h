// Two conformance runs side by side (`mpshade compare-runs A.json B.json`, `mpshade conform --compare
// OLD.json`), as piglit's summary shows its users: the cases fixed, the cases regressed, the cases new in B
// and removed from A, and the cases whose metrics or pass counts moved by more than a threshold although
// their verdict stayed.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "conformance/runner/case_runner.h"

namespace mpshade::conformance {

struct MetricDrift {
  std::string metric;  // a metric name (testfile::metric_name) or "passes"
  double before = 0, after = 0;
};

struct CaseChange {
  std::string test_id;
  Precision precision = Precision::fp32;
  std::string before_status, after_status;  // empty for a case that is new or removed
  std::vector<MetricDrift> drifts;
};

struct RunComparison {
  std::vector<CaseChange> fixes;        // bad in A, good in B
  std::vector<CaseChange> regressions;  // good in A, bad in B
  std::vector<CaseChange> changed;      // bad in both, with another status (fail → crash)
  std::vector<CaseChange> added;        // in B only
  std::vector<CaseChange> removed;      // in A only
  std::vector<CaseChange> drifted;      // same verdict, a metric moved beyond the threshold
  std::size_t compared = 0;             // cases in both
};

// A metric drifts when |after − before| > relative_threshold · max(|before|, |after|) and that maximum is
// above `absolute_floor` (differences among values at the noise level of binary32 are not drift). Pass
// counts drift whenever they change.
RunComparison compare_runs(const std::vector<CaseResult>& before, const std::vector<CaseResult>& after,
                           double relative_threshold = 0.5, double absolute_floor = 1e-6);

std::string comparison_table(const RunComparison& comparison, const std::string& before_name,
                             const std::string& after_name);
nlohmann::json comparison_json(const RunComparison& comparison, const std::string& before_name,
                               const std::string& after_name);

}  // namespace mpshade::conformance
