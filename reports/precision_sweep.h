// The precision-sweep report: what each framebuffer precision costs (passes, pixels filled, GPU and render
// time) and what it loses (FLIP and numeric error against the fp64 reference, non-finite values), from the
// results of a conformance run, per precision and per category, with the cases that lose most.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "conformance/runner/case_runner.h"
#include "core/support/quantiles.h"

namespace mpshade::reports {

// Nearest-rank quantiles of a metric over the cases that have it (rendered cases).
using mpshade::nearest_rank;
using mpshade::Quantiles;

struct SweepRow {
  std::string category;  // "(all)" for the row over every category
  Precision precision = Precision::fp32;
  int cases = 0;
  std::array<int, 4> counts{};  // by conformance::CaseStatus
  long long passes = 0, pixels_filled = 0;
  double gpu_milliseconds = 0, render_milliseconds = 0;
  Quantiles flip, max_abs, mean_abs, stored_max_abs;
  int non_finite_cases = 0;  // cases whose result holds NaN or ±Inf
  // Over the tests this row shares with every precision of the sweep ("paired"): GPU time relative to the
  // fp32 row of the same category (1 for fp32 itself; 0 when fp32 is not in the sweep).
  double gpu_time_relative_to_fp32 = 0;
};

struct LossyCase {
  std::string test_id;
  Precision precision = Precision::fp32;
  conformance::CaseStatus status = conformance::CaseStatus::pass;
  double flip = 0, max_abs = 0;
  int passes = 0;
};

struct PrecisionSweep {
  std::vector<Precision> precisions;      // as found in the results, in rgba8, fp16, fp32 order
  int tests = 0;                          // distinct test files
  std::vector<SweepRow> totals;           // one per precision
  std::vector<SweepRow> categories;       // per category × precision, categories in name order
  std::vector<LossyCase> largest_losses;  // per precision, the `worst_count` highest FLIP, highest first
};

PrecisionSweep summarise_sweep(const std::vector<conformance::CaseResult>& results, int worst_count = 10);

// The report as Markdown (tables a reviewer reads) and as JSON (the same figures for dashboards).
std::string sweep_markdown(const PrecisionSweep& sweep, const std::string& corpus);
nlohmann::json sweep_json(const PrecisionSweep& sweep, const std::string& corpus);

}  // namespace mpshade::reports
