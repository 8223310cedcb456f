// The verdict of one conformance case: a multipass image against the reference, judged by the test
// file's expectation for that precision (corpus/README.md, "[expect P ...]"). Pure: no GL, no files,
// so the rule that decides pass / expected divergence / fail is tested on hand-made images.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/numeric.h"
#include "core/image/image.h"
#include "core/support/precision.h"
#include "core/testfile/test_file.h"

namespace mpshade::conformance {

// The verdicts of a case, after dEQP's statuses. The first four come from rendering and judging the case;
// the last four from the corpus runner's supervision of the worker process that ran it
// (conformance/runner/supervised_run.h).
enum class CaseStatus {
  pass,                 // every bound of the expectation holds
  expected_divergence,  // the expectation declares a divergence (with its reason), and its bounds hold
  fail,                 // a bound or the non-finite rule is violated
  error,                // the test could not be rendered (a shader, scene or driver problem)
  crash,                // the worker died while running the case (a signal, or an internal error of mpshade)
  timeout,              // the case ran longer than the per-case timeout; its worker was killed
  resource_error,       // the case ran out of memory (the worker's limit, or the kernel killed it)
  not_supported,        // the target cannot run the case (no target refuses a case this way yet)
};
inline constexpr CaseStatus all_case_statuses[] = {CaseStatus::pass,           CaseStatus::expected_divergence,
                                                   CaseStatus::fail,           CaseStatus::error,
                                                   CaseStatus::crash,          CaseStatus::timeout,
                                                   CaseStatus::resource_error, CaseStatus::not_supported};
// "pass", "expected-divergence", "fail", "error", "crash", "timeout", "resource-error", "not-supported".
std::string_view case_status_name(CaseStatus status);
std::optional<CaseStatus> parse_case_status(std::string_view name);
// Whether the status is a good result: pass, an expected divergence, or not supported (nothing to judge).
bool case_status_is_good(CaseStatus status);

struct CaseEvaluation {
  CaseStatus status = CaseStatus::pass;
  std::map<testfile::Metric, double> metrics;  // every metric, bounded or not
  metrics::NonFiniteCensus census;
  double psnr = 0;          // dB with peak 1 (metrics::numeric_metrics), reported, never bounded
  metrics::Plane flip_map;  // LDR-FLIP per pixel, for the heatmap of a failure
  std::string explanation;  // for a failure: each violated bound with its value; empty otherwise
};

// Computes every metric of the two images (same size) and judges them. `flip` is reused across calls.
CaseEvaluation evaluate_case(const image::Image& reference, const image::Image& test, Precision precision,
                             const testfile::Expectation& expectation, metrics::FlipEvaluator& flip);

// The reference as the precision's framebuffer would store it, value by value (stored-max-abs compares
// with this): rgba8 clamps to [0,1] and rounds to k/255, fp16 rounds toward zero to binary16 as llvmpipe
// does, fp32 rounds to binary32.
image::Image stored_reference(const image::Image& reference, Precision precision);

}  // namespace mpshade::conformance
