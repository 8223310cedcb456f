// Metrics of one case and the rule that turns them into a verdict (see case_evaluation.h).
#include "conformance/runner/case_evaluation.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "conformance/metrics/statistics.h"
#include "core/pass/user_table.h"
#include "core/support/internal_error.h"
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

std::string_view oracle_name(Oracle oracle) {
  switch (oracle) {
    case Oracle::compiler: return "compiler";
    case Oracle::executor: return "executor";
    case Oracle::precision: return "precision";
  }
  return "?";
}

double format_unit(Precision precision, double value) {
  double magnitude = std::fabs(value);
  // The GPU computes in binary32 from unit-scale inputs (normals, colours, texels), so below 1 its rounding
  // is absolute: N·L near 0 carries the error of the terms it cancels (measured: 25 binary32 ulp of a 0.0019
  // diffuse value on the smoke sphere). A unit of the floating formats is never below binary32's ulp of 1.
  const double arithmetic = 0x1p-23;
  switch (precision) {
    case Precision::rgba8: return 1.0 / 255;
    case Precision::fp16:
      if (!(magnitude >= 0x1p-14)) return std::max(0x1p-24, arithmetic);
      return std::max(arithmetic, std::ldexp(1.0, std::ilogb(std::min(magnitude, 65504.0)) - 10));
    case Precision::fp32:
      if (!(magnitude >= 1)) return arithmetic;
      return std::ldexp(1.0, std::ilogb(std::min(magnitude, 3.4028234663852886e38)) - 23);
  }
  return 1;
}

namespace {

// The worst of `difference(expected, actual)` over two pictures of one size (bottom row first).
template <typename Difference>
OracleCheck worst_difference(const Fp64Picture& expected, const Fp64Picture& actual, double bound,
                             Difference difference) {
  MPSHADE_ASSERT(expected.width == actual.width && expected.height == actual.height,
                 "the oracles' pictures differ in size");
  OracleCheck check;
  check.bound = bound;
  for (int y = 0; y < expected.height; ++y) {
    for (int x = 0; x < expected.width; ++x) {
      std::size_t index =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(expected.width) + static_cast<std::size_t>(x);
      const std::array<double, 4>& e = (*expected.pixels)[index];
      const std::array<double, 4>& a = (*actual.pixels)[index];
      for (std::size_t c = 0; c < 4; ++c) {
        double error;
        if (!std::isfinite(e[c]) || !std::isfinite(a[c])) {
          bool same_class = (std::isnan(e[c]) && std::isnan(a[c])) || e[c] == a[c];
          error = same_class ? 0 : std::numeric_limits<double>::infinity();
        } else {
          error = difference(e[c], a[c]);
        }
        if (error > check.error) {
          check.error = error;
          check.x = x, check.y = expected.height - 1 - y, check.channel = static_cast<int>(c);
          check.expected = e[c], check.actual = a[c];
        }
      }
    }
  }
  return check;
}

std::string located_values(const OracleCheck& check, const char* expected_name, const char* actual_name) {
  return "at (" + std::to_string(check.x) + ", " + std::to_string(check.y) + ") " + "RGBA"[check.channel] + ": " +
         expected_name + " " + number(check.expected) + ", " + actual_name + " " + number(check.actual);
}

}  // namespace

OracleCheck compiler_check(const Fp64Picture& reference, const Fp64Picture& exact_simulation, double bound) {
  return worst_difference(reference, exact_simulation, bound,
                          [](double r, double s) { return std::fabs(s - r) / std::max(1.0, std::fabs(r)); });
}

OracleCheck executor_check(const Fp64Picture& emulated_simulation, const Fp64Picture& gl, Precision precision,
                           double bound) {
  return worst_difference(emulated_simulation, gl, bound, [precision](double e, double g) {
    return std::fabs(g - e) / format_unit(precision, std::max(std::fabs(e), std::fabs(g)));
  });
}

std::vector<std::array<double, 4>> bottom_first_pixels(const image::Image& image) {
  std::vector<std::array<double, 4>> pixels(static_cast<std::size_t>(image.width()) *
                                            static_cast<std::size_t>(image.height()));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const image::Rgba& p = image.at(x, image.height() - 1 - y);
      pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) + static_cast<std::size_t>(x)] = {
          p.r, p.g, p.b, p.a};
    }
  return pixels;
}

OracleCheck executor_check(const Fp64Picture& emulated_simulation, const image::Image& gl, Precision precision,
                           double bound) {
  std::vector<std::array<double, 4>> pixels = bottom_first_pixels(gl);
  return executor_check(emulated_simulation, Fp64Picture{gl.width(), gl.height(), &pixels}, precision, bound);
}

double table_interpolation_bound(const pass::LookupTable& table) {
  double step = 0, turn = 0;
  for (const std::vector<double>& entries : table.entries) {
    for (std::size_t i = 1; i < entries.size(); ++i) {
      step = std::max(step, std::fabs(entries[i] - entries[i - 1]));
      if (i + 1 < entries.size()) turn = std::max(turn, std::fabs(entries[i + 1] - 2 * entries[i] + entries[i - 1]));
    }
  }
  return 4 * (step + turn);
}

