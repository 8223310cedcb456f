// Metrics of one case and the rule that turns them into a verdict (see case_evaluation.h).
#include "conformance/runner/case_evaluation.h"

#include <cmath>
#include <cstdio>

#include "conformance/metrics/statistics.h"
#include "refrender/format_emulation.h"

namespace mpshade::conformance {

namespace {

// -1 NaN, 1 +Inf, 2 −Inf, 0 finite.
int value_class(float value) {
  if (std::isnan(value)) return -1;
  if (std::isinf(value)) return value > 0 ? 1 : 2;
  return 0;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// The first pixel and channel where `violates(ref, test)` holds, described; empty when none.
template <typename Violates>
std::string first_violation(const image::Image& reference, const image::Image& test, Violates violates,
                            std::size_t& count) {
  std::string where;
  count = 0;
  static const char* channel_names[] = {"R", "G", "B", "A"};
  for (int y = 0; y < reference.height(); ++y) {
    for (int x = 0; x < reference.width(); ++x) {
      const float* r = &reference.at(x, y).r;
      const float* t = &test.at(x, y).r;
      for (int c = 0; c < 4; ++c) {
        if (!violates(r[c], t[c])) continue;
        if (count++ == 0)
          where = "first at (" + std::to_string(x) + ", " + std::to_string(y) + ") " + channel_names[c] + ": ref " +
                  number(r[c]) + ", result " + number(t[c]);
      }
    }
  }
  return where;
}

}  // namespace

std::string_view case_status_name(CaseStatus status) {
  switch (status) {
    case CaseStatus::pass: return "pass";
    case CaseStatus::expected_divergence: return "expected-divergence";
    case CaseStatus::fail: return "fail";
    case CaseStatus::error: return "error";
    case CaseStatus::crash: return "crash";
    case CaseStatus::timeout: return "timeout";
    case CaseStatus::resource_error: return "resource-error";
    case CaseStatus::not_supported: return "not-supported";
  }
  return "?";
}

std::optional<CaseStatus> parse_case_status(std::string_view name) {
  for (CaseStatus status : all_case_statuses)
    if (case_status_name(status) == name) return status;
  return std::nullopt;
}

bool case_status_is_good(CaseStatus status) {
  return status == CaseStatus::pass || status == CaseStatus::expected_divergence || status == CaseStatus::not_supported;
}

image::Image stored_reference(const image::Image& reference, Precision precision) {
  image::Image stored = reference;
  for (image::Rgba& pixel : stored.pixels())
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b, &pixel.a})
      *channel = static_cast<float>(reference::emulate_framebuffer_store(precision, *channel));
  return stored;
}

CaseEvaluation evaluate_case(const image::Image& reference, const image::Image& test, Precision precision,
                             const testfile::Expectation& expectation, metrics::FlipEvaluator& flip) {
  CaseEvaluation evaluation;
  metrics::NumericMetrics numeric = metrics::numeric_metrics(reference, test);
  metrics::NumericMetrics stored = metrics::numeric_metrics(stored_reference(reference, precision), test);
  evaluation.flip_map = flip.ldr(metrics::display_linear(reference), metrics::display_linear(test));
  evaluation.metrics[testfile::Metric::max_abs] = numeric.max_abs;
  evaluation.metrics[testfile::Metric::mean_abs] = numeric.mean_abs;
  evaluation.metrics[testfile::Metric::rmse] = numeric.rmse;
  evaluation.psnr = numeric.psnr;
  evaluation.metrics[testfile::Metric::flip_mean] = metrics::summarize(evaluation.flip_map).mean;
  evaluation.metrics[testfile::Metric::stored_max_abs] = stored.max_abs;
  evaluation.census = metrics::non_finite_census(reference, test);

  std::string& explanation = evaluation.explanation;
  for (const testfile::Bound& bound : expectation.bounds) {
    double value = evaluation.metrics[bound.metric];
    if (value <= bound.limit) continue;
    explanation += std::string(testfile::metric_name(bound.metric)) + " " + number(value) + " > " +
                   number(bound.limit) + " (bound at line " + std::to_string(bound.line) + ")";
    if (bound.metric == testfile::Metric::max_abs)
      explanation += ", at (" + std::to_string(numeric.max_abs_x) + ", " + std::to_string(numeric.max_abs_y) + ") " +
                     "RGBA"[numeric.max_abs_channel];
    explanation += "\n";
  }

  std::size_t count = 0;
  std::string where;
  switch (expectation.non_finite) {
    case testfile::NonFiniteRule::reference:
      where = first_violation(
          reference, test, [](float r, float t) { return std::isfinite(r) && !std::isfinite(t); }, count);
      if (count > 0)
        explanation += std::to_string(count) + " values non-finite where the reference is finite; " + where + "\n";
      break;
    case testfile::NonFiniteRule::forbid:
      where = first_violation(
          reference, test, [](float, float t) { return !std::isfinite(t); }, count);
      if (count > 0) explanation += std::to_string(count) + " non-finite values (non-finite: forbid); " + where + "\n";
      break;
    case testfile::NonFiniteRule::match:
      where = first_violation(
          reference, test, [](float r, float t) { return value_class(r) != value_class(t); }, count);
      if (count > 0)
        explanation +=
            std::to_string(count) + " values whose NaN/Inf class differs from the reference's; " + where + "\n";
      break;
  }

  if (!explanation.empty()) {
    evaluation.status = CaseStatus::fail;
  } else {
    evaluation.status = expectation.divergence ? CaseStatus::expected_divergence : CaseStatus::pass;
  }
  return evaluation;
}

}  // namespace mpshade::conformance
