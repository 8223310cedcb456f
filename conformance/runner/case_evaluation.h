// The verdict of one conformance case: a multipass image against the reference, judged by the test
// file's expectation for that precision (corpus/README.md, "[expect P ...]"). Pure: no GL, no files,
// so the rule that decides pass / expected divergence / fail is tested on hand-made images.
#pragma once

#include <map>
#include <string>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/numeric.h"
#include "core/image/image.h"
#include "core/support/precision.h"
#include "core/testfile/test_file.h"

namespace mpshade::conformance {

enum class CaseStatus {
  pass,                 // every bound of the expectation holds
  expected_divergence,  // the expectation declares a divergence (with its reason), and its bounds hold
  fail,                 // a bound or the non-finite rule is violated
  error,                // the test could not be rendered (a shader, scene or driver problem)
};
std::string_view case_status_name(CaseStatus status);  // "pass", "expected-divergence", "fail", "error"

struct CaseEvaluation {
  CaseStatus status = CaseStatus::pass;
  std::map<testfile::Metric, double> metrics;  // every metric, bounded or not
  metrics::NonFiniteCensus census;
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
