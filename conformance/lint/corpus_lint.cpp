// The corpus lint's rules on one test and its reference (corpus_lint.h lists them).
#include "conformance/lint/corpus_lint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "conformance/runner/case_evaluation.h"

namespace mpshade::conformance::lint {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

bool is_background(const image::Rgba& pixel) { return pixel.r == 0 && pixel.g == 0 && pixel.b == 0 && pixel.a == 0; }

// One store's worst rounding of `value` at `precision` (corpus/README.md, "Error units"): half an rgba8 level;
// binary16 rounded toward zero keeps 11 bits (< 2⁻¹⁰·|v|, and values below the smallest subnormal 2⁻²⁴ go to
// 0); binary32 is what the image already holds.
double one_store(Precision precision, double value) {
  switch (precision) {
    case Precision::rgba8: return 0.5 / 255;
    case Precision::fp16: return std::ldexp(std::fabs(value), -10) + std::ldexp(1.0, -24);
    case Precision::fp32: return std::ldexp(std::fabs(value), -24);
  }
  return 0;
}

// The largest |store(ref) − ref| beyond one store, or a NaN when storing changes a value's class (NaN → 0 at
// rgba8, +inf → 1): 0 when the precision's format holds the reference to one store everywhere.
double largest_store_loss(const image::Image& reference, const image::Image& stored, Precision precision) {
  double loss = 0;
  const float* r = reference.channel_data();
  const float* s = stored.channel_data();
  for (size_t i = 0; i < reference.pixel_count() * 4; ++i) {
    if (!std::isfinite(r[i]) || !std::isfinite(s[i])) {
      bool same = (std::isnan(r[i]) && std::isnan(s[i])) || r[i] == s[i];
      if (!same) return std::nan("");
      continue;
    }
    double beyond = std::fabs(static_cast<double>(s[i]) - r[i]) - one_store(precision, r[i]);
    loss = std::max(loss, beyond);
  }
  return loss;
}

bool has_nan(const image::Image& image) {
  const float* values = image.channel_data();
  return std::any_of(values, values + image.pixel_count() * 4, [](float value) { return std::isnan(value); });
}

bool bounds_a_value(testfile::Metric metric) { return metric != testfile::Metric::flip_mean; }

}  // namespace

ReferenceShape describe_reference(const image::Image& reference) {
  ReferenceShape shape;
  shape.width = reference.width();
  shape.height = reference.height();
  double low[4], high[4];
  std::fill(low, low + 4, INFINITY);
  std::fill(high, high + 4, -INFINITY);
  bool finite_seen[4] = {}, non_finite_seen[4] = {};
  const image::Rgba* first_covered = nullptr;
  for (const image::Rgba& pixel : reference.pixels()) {
    const float* channels = &pixel.r;
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(channels[c])) {
        non_finite_seen[c] = true;
        continue;
      }
      finite_seen[c] = true;
      low[c] = std::min(low[c], static_cast<double>(channels[c]));
      high[c] = std::max(high[c], static_cast<double>(channels[c]));
      shape.largest_magnitude = std::max(shape.largest_magnitude, std::fabs(static_cast<double>(channels[c])));
    }
    if (is_background(pixel)) continue;
    ++shape.covered;
    if (first_covered == nullptr) {
      first_covered = &pixel;
      continue;
    }
    const float* first = &first_covered->r;
    for (int c = 0; c < 4; ++c) {
      bool finite = std::isfinite(channels[c]), first_finite = std::isfinite(first[c]);
      if (finite != first_finite || (finite && std::fabs(channels[c] - first[c]) > same_colour)) shape.trivial = false;
      if (!finite && !first_finite && std::isnan(channels[c]) != std::isnan(first[c])) shape.trivial = false;
    }
  }
  for (int c = 0; c < 4; ++c) {
    if (finite_seen[c]) shape.has_finite = true;
    if (finite_seen[c]) shape.largest_range = std::max(shape.largest_range, high[c] - low[c]);
    if (finite_seen[c] && non_finite_seen[c]) shape.mixed_finiteness = true;
  }
  return shape;
}

