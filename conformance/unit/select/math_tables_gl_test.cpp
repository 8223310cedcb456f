// The error of isl+ math through lookup tables, measured on GL (llvmpipe) against the fp64 built-ins, and
// held to the analytic bound documented in core/select/README.md ("isl+ math").
//
// Method: a 1024 × 1 quad; the input x = texture("ramp") · (hi − lo) + lo spans the row's domain (at rgba8
// the domain clipped to [0, 1], all the format holds). Two programs run on GL: the input alone, and f(input)
// compiled through its table. The oracle is lang::evaluate_builtin (fp64) at the input GL computed — the same
// passes, so the same values — which isolates the table lowering's error from the input's. At rgba8 the
// oracle is clamped to [0, 1] (what the format implies). Measured: max |GL − oracle| over pixels and channels.
//
// Bound = interpolation + filtering + format:
//   interpolation  max over x of |f(x) − the table's linear interpolation|, in fp64 at 64 points per cell
//                  (≈ h²/8 · max|f''| where f is smooth; the first cell's term where f' is unbounded, sqrt at 0)
//   filtering      Δ/256, Δ the largest step between neighbouring entries: llvmpipe's bilinear weights have
//                  8 fractional bits
//   format         rgba8: 1/255 (entries and the result round to 1/510 each), plus 1/510 of the index times
//                  the table's slope in index space when a ScaleBias pass stores the index; fp16 (rounded toward
//                  zero, 2⁻¹⁰ relative): 2⁻¹⁰·max|f| for entries and result each, 2⁻¹¹ of the index times the
//                  slope; fp32 likewise with 2⁻²³ and 2⁻²⁴. Division: the Newton step's three extra stores
//                  (fp16, fp32), or at rgba8 the rescale by 1/lo that multiplies the product's rounding; at
//                  fp16 and fp32 the Newton step turns the table's relative error e into e², so interpolation
//                  and filtering together become max|lo/x|·e².
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/compile_source.h"
#include "core/gl/pass_executor.h"
#include "core/lang/builtins.h"
#include "core/pass/pass_text.h"
#include "core/scene/texture.h"