double compiler_error_bound(const std::vector<const pass::PassProgram*>& programs) {
  double bound = 1e-9;
  for (const pass::PassProgram* program : programs) {
    std::vector<bool> read(program->lookup_tables.size(), false);
    for (const pass::Pass& p : program->passes)
      if (const auto* copy = std::get_if<pass::CopyPass>(&p))
        if (const auto* lookup = std::get_if<pass::ChannelLookup>(&copy->operation))
          read.at(static_cast<std::size_t>(lookup->table)) = true;
    // Every table the simulator reads holds binary32 entries (a texture, as on the GPU): up to half an ulp of
    // the largest entry, counted as a whole one. A shader's own table adds nothing more (the reference
    // interpolates it as the passes do); a math table adds its interpolation error.
    for (std::size_t i = 0; i < read.size(); ++i) {
      if (!read[i]) continue;
      const pass::LookupTable& table = program->lookup_tables[i];
      double largest = 0;
      for (const std::vector<double>& entries : table.entries)
        for (double entry : entries) largest = std::max(largest, std::fabs(entry));
      bound += largest * 0x1p-23;
      if (!table.function.starts_with(pass::user_table_prefix)) bound += table_interpolation_bound(table);
    }
  }
  return bound;
}

double executor_error_bound(const std::vector<const pass::PassProgram*>& programs, int pass_count,
                            Precision precision) {
  // llvmpipe's bilinear weights have 8 fractional bits (core/select/README.md, "Error"), the emulation's are
  // exact: each lookup pass may differ by its table's largest step / 256, counted in units at 1.
  double filtering = 0, amplified = 0;
  for (const pass::PassProgram* program : programs)
    for (const pass::Pass& p : program->passes) {
      // specular(e) raises N·H to e: a relative rounding error of GLSL's N·H becomes e times larger
      // (refrender/README.md measured 20 ulp for e = 20), so such a pass gets 4·e units instead of 4.
      if (const auto* geom = std::get_if<pass::GeomPass>(&p))
        if (const auto* light = std::get_if<pass::Lighting>(&geom->source);
            light && light->term == pass::LightingTerm::specular)
          amplified += 4 * std::max(0.0, std::fabs(light->specular_exponent) - 1);
      if (const auto* copy = std::get_if<pass::CopyPass>(&p))
        if (const auto* lookup = std::get_if<pass::ChannelLookup>(&copy->operation)) {
          const pass::LookupTable& table = program->lookup_tables.at(static_cast<std::size_t>(lookup->table));
          double step = 0;
          for (const std::vector<double>& entries : table.entries)
            for (std::size_t i = 1; i < entries.size(); ++i)
              step = std::max(step, std::fabs(entries[i] - entries[i - 1]));
          filtering += step / 256;
        }
    }
  return std::max(8.0, 4.0 * pass_count) + amplified + filtering / format_unit(precision, 1.0);
}

void add_oracle_checks(CaseEvaluation& evaluation, const OracleCheck& compiler, const OracleCheck& executor,
                       const testfile::Expectation& expectation) {
  evaluation.compiler = compiler;
  evaluation.executor = executor;
  evaluation.disagreeing.clear();
  std::string oracle_lines;
  if (!compiler.holds()) {
    evaluation.disagreeing.push_back(Oracle::compiler);
    std::string line = "compiler oracle (simulator exact vs reference): error " + number(compiler.error) + " > bound " +
                       number(compiler.bound) + ", " + located_values(compiler, "reference", "simulator");
    if (expectation.divergence) {
      line += " (not a failure: the divergence is declared)";
    }
    oracle_lines += line + "\n";
  }
  if (!executor.holds()) {
    evaluation.disagreeing.push_back(Oracle::executor);
    oracle_lines += "executor oracle (GL vs simulator emulating the format): " + number(executor.error) +
                    " format units > bound " + number(executor.bound) + ", " +
                    located_values(executor, "simulator", "GL") + "\n";
  }
  if (!evaluation.precision_holds) evaluation.disagreeing.push_back(Oracle::precision);
  std::string precision_lines = evaluation.precision_holds ? "" : evaluation.explanation;
  if (!precision_lines.empty()) {
    // Each violated bound of (c) names its oracle, as (a) and (b) do.
    std::string named;
    std::size_t start = 0;
    while (start < precision_lines.size()) {
      std::size_t end = precision_lines.find('\n', start);
      named += "precision oracle (GL vs reference): " + precision_lines.substr(start, end - start) + "\n";
      start = end == std::string::npos ? precision_lines.size() : end + 1;
    }
    precision_lines = named;
  }
  bool compiler_fails = !compiler.holds() && !expectation.divergence;
  bool failed = compiler_fails || !executor.holds() || !evaluation.precision_holds;
  // A declared divergence's (a) excess is said in the message of a passing case too, so it stays visible.
  evaluation.explanation = oracle_lines + precision_lines;
  if (failed) {
    evaluation.status = CaseStatus::fail;
  } else {
    evaluation.status = expectation.divergence ? CaseStatus::expected_divergence : CaseStatus::pass;
  }
}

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

  evaluation.precision_holds = explanation.empty();
  if (!explanation.empty()) {
    evaluation.status = CaseStatus::fail;
  } else {
    evaluation.status = expectation.divergence ? CaseStatus::expected_divergence : CaseStatus::pass;
  }
  return evaluation;
}

}  // namespace mpshade::conformance