std::vector<Finding> lint_test(const testfile::TestFile& test, const std::string& test_id,
                               const image::Image& reference, const Options& options, metrics::FlipEvaluator& flip) {
  std::vector<Finding> findings;
  std::optional<Precision> current;  // the precision being judged, once the loop below runs
  auto report = [&](bool is_error, std::string rule, std::string message) {
    findings.push_back(Finding{test_id, is_error, std::move(rule), std::move(message), current});
  };
  const ReferenceShape shape = describe_reference(reference);

  if (shape.trivial && !test.constant) {
    report(true, "trivial",
           shape.covered == 0
               ? "the reference is the background alone (no pixel differs from (0,0,0,0)): make the test draw "
                 "something an executor can get wrong"
               : "the reference is one colour" +
                     std::string(shape.covered < static_cast<long long>(reference.pixel_count()) ? " on the background"
                                                                                                 : "") +
                     " (every covered pixel within 1/255 per channel): make it vary, or say why with "
                     "'constant: REASON' in [test]");
  }
  if (!shape.trivial && test.constant) {
    report(true, "stale-constant",
           "says 'constant: " + *test.constant + "' but its reference varies (largest channel range " +
               number(shape.largest_range) + "): drop the key");
  }

  const image::Image background(reference.width(), reference.height(), image::Rgba{0, 0, 0, 0});
  const image::Image opaque_black(reference.width(), reference.height(), image::Rgba{0, 0, 0, 1});
  const struct {
    const image::Image* image;
    const char* name;
  } null_results[] = {{&background, "the background alone (0,0,0,0)"}, {&opaque_black, "an opaque black image"}};

  for (Precision precision : all_precisions) {
    current = precision;
    const testfile::Expectation& expectation = test.expectation(precision);
    const std::string where = "[expect " + std::string(precision_name(precision)) + "]";
    for (const auto& null : null_results) {
      CaseEvaluation verdict = evaluate_case(reference, *null.image, precision, expectation, flip);
      if (verdict.status == CaseStatus::pass || verdict.status == CaseStatus::expected_divergence) {
        report(true, "null-passes",
               std::string(null.name) + " meets " + where + " (" + std::string(case_status_name(verdict.status)) +
                   "): its bounds cannot tell an executor that draws nothing from a correct one");
        break;  // one null result that passes says it
      }
    }

    const image::Image stored = stored_reference(reference, precision);
    const ReferenceShape stored_shape = describe_reference(stored);
    for (const testfile::Bound& bound : expectation.bounds) {
      // A reference with no finite value has no signal to bound: its non-finite rule is the check.
      if (!bounds_a_value(bound.metric) || !shape.has_finite) continue;
      double signal =
          bound.metric == testfile::Metric::stored_max_abs ? stored_shape.largest_range : shape.largest_range;
      const char* signal_name = bound.metric == testfile::Metric::stored_max_abs
                                    ? "the stored reference's largest channel range"
                                    : "the reference's largest channel range";
      // A format that saturates a varying reference to one value (isl+ values all above 1 at rgba8) leaves one
      // colour to check, as a constant test does: its signal is that colour's magnitude.
      if (bound.metric == testfile::Metric::stored_max_abs && stored_shape.trivial && !shape.trivial) {
        signal = stored_shape.largest_magnitude;
        signal_name = "the stored reference's largest magnitude (the format stores one colour)";
      }
      if (test.constant) {
        signal = shape.largest_magnitude;
        signal_name = "the constant reference's largest magnitude";
      }
      if (bound.limit >= signal) {
        report(true, "bound-above-signal",
               where + " line " + std::to_string(bound.line) + ": " + std::string(testfile::metric_name(bound.metric)) +
                   " " + number(bound.limit) + " is not below " + signal_name + " " + number(signal) +
                   ": the bound cannot fail on a wrong image of the same range");
      }
    }

    if (!expectation.divergence) continue;
    bool numeric = std::any_of(expectation.bounds.begin(), expectation.bounds.end(),
                               [](const testfile::Bound& bound) { return bounds_a_value(bound.metric); });
    if (!numeric) {
      report(true, "divergence-no-bound",
             where + " declares a divergence ('" + *expectation.divergence +
                 "') with no numeric bound: add stored-max-abs (against the format-stored reference) or max-abs");
    }
    double loss = largest_store_loss(reference, stored, precision);
    // isl clamps every fragment colour to [0,1] (GL_CLAMP_FRAGMENT_COLOR), which turns a NaN into 0 on llvmpipe
    // (measured, docs/ARCHITECTURE.md "Known problems"), whereas the reference keeps NaN visible and the float
    // formats store it as NaN: an isl reference with a NaN diverges in its final values at every precision.
    if (test.dialect == "isl" && has_nan(reference)) loss = std::nan("");
    if (loss == 0) {
      report(options.strict, "divergence-does-not-diverge",
             where + " declares a divergence ('" + *expectation.divergence + "') but the " +
                 std::string(precision_name(precision)) +
                 " format holds the reference to one store everywhere: if the loss is in intermediate values, argue "
                 "a bound for it; otherwise replace the divergence with bounds");
    }
  }
  return findings;
}

void accept_smoke(const testfile::TestFile& test, const std::string& test_id, std::vector<Finding>& findings) {
  for (Precision precision : all_precisions) {
    const testfile::Expectation& expectation = test.expectation(precision);
    if (!expectation.smoke) continue;
    const auto without_force = [&](const Finding& finding) {
      return finding.precision == precision && (finding.rule == "null-passes" || finding.rule == "divergence-no-bound");
    };
    const auto accepted = std::remove_if(findings.begin(), findings.end(), without_force);
    const bool had_none = accepted == findings.end();
    findings.erase(accepted, findings.end());
    const std::string where = "[expect " + std::string(precision_name(precision)) + "]";
    if (had_none) {
      findings.push_back(Finding{test_id, true, "stale-smoke",
                                 where + " says 'smoke: " + *expectation.smoke +
                                     "' but its expectation fails an image that draws nothing: drop the key",
                                 precision});
    } else {
      findings.push_back(Finding{test_id, false, "smoke",
                                 where +
                                     " is a smoke expectation: an image that draws nothing meets it, accepted for "
                                     "its stated reason: " +
                                     *expectation.smoke,
                                 precision});
    }
  }
}

}  // namespace mpshade::conformance::lint
