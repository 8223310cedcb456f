// corpus/extremes/: numerical stability at the edges of the formats — values near 0 and subnormal,
// near and above binary16's 65504, exp/log/pow/sqrt with huge, tiny and invalid arguments (folded at
// compile time: gl12 has no varying math yet), division by tiny numbers, catastrophic cancellation,
// long accumulation chains, lookup-table edges, and small differences of large values.
//
// Each family argues its own bounds from the formats' measured store rules (docs/ARCHITECTURE.md,
// "Precision semantics": rgba8 clamps and rounds to the nearest k/255, NaN → 0, +inf → 1; binary16
// rounds toward zero, saturates finite values at 65504, keeps ±inf, NaN and subnormals; binary32 keeps
// everything, but GLSL may flush subnormal arithmetic to zero, GLSL 4.50 §4.7.1) and says, per
// precision, what must hold: a bound, `non-finite: match` where the reference is NaN or ±Inf, `forbid`
// where the format must saturate instead, and a divergence naming what the format loses.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

namespace {

using testfile::Metric;
using testfile::NonFiniteRule;
using Expectations = std::array<std::optional<testfile::Expectation>, 3>;

constexpr double binary16_max = 65504;
constexpr double binary32_min_normal = 0x1p-126;

// One binary16 step at |x| (subnormal spacing 2⁻²⁴ below 2⁻¹⁴).
double ulp16(double x) {
  x = std::fabs(x);
  if (x < 0x1p-14) return 0x1p-24;
  return std::ldexp(1.0, std::ilogb(std::fmin(x, binary16_max)) - 10);
}
// One binary32 step at |x|.
double ulp32(double x) {
  x = std::fabs(x);
  if (x < binary32_min_normal) return 0x1p-149;
  return std::ldexp(1.0, std::ilogb(x) - 23);
}

testfile::Expectation& at(Expectations& expectations, Precision precision) {
  auto& slot = expectations[static_cast<size_t>(precision)];
  if (!slot) slot = testfile::Expectation{};
  return *slot;
}

// Expectations for a result that is the constant v at every pixel after one store (FB = v); `isl_clamped`
// when isl's clamp to [0,1] applies to it (v is then already clamped, or NaN).
Expectations constant_expectations(double v, bool isl_clamped = false) {
  Expectations e;
  if (std::isnan(v) && isl_clamped) {
    // The reference keeps NaN through isl's clamp so that it stays visible (refrender/README.md); gl12
    // clamps the fragment colour with GL_CLAMP_FRAGMENT_COLOR, which gives 0 for NaN on llvmpipe (measured).
    // Numerically: A (0.5) is stored exactly or to its level, and at rgba8 the NaN channels are the emulated
    // store of NaN, 0 (stored-max-abs skips a NaN in store(ref), so at fp16 and fp32 it bounds A alone).
    const double stored_bound[] = {rgba8_read_back, ulp16(0.5), ulp32(0.5)};
    for (Precision precision : all_precisions) {
      at(e, precision) = expectation(
          {bound(Metric::stored_max_abs, stored_bound[static_cast<size_t>(precision)])}, NonFiniteRule::forbid,
          precision == Precision::rgba8 ? "NaN written to rgba8 becomes 0"
                                        : "isl's fragment-colour clamp turns NaN into 0 on llvmpipe; the reference "
                                          "keeps NaN visible");
    }
    return e;
  }
  if (std::isnan(v) || std::isinf(v)) {
    // The reference is non-finite: the float formats keep NaN and ±inf (measured), rgba8 cannot.
    for (Precision precision : {Precision::fp16, Precision::fp32}) {
      at(e, precision) = expectation({bound(Metric::max_abs, 1e-30)}, NonFiniteRule::match);
    }
    // rgba8 stores NaN as 0, +inf as 1 and -inf as 0 (measured, the format emulation's rule): against that
    // store of the reference only the read-back remains.
    at(e, Precision::rgba8) =
        expectation({bound(Metric::stored_max_abs, rgba8_read_back)}, NonFiniteRule::forbid,
                    std::isnan(v) ? "NaN written to rgba8 becomes 0" : "rgba8 stores +inf as 1 and -inf as 0");
    return e;
  }
  double magnitude = std::fabs(v);
  // fp32: one rounding of the constant to binary32, or (subnormal) a flush to zero GLSL allows.
  at(e, Precision::fp32) =
      magnitude < binary32_min_normal && magnitude > 0
          ? expectation({bound(Metric::max_abs, magnitude + 0x1p-149)}, NonFiniteRule::forbid)
          : expectation({bound(Metric::stored_max_abs, std::fmax(ulp32(v), 1e-45))}, NonFiniteRule::forbid);
  // fp16: the binary32 rounding can cross one binary16 step before the store rounds toward zero.
  if (magnitude > binary16_max) {
    // Saturating at 65504 is the format's rounding toward zero when v lies within one binary16 step (2⁻¹⁰·|v|,
    // what one store may lose) of 65504 (65505, 65519, 65520, 2^16): then the store loses no more than any other
    // and the bound is plain; beyond that the loss exceeds a store, a divergence.
    const bool within_one_store = magnitude - binary16_max < std::ldexp(magnitude, -10);
    at(e, Precision::fp16) =
        within_one_store ? expectation({bound(Metric::stored_max_abs, ulp16(binary16_max))}, NonFiniteRule::forbid)
                         : expectation({bound(Metric::stored_max_abs, ulp16(binary16_max))}, NonFiniteRule::forbid,
                                       "binary16 saturates finite values above 65504 at 65504 (round toward zero)");
  } else {
    at(e, Precision::fp16) = expectation({bound(Metric::stored_max_abs, ulp16(v))}, NonFiniteRule::forbid);
  }
  // rgba8: the store's half level and the read-back; outside [0,1] the clamp is the divergence.
  if (v < 0 || v > 1) {
    at(e, Precision::rgba8) =
        expectation({bound(Metric::stored_max_abs, rgba8_read_back)}, NonFiniteRule::forbid, "rgba8 clamps to [0,1]");
  } else {
    at(e, Precision::rgba8) = expectation({bound(Metric::max_abs, rgba8_unit + rgba8_read_back)});
  }
  return e;
}

Case case_with(std::string slug, std::string purpose, const std::string& source, bool isl_plus, Expectations e,
               std::string size = "8x8", std::optional<std::string> constant = std::nullopt) {
  Case test;
  test.file.constant = std::move(constant);
  test.slug = std::move(slug);
  test.file.purpose = std::move(purpose);
  test.file.dialect = isl_plus ? "isl+" : "isl";
  test.file.size = std::move(size);
  test.file.surfaces.push_back(testfile::ShaderSection{source, 0, std::nullopt});
  test.file.expectations = std::move(e);
  return test;
}

// The constant tests write their value to R, G and B and then 0.5 to A: an image that an executor drawing nothing
// leaves, (0,0,0,0), or an opaque black one, fails A even where the format's correct answer for the value is 0
// (a binary16 store of 1e-20, NaN through isl's clamp, NaN at rgba8). 0.5 is exact in binary16 and binary32
// and one rgba8 store (128/255, half a level away) inside every rgba8 bound below.
void constant_alpha(TrackedShader& shader) { shader.assign(leaf(Expression(0.5), 0.5, 0.5), "a"); }
const char* const constant_reason =
    "one folded constant at every pixel: how each format stores that value is what the test checks";

Case with_constant(Case test, std::optional<std::string> reason) {
  test.file.constant = std::move(reason);
  return test;
}

std::string spelled(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// FB = c for constants near 0, subnormal in either format, near 1, at and above 65504.
void constants(Category& category) {
  const std::vector<double> values = {1e-3,        6.1035e-5, 1e-5,  1e-6,       5.96e-8,     3e-8,        1e-20,
                                      1e-38,       1e-40,     1e-45, 0.99609375, 1 - 0x1p-11, 1 - 0x1p-24, 1 + 0x1p-10,
                                      1 + 0x1p-20, 2048,      2049,  4097,       60000,       65504,       65505,
                                      65519,       65520,     70000, 1e5,        1e10,        1e30,        3e38};
  for (double v : values) {
    for (bool isl_plus : {false, true}) {
      if (!isl_plus && v > 1) continue;  // isl clamps them all to 1: one such test below is enough
      TrackedShader shader("constant", isl_plus);
      shader.assign(leaf(Expression(v)));
      constant_alpha(shader);
      category.add(case_with("constant_" + number_slug(v) + (isl_plus ? "_islp" : "_isl"),
                             "FB = " + spelled(v) + ": kept, rounded or saturated by each format's store",
                             shader.source(), isl_plus, constant_expectations(v), "8x8", constant_reason));
    }
  }
  TrackedShader clamped("clamped", false);
  clamped.assign(leaf(Expression(1e30)));
  constant_alpha(clamped);
  category.add(case_with("constant_1e30_isl_clamps", "isl FB = 1e30: the conversion clamps it to 1 at every precision",
                         clamped.source(), false, constant_expectations(1), "8x8", constant_reason));
}

// Folded math with huge, tiny and invalid arguments: the value is the fp64 function of the spec.
void folded_math(Category& category) {
  struct Call {
    const char* name;
    std::vector<double> arguments;
  };
  const std::vector<Call> calls = {
      {"exp", {-1000}},        {"exp", {-100}},       {"exp", {-87}},       {"exp", {-10}},     {"exp", {10}},
      {"exp", {11}},           {"exp", {88}},         {"exp", {1000}},      {"log", {0}},       {"log", {1e-300}},
      {"log", {1e-45}},        {"log", {1e-10}},      {"log", {1e10}},      {"log", {1e300}},   {"log", {-1}},
      {"pow", {0, 0}},         {"pow", {10, 38}},     {"pow", {10, -38}},   {"pow", {2, -149}}, {"pow", {2, -150}},
      {"pow", {-8, 0.333333}}, {"pow", {1e10, 1e10}}, {"pow", {0.5, 1000}}, {"pow", {2, 15}},   {"pow", {2, 16}},
      {"pow", {2, 127}},       {"pow", {0, -1}},      {"sqrt", {-1}},       {"sqrt", {1e-40}},  {"sqrt", {1e-300}},
      {"sqrt", {1e9}},         {"sqrt", {1e300}},     {"tan", {1.5707963}}, {"acos", {2}},      {"mod", {1, 0}},
      {"atan", {0, 0}},
  };
  for (const Call& call : calls) {
    std::string name = call.name;
    double v = spec_math(name, call.arguments);
    // A finite value beyond binary32 would become +inf on the way to GL: not a precision question.
    if (std::isfinite(v) && std::fabs(v) > 3.4e38) continue;
    for (bool isl_plus : {false, true}) {
      TrackedShader shader("folded", isl_plus);
      std::vector<Expression> arguments(call.arguments.begin(), call.arguments.end());
      Expression u =
          shader.builder().declare(DataClass::uniform, BaseType::float_, "u", embedded::call(call.name, arguments));
      shader.assign(leaf(u));
      constant_alpha(shader);
      // isl converts with a clamp to [0,1]; NaN passes every clamp (refrender/README.md).
      double shown = isl_plus || std::isnan(v) ? v : std::fmin(std::fmax(v, 0.0), 1.0);
      std::string argument_text;
      for (double argument : call.arguments) argument_text += (argument_text.empty() ? "" : ", ") + spelled(argument);
      std::string slug = name;
      for (double argument : call.arguments) slug += "_" + number_slug(argument);
      category.add(case_with("math_" + slug + (isl_plus ? "_islp" : "_isl"),
                             joined({name, "(", argument_text, ") = ", spelled(v), " folded, stored at each precision",
                                     isl_plus ? "" : " after isl's clamp"}),
                             shader.source(), isl_plus, constant_expectations(shown, !isl_plus), "8x8",
                             constant_reason));
    }
  }
}

// FB = ramp; FB /= d: values s/d up to 1/d; d = 0 gives +inf (s > 0 at every pixel centre).
void division_by_tiny(Category& category) {
  for (double d : {1e-2, 1e-4, 1e-6, 1e-10, 1e-20, 1e-30, 0.0}) {
    for (bool from_ramp : {true, false}) {
      TrackedShader shader("divide", true);
      shader.assign(from_ramp ? drawn(embedded::texture("ramp")) : leaf(Expression(0.5)));
      shader.combine(AssignOp::divide, leaf(Expression(d)));
      Expectations e;
      double largest = 1 / d;  // s ≤ 1
      if (d == 0) {
        for (Precision precision : {Precision::fp16, Precision::fp32}) {
          at(e, precision) = expectation({bound(Metric::max_abs, 1e-30)}, NonFiniteRule::match);
        }
        at(e, Precision::rgba8) = expectation({}, NonFiniteRule::forbid, "rgba8 stores +inf as 1");
      } else {
        // fp32: the reciprocal and the product each round once: 2 · 2⁻²⁴ relative.
        at(e, Precision::fp32) = expectation({bound(Metric::max_abs, largest * 0x1p-22)}, NonFiniteRule::forbid);
        // fp16: the stored ramp and the stored quotient each lose < 2⁻¹⁰ relative; above 65504 the
        // quotient saturates, which store(ref) does too.
        double relative = largest * 0x1p-9;
        if (largest > binary16_max) {
          at(e, Precision::fp16) = expectation(
              {bound(Metric::stored_max_abs, std::fmin(relative, binary16_max * 0x1p-9))}, NonFiniteRule::forbid,
              "binary16 saturates quotients above 65504 at 65504 (round toward zero)");
        } else {
          at(e, Precision::fp16) = expectation({bound(Metric::max_abs, relative)}, NonFiniteRule::forbid);
        }
        at(e, Precision::rgba8) = expectation({}, NonFiniteRule::forbid, "rgba8 clamps quotients above 1 to 1");
      }
      category.add(with_constant(
          case_with("divide_" + std::string(from_ramp ? "ramp" : "half") + "_by_" + number_slug(d),
                    std::string(from_ramp ? "FB = ramp" : "FB = 0.5") + "; FB /= " + spelled(d) +
                        ": division by a tiny uniform value (× its reciprocal)",
                    shader.source(), true, e, "16x16"),
          from_ramp && d != 0
              ? std::optional<std::string>()
              : std::optional<std::string>(
                    from_ramp ? "s / 0 is +inf at every pixel (s > 0 at every pixel centre, A too): how each format "
                                "stores +inf is the test"
                              : "0.5 divided by one folded divisor at every pixel: the store of the quotient is the "
                                "test")));
    }
  }
}

// What a float format keeps of s in ((k·s + a) − a) / k, with `step` the format's step at a + k and `error` the
// argued bound. A step of 1 or more is larger than s's whole range at 16×16 (1/32 to 31/32, range 15/16), so
// the bound could not fail a wrong image of that range (the lint's bound-above-signal): then a + k·s rounds to a
// itself (a is a multiple of the step: 1e4 of 8, 6e4 of 32, 1e8 of 8) and nothing of s survives, which no bound
// against the reference can tell from a wrong image; oracle (b), the GL image against the simulator emulating
// the format (which rounds a + s to a as well and keeps A = 0.5), is then the numeric check.
testfile::Expectation cancellation_expectation(const std::string& format, double sum, double step, double error) {
  if (error >= 15.0 / 16)
    return expectation({}, NonFiniteRule::forbid,
                       format + "'s step at " + spelled(sum) + " is " + spelled(step) +
                           ", more than s's whole range: a + s − a keeps nothing of s; oracle (b), the simulator "
                           "emulating the format, is the check");
  // Below that the loss is in the intermediate a + k·s only: the final s is a value every format stores within
  // one store, so the argued bound is a plain bound, not a divergence (the lint's divergence-does-not-diverge).
  return expectation({bound(Metric::max_abs, error)}, NonFiniteRule::forbid);
}

// FB = ramp; FB *= k; FB += a; FB −= a; FB /= k: the result is s, what survives of it is the format's
// resolution at a + k.
void cancellation(Category& category) {
  for (double a : {10.0, 100.0, 1000.0, 1e4, 6e4, 1e6, 1e8}) {
    for (double k : {1.0, 100.0}) {
      TrackedShader shader("cancel", true);
      shader.assign(drawn(embedded::texture("ramp")));
      if (k != 1) shader.combine(AssignOp::multiply, leaf(Expression(k)));
      shader.combine(AssignOp::add, leaf(Expression(a)));
      shader.combine(AssignOp::subtract, leaf(Expression(a)));
      if (k != 1) shader.combine(AssignOp::divide, leaf(Expression(k)));
      Expectations e;
      // a + k·s rounds once (≤ 1 ulp at a + k), a − a is exact (Sterbenz), ÷ k divides the error.
      double fp32 = ulp32(a + k) / k + 0x1p-22;
      at(e, Precision::fp32) = cancellation_expectation("binary32", a + k, ulp32(a + k), fp32);
      if (a + k > binary16_max) {
        at(e, Precision::fp16) =
            expectation({}, NonFiniteRule::forbid, "a + s saturates at 65504 in binary16: a + s − a loses s entirely");
      } else {
        at(e, Precision::fp16) = cancellation_expectation("binary16", a + k, ulp16(a + k), ulp16(a + k) / k + 0x1p-9);
      }
      // Whether rgba8 clamps the constant a to 1 or not, a + s stores 1 and 1 − a stores 0: the whole signal is
      // lost, so no bound against the reference can fail on a wrong image; oracle (b) (the simulator emulating
      // rgba8 also gives 0, with A = 0.5 below) is the check.
      at(e, Precision::rgba8) = expectation({}, NonFiniteRule::forbid, "rgba8 clamps a + s to 1, so a + s − a is 0");
      constant_alpha(shader);
      category.add(case_with("cancel_" + number_slug(a) + "_scaled_" + number_slug(k),
                             "catastrophic cancellation: ((s·" + spelled(k) + " + " + spelled(a) + ") − " + spelled(a) +
                                 ") / " + spelled(k) + " on the ramp, A = 0.5",
                             shader.source(), true, e, "16x16"));
    }
  }
}

// FB = start; repeat (n) FB += a: the final value start + n·a, reached through n stores.
void accumulation(Category& category) {
  struct Chain {
    int count;
    double addend;
    double start;
  };
  const std::vector<Chain> chains = {{1000, 1e-4, 0},     {1000, 1e-4, 1},     {1000, 1e-3, 0}, {1000, 0x1p-10, 0},
                                     {500, 1.0 / 256, 0}, {100, 0.01, 0},      {1000, 1e-6, 0}, {1000, 1e-6, 0.5},
                                     {1000, 0.25, 0},     {300, 1.0 / 255, 0}, {1000, 100, 0},  {1000, 0x1p-24, 0}};
  for (const Chain& chain : chains) {
    double final_value = chain.start + chain.count * chain.addend;
    bool isl_plus = final_value > 1 || chain.start > 1;
    TrackedShader shader("accumulate", isl_plus);
    shader.assign(leaf(Expression(chain.start)));
    shader.repeat(chain.count, [&] { shader.combine(AssignOp::add, leaf(Expression(chain.addend))); });
    double n = chain.count;
    Expectations e;
    // Each addition rounds once (≤ 1 ulp of the running sum ≤ 1 ulp of the final value); the addend
    // itself rounds to binary32 once (n times its error in the sum).
    double fp32 = n * (ulp32(final_value) + ulp32(chain.addend));
    at(e, Precision::fp32) = expectation({bound(Metric::max_abs, std::fmax(fp32, 1e-7))}, NonFiniteRule::forbid);
    // binary16 rounds toward zero: each addition loses less than min(addend, one step of the sum).
    if (final_value > binary16_max) {
      // Below 65504 one step of binary16 is at most 32 and rounding toward zero loses less than a step, so each
      // addition raises the running sum by more than addend − 32; when n such gains reach 65504 the sum gets
      // there and stays (a finite overflow saturates at 65504, measured): the result is 65504 exactly, which is
      // store(reference) too. Any other binary16 value is a step (32) or more away: half a step bounds it.
      const double top_step = ulp16(binary16_max);
      at(e, Precision::fp16) =
          chain.addend > top_step && n * (chain.addend - top_step) >= binary16_max
              ? expectation({bound(Metric::stored_max_abs, top_step / 2)}, NonFiniteRule::forbid,
                            "the sum saturates at 65504")
              : expectation({}, NonFiniteRule::forbid,
                            "the sum saturates at 65504: oracle (b), the simulator emulating binary16, is the check");
    } else {
      double fp16 = n * std::fmin(chain.addend, ulp16(final_value)) + n * ulp32(chain.addend) + ulp16(chain.start);
      // binary16 rounds each addition toward zero; where the addend is below one step of the sum the sum drifts
      // below the reference by up to `fp16`. That is a loss of the intermediate sums (the final value itself is
      // stored within one step), so the argued drift is a plain bound, not a divergence.
      at(e, Precision::fp16) = expectation({bound(Metric::max_abs, std::fmax(fp16, 1e-7))}, NonFiniteRule::forbid);
    }
    // rgba8: each addition's result rounds to the nearest level, at most half a level (an addend below
    // half a level is lost entirely, which is within that).
    if (final_value > 1) {
      at(e, Precision::rgba8) = expectation({}, NonFiniteRule::forbid, "rgba8 clamps the sum to 1");
    } else {
      double rgba8 = n * rgba8_unit + rgba8_read_back;
      // A divergence only where the addend is below half a level: then every addition is lost.
      // A budget of a whole level range or more argues nothing (the lint calls it a bound above the signal):
      // the divergence is then checked by oracle (b) alone, the GL image against the simulator emulating rgba8.
      std::vector<testfile::Bound> rgba8_bounds;
      if (rgba8 < 1) rgba8_bounds.push_back(bound(Metric::max_abs, rgba8));
      at(e, Precision::rgba8) =
          chain.addend < rgba8_unit
              ? expectation(rgba8_bounds, NonFiniteRule::forbid,
                            "rgba8 rounds each of the " + std::to_string(chain.count) +
                                " sums to the nearest k/255: an addend below half a level is lost")
              : expectation({bound(Metric::max_abs, rgba8)}, NonFiniteRule::forbid);
    }
    constant_alpha(shader);  // a sum rgba8 loses entirely is 0 there: A keeps the image from the background
    category.add(with_constant(
        case_with("accumulate_" + std::to_string(chain.count) + "x_" + number_slug(chain.addend) + "_from_" +
                      number_slug(chain.start),
                  "repeat (" + std::to_string(chain.count) + ") FB += " + spelled(chain.addend) + " from " +
                      spelled(chain.start) + ": rounding accumulated over a long chain of stores, A = 0.5",
                  shader.source(), isl_plus, e, "4x4"),
        std::optional<std::string>(
            "one constant added n times at every pixel: what each format loses over the chain is the test")));
  }
}

// FB = c (possibly outside [0,1]); FB = lookup(FB, table): the index is clamped to [0,1] first, as an
// rgba8 store clamps, so even rgba8 does not diverge here.
void lookup_edges(Category& category) {
  for (double c : {-1.0, -1e-6, 0.0, 1e-6, 0.5, 1 - 1e-6, 1.0, 1 + 1e-6, 2.0, 1e6}) {
    for (int size : {2, 256}) {
      TrackedShader shader("lookup_edge", true);
      std::vector<Expression> entries;
      entries.reserve(static_cast<size_t>(size));
      for (int i = 0; i < size; ++i) entries.emplace_back(0.25 + 0.5 * i / (size - 1));
      Expression table = shader.declare_table(BaseType::float_, "lut", entries);
      shader.assign(leaf(Expression(c)));
      shader.lookup(table, 0.5, 1);
      const double slope = 0.5;
      Expectations e;
      at(e, Precision::fp32) = expectation({bound(Metric::max_abs, fp32_isl_bound)}, NonFiniteRule::forbid);
      // The stored index loses < 2⁻¹⁰ of itself (≤ 1 after the clamp), the entries one store each.
      at(e, Precision::fp16) =
          expectation({bound(Metric::max_abs, (slope + 1) * fp16_relative + fp32_isl_bound)}, NonFiniteRule::forbid);
      at(e, Precision::rgba8) = expectation(
          {bound(Metric::max_abs, (slope + 1) * rgba8_unit + rgba8_read_back + fp32_isl_bound)}, NonFiniteRule::forbid);
      category.add(
          with_constant(case_with("lookup_" + std::to_string(size) + "_at_" + number_slug(c),
                                  "lookup(FB, " + std::to_string(size) + "-entry table) at FB = " + spelled(c) +
                                      ": the index is clamped to [0,1], the table's ends hold beyond them",
                                  shader.source(), true, e, "4x4"),
                        std::optional<std::string>(
                            "one table entry read at one constant index at every pixel: the table edge is the test")));
    }
  }
}

// Powers of two multiplied down into the subnormal ranges and (isl+) back up.
void subnormal_chains(Category& category) {
  struct Chain {
    std::vector<int> exponents;  // FB = 2^e0, then FB *= 2^ei
    bool isl_plus;
  };
  const std::vector<Chain> chains = {{{-10, -10}, false},
                                     {{-10, -10, -4}, false},
                                     {{-10, -10, -10}, false},
                                     {{-20, -20, -20, -20, -20, -30}, false},
                                     {{-20, -20, -20, -20, -20, -45}, false},
                                     {{-20, -10, 20}, true},
                                     {{-30, 20}, true},
                                     {{-100, -40, 100}, true},
                                     {{-14, 10}, true},
                                     {{-25, 25}, true}};
  for (const Chain& chain : chains) {
    TrackedShader shader("subnormal", chain.isl_plus);
    shader.assign(leaf(Expression(std::ldexp(1.0, chain.exponents[0]))));
    int exponent = chain.exponents[0], lowest = exponent;
    std::string slug = "pow2";
    for (size_t i = 1; i < chain.exponents.size(); ++i) {
      shader.combine(AssignOp::multiply, leaf(Expression(std::ldexp(1.0, chain.exponents[i]))));
      exponent += chain.exponents[i];
      lowest = std::min(lowest, exponent);
    }
    for (int e : chain.exponents) slug += "_" + std::string(e < 0 ? "m" : "") + std::to_string(std::abs(e));
    double v = std::ldexp(1.0, exponent);
    Expectations e;
    // fp32: powers of two are exact; a subnormal on the way may be flushed (GLSL allows it), which
    // loses the whole value.
    at(e, Precision::fp32) = lowest < -126
                                 ? expectation({bound(Metric::max_abs, v)}, NonFiniteRule::forbid)
                                 : expectation({bound(Metric::max_abs, v * 0x1p-22 + 1e-45)}, NonFiniteRule::forbid);
    if (lowest < -24 && exponent > -24) {
      // The product is 0 where the reference is v: an error of exactly v. Where v is the image's largest value
      // (A is 0.5) that bound equals the signal and cannot fail a wrong image; oracle (b), the simulator
      // emulating binary16 (which stores the intermediate as 0 too, and A = 0.5), is then the check.
      const std::string reason = "binary16 stores the intermediate 2^" + std::to_string(lowest) +
                                 " as 0 (below its smallest subnormal 2^-24): the product cannot recover it";
      at(e, Precision::fp16) =
          v >= 0.5 ? expectation({}, NonFiniteRule::forbid,
                                 reason + "; oracle (b), the simulator emulating binary16, is the check")
                   // Below that, max-abs v bounds the loss (of an intermediate: the final v is a value binary16
                   // stores within one step) as a plain bound, not a divergence.
                   : expectation({bound(Metric::max_abs, v)}, NonFiniteRule::forbid);
    } else {
      at(e, Precision::fp16) = expectation({bound(Metric::stored_max_abs, 0x1p-24)}, NonFiniteRule::forbid);
    }
    // rgba8 stores an intermediate below half a level as 0, and a product of 0 stays 0: where the result
    // is a level or more, that loss is certain.
    const bool lost_at_rgba8 = std::ldexp(1.0, lowest) < rgba8_unit && v >= 2 * rgba8_unit;
    if (v > 1) {
      at(e, Precision::rgba8) = expectation({}, NonFiniteRule::forbid,
                                            "rgba8 clamps to [0,1] and rounds 2^" + std::to_string(lowest) + " to 0");
    } else if (lost_at_rgba8) {
      at(e, Precision::rgba8) = expectation(
          {bound(Metric::max_abs, v + rgba8_unit + rgba8_read_back)}, NonFiniteRule::forbid,
          "rgba8 rounds the intermediate 2^" + std::to_string(lowest) + " to 0: the product cannot recover it");
    } else if (const int largest = *std::max_element(chain.exponents.begin() + 1, chain.exponents.end());
               largest > 0 && v >= 0x1p-20 && v < rgba8_unit / 2) {
      // A factor above 1 is a blend whose source colour rgba8 clamps to 1: the pass program multiplies by 1
      // there, which oracle (a) sees wherever the lost factor changes the value beyond binary64 noise. The
      // stored image cannot show it when the exact result is below half a step too.
      at(e, Precision::rgba8) = expectation(
          {bound(Metric::max_abs, v + rgba8_unit + rgba8_read_back)}, NonFiniteRule::forbid,
          "the compiler multiplies by the constant " +
              std::to_string(static_cast<long long>(std::ldexp(1.0, largest))) + " (2^" + std::to_string(largest) +
              ") with a blend whose source colour rgba8 clamps to 1 (GL 4.5 section 17.3.6.1), so the pass program "
              "computes FB *= 1 there and the exact simulator differs from the reference (a compiler limitation, "
              "conformance/runner/README.md); the stored image cannot differ, since rgba8 already stores the small "
              "intermediate as 0 and 2^" +
              std::to_string(exponent) + " rounds to 0 too (below half a step, 1/510)");
    } else {
      at(e, Precision::rgba8) =
          expectation({bound(Metric::max_abs, v + rgba8_unit + rgba8_read_back)}, NonFiniteRule::forbid);
    }
    constant_alpha(shader);  // rgba8's right answer for a tiny value is 0: A keeps the image from the background
    category.add(
        with_constant(case_with(slug,
                                "powers of two multiplied down to 2^" + std::to_string(lowest) + " and to 2^" +
                                    std::to_string(exponent) + ": subnormals in binary16 and binary32, A = 0.5",
                                shader.source(), chain.isl_plus, e, "4x4"),
                      std::optional<std::string>("a product of folded powers of two at every pixel: how each "
                                                 "format keeps the intermediate values is the test")));
  }
}

}  // namespace

void generate_extremes(Category& category) {
  constants(category);
  folded_math(category);
  division_by_tiny(category);
  cancellation(category);
  accumulation(category);
  lookup_edges(category);
  subnormal_chains(category);
}

}  // namespace mpshade::corpus