namespace mpshade::select {
namespace {

constexpr int width = 1024;

// One lowering to measure: name(arguments) with the varying argument where `arguments` has nullopt, over
// [low, high]. name "lo/x" is the varying division low / x (at most 1, so that rgba8 holds it too).
struct Row {
  std::string name;
  std::vector<std::optional<double>> arguments;
  double low, high;
};

const std::vector<Row>& rows() {
  static const std::vector<Row> all = {
      {"sqrt", {std::nullopt}, 0, 1},         {"pow", {std::nullopt, 2.2}, 0, 1},
      {"pow", {std::nullopt, 1 / 2.2}, 0, 1}, {"exp", {std::nullopt}, -1, 1},
      {"log", {std::nullopt}, 0.05, 1},       {"sin", {std::nullopt}, 0, 2 * M_PI},
      {"cos", {std::nullopt}, 0, 2 * M_PI},   {"tan", {std::nullopt}, -1, 1},
      {"asin", {std::nullopt}, -1, 1},        {"acos", {std::nullopt}, -1, 1},
      {"atan", {std::nullopt}, -4, 4},        {"smoothstep", {0.2, 0.8, std::nullopt}, 0, 1},
      {"lo/x", {std::nullopt}, 0.5, 1},       {"lo/x", {std::nullopt}, 0.1, 1},
  };
  return all;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

std::string row_text(const Row& row) {
  if (row.name == "lo/x") return "lo/x";
  std::string text = row.name + "(";
  for (std::size_t i = 0; i < row.arguments.size(); ++i) {
    char fixed[32];
    if (row.arguments[i]) std::snprintf(fixed, sizeof fixed, "%.4g", *row.arguments[i]);
    text += (i ? ", " : "") + (row.arguments[i] ? std::string(fixed) : std::string("x"));
  }
  return text + ")";
}

// The fp64 oracle: the built-in's colour signature through evaluate_builtin, or IEEE division.
double oracle(const Row& row, double x) {
  if (row.name == "lo/x") return row.low / x;
  const lang::BuiltinSignature* colour_signature = nullptr;
  for (const lang::BuiltinSignature* s : lang::builtin_overloads(row.name, lang::Dialect::isl_plus))
    if (s->dialect == lang::Dialect::isl_plus && s->result_base == lang::BaseType::color &&
        s->parameters.size() == row.arguments.size())
      colour_signature = s;
  EXPECT_NE(colour_signature, nullptr) << row.name;
  std::vector<lang::Value> values;
  for (const auto& argument : row.arguments) {
    double v = argument ? *argument : x;
    values.push_back(lang::Value::of_color(v, v, v, v));
  }
  return lang::evaluate_builtin(*colour_signature, values)->numbers[0];
}

struct Bound {
  double interpolation = 0, filtering = 0, format = 0;
  double total() const { return interpolation + filtering + format; }
};

Bound analytic_bound(const Row& row, double low, double high, int size, Precision precision) {
  std::vector<double> entries;
  entries.reserve(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i) entries.push_back(oracle(row, low + (high - low) * i / (size - 1)));
  Bound bound;
  double step = 0, largest = 0;
  for (int i = 0; i + 1 < size; ++i) {
    step = std::max(step, std::fabs(entries[static_cast<std::size_t>(i) + 1] - entries[static_cast<std::size_t>(i)]));
    largest = std::max(largest, std::fabs(entries[static_cast<std::size_t>(i)]));
    for (int k = 1; k < 64; ++k) {
      double t = k / 64.0;
      double x = low + (high - low) * (i + t) / (size - 1);
      double lerp = entries[static_cast<std::size_t>(i)] * (1 - t) + entries[static_cast<std::size_t>(i) + 1] * t;
      bound.interpolation = std::max(bound.interpolation, std::fabs(oracle(row, x) - lerp));
    }
  }
  largest = std::max({largest, std::fabs(entries.back()), 1.0});
  bound.filtering = step / 256;
  const bool reduced = !(low == 0 && high == 1);  // a ScaleBias pass stores the index
  const double slope = step * (size - 1);         // |df/d(index)|, index in [0, 1]
  const bool division = row.name == "lo/x";
  if (division && precision != Precision::rgba8) {
    // The Newton step squares the table's relative error e ≤ (interpolation + filtering)·max|x|/lo (the
    // entries are lo/x): what remains is |lo/x|·e² ≤ max|lo/x|·e².
    double relative = (bound.interpolation + bound.filtering) * std::max(std::fabs(low), std::fabs(high)) / row.low;
    bound.interpolation = largest * relative * relative;
    bound.filtering = 0;
  }
  switch (precision) {
    case Precision::rgba8:
      bound.format = 1.0 / 255 + (reduced ? slope / 510 : 0) + (division ? 1.0 / (510 * low) : 0);
      break;
    case Precision::fp16:
      bound.format = (division ? 5 : 2) * std::ldexp(largest, -10) + (reduced ? std::ldexp(slope, -11) : 0);
      break;
    case Precision::fp32:
      bound.format = (division ? 5 : 2) * std::ldexp(largest, -23) + (reduced ? std::ldexp(slope, -24) : 0);
      break;
  }
  return bound;
}

std::vector<gl::Rgba> render(const std::string& source, Precision precision, int lut_size) {
  SelectionOptions options;
  options.precision = precision;
  options.lut_size = lut_size;
  testing::Compiled compiled = testing::compile_source(source, options, {}, "ramp.islp");
  const pass::PassProgram& program = testing::program_of(compiled);
  if (!compiled.selection) return {};
  scene::Scene scene;
  scene.width = width;
  scene.height = 1;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions execution;
  execution.precision = precision;
  pass::ObjectProgram object{0, &program, compiled.lowered->hidden_parameter_values()};
  return executor.run({object}, execution).pixels;
}

// rgba8 levels read back up to one binary32 ulp away from k/255 (docs/ARCHITECTURE.md): the stored value.
double stored(float value, Precision precision) {
  return precision == Precision::rgba8 ? std::round(value * 255.0) / 255.0 : value;
}

void measure(Precision precision) {
  testing::gl_context();
  for (const Row& row : rows()) {
    double low = row.low, high = row.high;
    if (precision == Precision::rgba8) low = std::max(low, 0.0), high = std::min(high, 1.0);
    std::string input = "(texture(\"ramp\") * " + number(high - low) + " + " + number(low) + ")";
    std::string call;
    if (row.name == "lo/x") {
      call = number(row.low) + " / " + input;
    } else {
      call = row.name + "(";
      for (std::size_t i = 0; i < row.arguments.size(); ++i)
        call += (i ? ", " : "") + (row.arguments[i] ? number(*row.arguments[i]) : input);
      call += ")";
    }
    std::vector<gl::Rgba> inputs = render("surface s() { FB = " + input + "; }", precision, 0);
    for (int size : {256, 1024}) {
      std::vector<gl::Rgba> outputs = render("surface s() { FB = " + call + "; }", precision, size);
      ASSERT_EQ(outputs.size(), inputs.size()) << row_text(row);
      ASSERT_EQ(outputs.size(), static_cast<std::size_t>(width));
      double worst = 0, worst_at = 0;
      for (std::size_t i = 0; i < outputs.size(); ++i) {
        const float in[3] = {inputs[i].r, inputs[i].g, inputs[i].b};
        const float out[3] = {outputs[i].r, outputs[i].g, outputs[i].b};
        for (int c = 0; c < 3; ++c) {
          double x = stored(in[c], precision);
          double expected = oracle(row, x);
          if (precision == Precision::rgba8) expected = std::clamp(expected, 0.0, 1.0);
          double error = std::fabs(stored(out[c], precision) - expected);
          if (error > worst) worst = error, worst_at = x;
        }
      }
      Bound bound = analytic_bound(row, low, high, size, precision);
      // One line per measurement: the table in core/select/README.md is these lines.
      std::printf("| %s | [%.4g, %.4g] | %s | %d | %.2e | %.2e (interp %.1e, filter %.1e, format %.1e) |\n",
                  row_text(row).c_str(), low, high, std::string(precision_name(precision)).c_str(), size, worst,
                  bound.total(), bound.interpolation, bound.filtering, bound.format);
      EXPECT_LE(worst, bound.total()) << row_text(row) << " on [" << low << ", " << high << "] at " << precision << ", "
                                      << size << " entries: worst at x = " << worst_at;
    }
  }
}

TEST(MathTablesOnGl, ErrorStaysWithinTheAnalyticBoundAtRgba8) { measure(Precision::rgba8); }
TEST(MathTablesOnGl, ErrorStaysWithinTheAnalyticBoundAtFp16) { measure(Precision::fp16); }
TEST(MathTablesOnGl, ErrorStaysWithinTheAnalyticBoundAtFp32) { measure(Precision::fp32); }

// abs, clamp and mix are blend arithmetic, not tables: exact up to the format's rounding of each pass.
TEST(MathTablesOnGl, AbsClampAndMixAreExactAtFp32) {
  testing::gl_context();
  std::vector<gl::Rgba> ramp = render("surface s() { FB = texture(\"ramp\"); }", Precision::fp32, 0);
  std::vector<gl::Rgba> absolute = render("surface s() { FB = abs(texture(\"ramp\") * 2 - 1); }", Precision::fp32, 0);
  std::vector<gl::Rgba> clamped =
      render("surface s() { FB = clamp(texture(\"ramp\"), .25, .75); }", Precision::fp32, 0);
  std::vector<gl::Rgba> mixed =
      render("surface s() { FB = mix(color(0, 0, 0, 1), color(2, 2, 2, 1), texture(\"ramp\")); }", Precision::fp32, 0);
  ASSERT_EQ(ramp.size(), static_cast<std::size_t>(width));
  for (std::size_t i = 0; i < ramp.size(); ++i) {
    double x = ramp[i].r;
    EXPECT_NEAR(absolute[i].r, std::fabs(2 * x - 1), 1e-6) << i;
    EXPECT_NEAR(clamped[i].r, std::clamp(x, 0.25, 0.75), 1e-7) << i;
    EXPECT_NEAR(mixed[i].r, 2 * x, 1e-6) << i;
  }
}

}  // namespace
}  // namespace mpshade::select
