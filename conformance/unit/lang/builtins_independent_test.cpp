// Every pure built-in of `lang::evaluate_builtin` against an evaluation written separately from it, at 100
// or more points each, domain edges and extremes included.
//
// Why: evaluate_builtin is the reference interpreter's math, and it also fills the compiler's lookup tables
// and folds uniform calls, so a wrong formula there gives the same wrong image on both sides of every
// conformance case (a common-mode error no image comparison can see). The oracles here share nothing with
// it: the transcendental functions are evaluated in long double (x87 80-bit, glibc's separate long double
// implementations: sinl, expl, …) and rounded to double, the others from their closed forms in the
// specification (spec VIII) written out differently (clamp by comparisons, mix as a + (b − a)·t, mod via
// fmodl with the sign of y, smoothstep by clamping t first, Catmull-Rom by its basis matrix, rotation by
// Rodrigues' vector formula applied to vectors, inverse by M·M⁻¹ = I in long double).
//
// Tolerance: libm functions are accurate to within an ulp or two of the exact value, so a correct
// evaluate_builtin is within 4 ulp of the long double value rounded to double (NaN must match NaN,
// infinities must be equal); a wrong formula (sin evaluated as cos) is off by O(1) at almost every point.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/lang/builtins.h"

namespace mpshade::lang {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
const double not_a_number = std::nan("");

const BuiltinSignature& float_signature(const std::string& name, std::size_t arguments,
                                        BaseType first = BaseType::float_) {
  for (Dialect dialect : {Dialect::isl, Dialect::isl_plus})
    for (const BuiltinSignature* candidate : builtin_overloads(name, dialect))
      if (candidate->parameters.size() == arguments && candidate->parameters[0].base == first) return *candidate;
  ADD_FAILURE() << "no signature " << name << "/" << arguments;
  static const BuiltinSignature none{};
  return none;
}

double evaluate(const std::string& name, std::vector<double> arguments) {
  std::vector<Value> values;
  for (double x : arguments) values.push_back(Value::of_float(x));
  std::optional<Value> result = evaluate_builtin(float_signature(name, arguments.size()), values);
  EXPECT_TRUE(result.has_value()) << name;
  return result ? result->numbers[0] : not_a_number;
}

double ulp(double x) {
  double magnitude = std::fabs(x);
  if (!std::isfinite(magnitude)) return 0;
  if (magnitude == DBL_MAX) return magnitude - std::nextafter(magnitude, 0.0);  // the next one up is inf
  return std::nextafter(magnitude, infinity) - magnitude;
}

// Whether `got` is `expected` within `ulps` ulp (at the larger magnitude), NaN matching NaN.
::testing::AssertionResult close(double got, long double expected_long, double ulps, const std::string& what) {
  double expected = static_cast<double>(expected_long);
  if (got == expected || (std::isnan(expected) && std::isnan(got))) return ::testing::AssertionSuccess();
  if (std::isinf(expected) || std::isinf(got) || std::isnan(expected) || std::isnan(got)) {
    if (expected == got) return ::testing::AssertionSuccess();
  } else {
    double tolerance = ulps * std::max(ulp(expected), ulp(got));
    // Results that underflow (tiny sin of tiny x) compare at the smallest subnormal.
    tolerance = std::max(tolerance, ulps * std::numeric_limits<double>::denorm_min());
    if (std::fabs(got - expected) <= tolerance) return ::testing::AssertionSuccess();
  }
  char text[256];
  std::snprintf(text, sizeof text, "%s: evaluate_builtin gives %.17g, the independent evaluation %.17g", what.c_str(),
                got, expected);
  return ::testing::AssertionFailure() << text;
}

std::string call_text(const std::string& name, const std::vector<double>& x) {
  std::string text = name + "(";
  char number[40];
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::snprintf(number, sizeof number, "%s%.17g", i ? ", " : "", x[i]);
    text += number;
  }
  return text + ")";
}

// The extremes every unary function sees: zeros, the smallest subnormal and normal, the largest finite,
// infinities, NaN, and values next to 1.
std::vector<double> extremes() {
  return {0.0,
          -0.0,
          std::numeric_limits<double>::denorm_min(),
          -std::numeric_limits<double>::denorm_min(),
          DBL_MIN,
          -DBL_MIN,
          DBL_MAX,
          -DBL_MAX,
          infinity,
          -infinity,
          not_a_number,
          1.0,
          -1.0,
          std::nextafter(1.0, 2.0),
          std::nextafter(1.0, 0.0),
          0.5,
          -0.5,
          1e-300,
          1e300,
          -1e300};
}

// `count` points: uniform over [low, high], then log-uniform magnitudes 1e-12…1e12 of both signs.
std::vector<double> sample(double low, double high, int count, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(low, high);
  std::uniform_real_distribution<double> exponent(-12, 12);
  std::vector<double> points;
  for (int i = 0; i < count; ++i) points.push_back(uniform(random));
  for (int i = 0; i < count / 2; ++i) {
    double magnitude = std::pow(10.0, exponent(random));
    points.push_back(i % 2 ? magnitude : -magnitude);
  }
  return points;
}

struct Unary {
  const char* name;
  long double (*independent)(long double);
  double low, high;           // the interesting part of the domain
  std::vector<double> edges;  // its edges
};

TEST(BuiltinsIndependent, TranscendentalFunctionsMatchLongDouble) {
  const double pi = std::numbers::pi;
  const std::vector<Unary> functions = {
      {"sin", [](long double x) { return sinl(x); }, -4 * pi, 4 * pi, {pi, -pi, pi / 2, 1e22, 1e300}},
      {"cos", [](long double x) { return cosl(x); }, -4 * pi, 4 * pi, {pi, -pi, pi / 2, 1e22, 1e300}},
      {"tan", [](long double x) { return tanl(x); }, -1.5, 1.5, {pi / 2, -pi / 2, pi / 4, 1e22}},
      {"asin", [](long double x) { return asinl(x); }, -1, 1, {1, -1, 0.9999999999, 1.0000001, -1.0000001}},
      {"acos", [](long double x) { return acosl(x); }, -1, 1, {1, -1, 0.9999999999, 1.0000001, -1.0000001}},
      {"atan", [](long double x) { return atanl(x); }, -10, 10, {1e16, -1e16}},
      {"exp", [](long double x) { return expl(x); }, -20, 20, {709.78, 709.79, -745.1, -745.2, 1e-10}},
      {"log", [](long double x) { return logl(x); }, 0, 100, {0.0, -1.0, 1e-310, 2.718281828459045}},
      {"sqrt", [](long double x) { return sqrtl(x); }, 0, 100, {0.0, -1e-300, -1.0, 4.0, 1e-310}},
  };
  for (const Unary& function : functions) {
    std::vector<double> points = sample(function.low, function.high, 100, 7);
    for (double x : extremes()) points.push_back(x);
    for (double x : function.edges) points.push_back(x);
    ASSERT_GE(points.size(), 100u);
    int checked = 0;
    for (double x : points) {
      EXPECT_TRUE(close(evaluate(function.name, {x}), function.independent(x), 4, call_text(function.name, {x})));
      ++checked;
    }
    EXPECT_GE(checked, 100) << function.name;
  }
}

TEST(BuiltinsIndependent, PowAndAtan2MatchLongDouble) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> base(0, 4), exponent(-6, 6), signed_value(-5, 5);
  std::vector<std::pair<double, double>> pow_points = {
      {0, 0},    {0, 1},     {0, -1},     {-2, 3},      {-2, 0.5},  {-8, 1.0 / 3},  {1, infinity}, {1, not_a_number},
      {2, 1024}, {2, -1075}, {10, 308.3}, {0.5, -1074}, {-0.0, -1}, {infinity, -1}, {DBL_MAX, 2},  {DBL_MIN, 0.5}};
  for (int i = 0; i < 100; ++i) pow_points.push_back({base(random), exponent(random)});
  for (auto [x, y] : pow_points) EXPECT_TRUE(close(evaluate("pow", {x, y}), powl(x, y), 4, call_text("pow", {x, y})));

  std::vector<std::pair<double, double>> atan2_points = {
      {0, 0},         {-0.0, 0},        {0, -0.0},         {-0.0, -0.0}, {1, 0}, {-1, 0}, {0, -1}, {infinity, infinity},
      {-infinity, 1}, {1e-300, -1e300}, {DBL_MAX, DBL_MIN}};
  for (int i = 0; i < 100; ++i) atan2_points.push_back({signed_value(random), signed_value(random)});
  for (auto [y, x] : atan2_points)
    EXPECT_TRUE(close(evaluate("atan", {y, x}), atan2l(y, x), 4, call_text("atan", {y, x})));
}

TEST(BuiltinsIndependent, RoundingFunctionsFollowTheirDefinitions) {
  std::vector<double> points = sample(-10, 10, 100, 3);
  for (double x : extremes()) points.push_back(x);
  for (double x : {0.5, 1.5, 2.5, -0.5, -1.5, 4503599627370495.5, 4503599627370497.0, 0.49999999999999994})
    points.push_back(x);
  for (double x : points) {
    if (std::isnan(x) || std::isinf(x)) {
      // floor, ceil and round keep NaN and infinities (C's definitions, which ISL-NOTES adopts).
      for (const char* name : {"floor", "ceil", "round"}) EXPECT_TRUE(close(evaluate(name, {x}), x, 0, name));
      continue;
    }
    // The largest integer ≤ x, found by stepping from the truncation in long double (exact below 2^64).
    long double truncated = std::fabs(x) < 0x1p63 ? static_cast<long double>(static_cast<long long>(x)) : x;
    long double floor_value = truncated > x ? truncated - 1 : truncated;
    long double ceil_value = truncated < x ? truncated + 1 : truncated;
    // round: half away from zero (C's round).
    long double magnitude = std::fabs(static_cast<long double>(x));
    long double whole = std::fabs(x) < 0x1p63 ? static_cast<long double>(static_cast<long long>(magnitude)) : magnitude;
    long double rounded = magnitude - whole >= 0.5L ? whole + 1 : whole;
    if (x < 0) rounded = -rounded;
    EXPECT_TRUE(close(evaluate("floor", {x}), floor_value, 0, call_text("floor", {x})));
    EXPECT_TRUE(close(evaluate("ceil", {x}), ceil_value, 0, call_text("ceil", {x})));
    EXPECT_TRUE(close(evaluate("round", {x}), rounded, 0, call_text("round", {x})));
    long double sign = x > 0 ? 1 : (x < 0 ? -1 : 0);
    EXPECT_TRUE(close(evaluate("sign", {x}), sign, 0, call_text("sign", {x})));
    long double absolute = x < 0 ? -static_cast<long double>(x) : x;
    EXPECT_TRUE(close(evaluate("abs", {x}), absolute, 0, call_text("abs", {x})));
  }
  // sign of NaN is 0 (no comparison holds), abs of NaN is NaN.
  EXPECT_EQ(evaluate("sign", {not_a_number}), 0);
  EXPECT_TRUE(std::isnan(evaluate("abs", {not_a_number})));
}

TEST(BuiltinsIndependent, ModHasTheSignOfItsDivisor) {
  // mod(x, y) = x − y·floor(x/y) (spec VIII): in [0, y) for y > 0 and (y, 0] for y < 0. The oracle is fmodl (exact)
  // moved into that interval. Beyond |x/y| ≈ 2^40 the fp64 formula keeps no digits of the remainder, so the
  // points stay within |x/y| ≤ 1e6.
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> value(-1000, 1000), divisor(0.001, 10);
  std::vector<std::pair<double, double>> points = {{0, 1},  {-0.0, 1}, {3, 3},      {-3, 3},           {6, -3},
                                                   {5, -3}, {-5, -3},  {1e-300, 1}, {-1e-300, 1e-300}, {7.5, 2.5}};
  for (int i = 0; i < 100; ++i) points.push_back({value(random), (i % 2 ? 1 : -1) * divisor(random)});
  for (auto [x, y] : points) {
    long double remainder = fmodl(x, y);
    if (remainder != 0 && (remainder < 0) != (y < 0)) remainder += y;
    double got = evaluate("mod", {x, y});
    // The fp64 formula rounds x/y and the product: within a few ulp of |x| (not of the remainder).
    double tolerance = 4 * std::max(ulp(x), ulp(y));
    bool wrapped = std::fabs(std::fabs(got - static_cast<double>(remainder)) - std::fabs(y)) <= tolerance;
    EXPECT_TRUE(std::fabs(got - static_cast<double>(remainder)) <= tolerance || wrapped)
        << call_text("mod", {x, y}) << " = " << got << ", fmodl gives " << static_cast<double>(remainder);
  }
  EXPECT_TRUE(std::isnan(evaluate("mod", {1, 0})));  // x/0 is inf, 0·inf is NaN
}

TEST(BuiltinsIndependent, MinMaxClampStepSmoothstepMixFollowTheirClosedForms) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> value(-3, 3);
  std::vector<double> specials = {0.0, -0.0, 1e300, -1e300, DBL_MAX, -DBL_MAX, infinity, -infinity, 1e-310};
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < 150; ++i) points.push_back({value(random), value(random), value(random)});
  for (double a : specials)
    for (double b : {0.0, 1.0, -1.0}) points.push_back({a, b, 0.5});
  for (const auto& [a, b, c] : points) {
    EXPECT_TRUE(close(evaluate("min", {a, b}), a < b ? a : b, 0, call_text("min", {a, b})));
    EXPECT_TRUE(close(evaluate("max", {a, b}), a > b ? a : b, 0, call_text("max", {a, b})));
    double low = std::min(b, c), high = std::max(b, c);
    long double clamped = a < low ? low : (a > high ? high : a);
    EXPECT_TRUE(close(evaluate("clamp", {a, low, high}), clamped, 0, call_text("clamp", {a, low, high})));
    EXPECT_TRUE(close(evaluate("step", {b, a}), a >= b ? 1 : 0, 0, call_text("step", {b, a})));
    if (low < high && std::isfinite(a) && std::isfinite(high - low)) {
      // smoothstep: t = clamp((x − a)/(b − a), 0, 1), then the cubic Hermite t²(3 − 2t) written as 3t² − 2t³.
      long double t = (static_cast<long double>(a) - low) / (static_cast<long double>(high) - low);
      t = t < 0 ? 0 : (t > 1 ? 1 : t);
      long double hermite = 3 * t * t - 2 * t * t * t;
      double got = evaluate("smoothstep", {low, high, a});
      EXPECT_NEAR(got, static_cast<double>(hermite), 1e-14) << call_text("smoothstep", {low, high, a});
    }
    if (std::isfinite(a) && std::isfinite(b)) {
      // mix(a, b, t) = a + (b − a)·t, in long double; fp64's a(1 − t) + bt is within a few ulp of max(|a|, |b|).
      long double mixed = a + (static_cast<long double>(b) - a) * c;
      double got = evaluate("mix", {a, b, c});
      EXPECT_LE(std::fabs(got - static_cast<double>(mixed)),
                8 * std::max({ulp(a), ulp(b), 1e-300}) * (1 + std::fabs(c)))
          << call_text("mix", {a, b, c});
    }
  }
  // Domain edges of smoothstep: exactly 0 at a and below, exactly 1 at b and above.
  EXPECT_EQ(evaluate("smoothstep", {0.2, 0.8, 0.2}), 0);
  EXPECT_EQ(evaluate("smoothstep", {0.2, 0.8, 0.8}), 1);
  EXPECT_EQ(evaluate("smoothstep", {0.2, 0.8, -infinity}), 0);
  EXPECT_EQ(evaluate("smoothstep", {0.2, 0.8, infinity}), 1);
}

TEST(BuiltinsIndependent, ColourOverloadsApplyPerChannel) {
  // The colour overload of every unary math function is the float one per channel: four different inputs.
  for (const char* name : {"sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "sqrt", "abs", "floor"}) {
    const BuiltinSignature* colour = nullptr;
    for (const BuiltinSignature* candidate : builtin_overloads(name, Dialect::isl_plus))
      if (candidate->parameters.size() == 1 && candidate->parameters[0].base == BaseType::color) colour = candidate;
    if (!colour) continue;  // a float-only built-in
    Value input = Value::of_color(0.1, 0.4, 0.7, 0.9);
    std::optional<Value> result = evaluate_builtin(*colour, std::vector<Value>{input});
    ASSERT_TRUE(result) << name;
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(result->numbers[static_cast<std::size_t>(c)],
                evaluate(name, {input.numbers[static_cast<std::size_t>(c)]}))
          << name << " channel " << c;
  }
}

Value evaluate_values(const std::string& name, std::vector<Value> arguments, BaseType first) {
  std::optional<Value> result = evaluate_builtin(float_signature(name, arguments.size(), first), arguments);
  EXPECT_TRUE(result.has_value()) << name;
  return result.value_or(Value{});
}

TEST(BuiltinsIndependent, VectorFunctionsMatchLongDouble) {
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> value(-10, 10);
  std::vector<std::array<double, 4>> vectors = {
      {0, 0, 0, 1}, {1e-200, 0, 0, 1}, {1e200, 1e200, 0, 1}, {3, 4, 0, 0.5}, {-1, -1, -1, 0}};
  for (int i = 0; i < 100; ++i) vectors.push_back({value(random), value(random), value(random), value(random)});
  for (const auto& v : vectors) {
    Value a = Value::of_color(v[0], v[1], v[2], v[3]);
    Value b = Value::of_color(v[2], -v[0], v[1] * 0.5, 1);
    long double dot = static_cast<long double>(v[0]) * v[2] - static_cast<long double>(v[1]) * v[0] +
                      static_cast<long double>(v[2]) * v[1] * 0.5L;
    double got_dot = evaluate_values("dot", {a, b}, BaseType::color).numbers[0];
    // Both overflow to the same infinity for 1e200 components; otherwise within 4 ulp of the sum of |terms|.
    if (got_dot != static_cast<double>(dot)) {
      EXPECT_NEAR(got_dot, static_cast<double>(dot),
                  4 * ulp(std::fabs(v[0] * v[2]) + std::fabs(v[1] * v[0]) + std::fabs(v[2] * v[1])) + 1e-300);
    }
    long double squares = static_cast<long double>(v[0]) * v[0] + static_cast<long double>(v[1]) * v[1] +
                          static_cast<long double>(v[2]) * v[2];
    EXPECT_TRUE(close(evaluate_values("length", {a}, BaseType::color).numbers[0], sqrtl(squares), 4, "length"));
    Value unit = evaluate_values("normalize", {a}, BaseType::color);
    for (int c = 0; c < 3; ++c)
      EXPECT_TRUE(close(unit.numbers[static_cast<std::size_t>(c)], v[static_cast<std::size_t>(c)] / sqrtl(squares), 4,
                        "normalize"));
    EXPECT_EQ(unit.numbers[3], v[3]);  // alpha is kept
  }
}

TEST(BuiltinsIndependent, MatrixBuiltinsMatchTheirDefinitions) {
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> value(-2, 2), angle(-7, 7);
  auto matrix_value = [](const std::array<double, 16>& m) {
    Value v = Value::identity_matrix();
    v.numbers = m;
    return v;
  };
  for (int i = 0; i < 100; ++i) {
    // inverse: M · M⁻¹ = I in long double, for M = a random matrix plus 4·I (well conditioned).
    std::array<double, 16> m{};
    for (int k = 0; k < 16; ++k) m[static_cast<std::size_t>(k)] = value(random) + (k % 5 == 0 ? 4 : 0);
    Value inverse = evaluate_values("inverse", {matrix_value(m)}, BaseType::matrix);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        long double sum = 0;
        for (int j = 0; j < 4; ++j)
          sum += static_cast<long double>(m[static_cast<std::size_t>(r * 4 + j)]) *
                 inverse.numbers[static_cast<std::size_t>(j * 4 + c)];
        EXPECT_NEAR(static_cast<double>(sum), r == c ? 1.0 : 0.0, 1e-12) << "inverse, matrix " << i;
      }
    // rotate(axis, angle): a row vector p times the matrix is Rodrigues' rotation of p about the unit axis:
    // p cos θ + (k × p) sin θ + k (k · p)(1 − cos θ).
    long double k[3] = {value(random), value(random), value(random)};
    long double norm = sqrtl(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
    double theta = angle(random);
    Value rotation =
        evaluate_builtin(
            float_signature("rotate", 4),
            std::vector<Value>{Value::of_float(static_cast<double>(k[0])), Value::of_float(static_cast<double>(k[1])),
                               Value::of_float(static_cast<double>(k[2])), Value::of_float(theta)})
            .value();
    for (auto& component : k) component /= norm;
    long double p[3] = {value(random), value(random), value(random)};
    long double along = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
    long double cross[3] = {k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]};
    for (int c = 0; c < 3; ++c) {
      long double expected = p[c] * cosl(theta) + cross[c] * sinl(theta) + k[c] * along * (1 - cosl(theta));
      long double got = 0;
      for (int r = 0; r < 3; ++r) got += p[r] * rotation.numbers[static_cast<std::size_t>(r * 4 + c)];
      EXPECT_NEAR(static_cast<double>(got), static_cast<double>(expected), 1e-12) << "rotate, case " << i;
    }
  }
  // A singular matrix has no inverse.
  EXPECT_FALSE(evaluate_builtin(float_signature("inverse", 1, BaseType::matrix),
                                std::vector<Value>{matrix_value({1, 2, 3, 4, 2, 4, 6, 8, 0, 0, 1, 0, 0, 0, 0, 1})}));
  // perspective(fov): cot(fov/2) on the diagonal (spec VIII), at 100 angles from 1° to 179°. The argument
  // fov·π/360 is rounded to double (relative 1.1e-16) and cot amplifies a relative argument error by
  // x/(sin x cos x) ≈ 1/(π/2 − x) ≈ 115 at 179°, so evaluate_builtin is within ≈ 2.5e-14 relative: 1e-13 holds.
  for (int i = 0; i < 100; ++i) {
    double degrees = 1 + 178.0 * i / 99;
    Value m = evaluate_builtin(float_signature("perspective", 1), std::vector<Value>{Value::of_float(degrees)}).value();
    long double cot = 1 / tanl(degrees * std::numbers::pi_v<long double> / 360);
    EXPECT_NEAR(m.numbers[0], static_cast<double>(cot), 1e-13 * static_cast<double>(cot)) << degrees;
    EXPECT_NEAR(m.numbers[5], static_cast<double>(cot), 1e-13 * static_cast<double>(cot)) << degrees;
  }
}

TEST(BuiltinsIndependent, SplineIsCatmullRomByItsBasisMatrix) {
  // Catmull-Rom, segment form p(t) = [1 t t² t³] · ½[[0 2 0 0]; [−1 0 1 0]; [2 −5 4 −1]; [−1 3 −3 1]] · [p0..p3],
  // running from the second to the next-to-last point over x in [0, 1], x clamped (spec VIII, RenderMan).
  const BuiltinSignature* spline = nullptr;
  for (const BuiltinSignature* candidate : builtin_overloads("spline", Dialect::isl))
    if (candidate->result_base == BaseType::float_) spline = candidate;
  ASSERT_NE(spline, nullptr);
  const double control[6] = {0.3, -1, 2, 0.5, 4, -2};
  Value points = Value::of_float(0);
  points.is_array = true;
  for (double c : control) points.elements.push_back(Value::of_float(c));
  static const long double basis[4][4] = {{0, 2, 0, 0}, {-1, 0, 1, 0}, {2, -5, 4, -1}, {-1, 3, -3, 1}};
  for (int i = -5; i <= 105; ++i) {
    double x = i / 100.0;
    long double clamped = x < 0 ? 0 : (x > 1 ? 1 : x);
    long double position = clamped * 3;  // 6 points: 3 segments
    int segment = position >= 3 ? 2 : static_cast<int>(position);
    long double t = position - segment;
    long double powers[4] = {1, t, t * t, t * t * t};
    long double expected = 0;
    for (int row = 0; row < 4; ++row)
      for (int column = 0; column < 4; ++column)
        expected += powers[row] * 0.5L * basis[row][column] * control[segment + column];
    Value got = evaluate_builtin(*spline, std::vector<Value>{Value::of_float(x), points}).value();
    EXPECT_NEAR(got.numbers[0], static_cast<double>(expected), 1e-14) << "spline(" << x << ")";
  }
}

TEST(BuiltinsIndependent, NoiseIsZeroOnTheLatticeAndWithinOne) {
  // Improved noise (Perlin 2002) is a sum of gradient·offset terms weighted by the fade: at integer points every
  // offset to the own corner is zero and the other corners' weights vanish, so noise is 0 there. Elsewhere it is
  // within [−1, 1]. 125 lattice points and 1000 random points.
  std::mt19937_64 random(19);
  std::uniform_real_distribution<double> value(-50, 50);
  const BuiltinSignature* noise = nullptr;
  for (const BuiltinSignature* candidate : builtin_overloads("noise", Dialect::isl_plus))
    if (candidate->parameters.size() == 1 && candidate->result_base == BaseType::float_) noise = candidate;
  ASSERT_NE(noise, nullptr);
  for (int x = -2; x <= 2; ++x)
    for (int y = -2; y <= 2; ++y)
      for (int z = -2; z <= 2; ++z) {
        Value point = Value::of_color(x * 7, y * 3, z * 11, 1);
        EXPECT_EQ(evaluate_builtin(*noise, std::vector<Value>{point}).value().numbers[0], 0);
      }
  for (int i = 0; i < 1000; ++i) {
    Value point = Value::of_color(value(random), value(random), value(random), 1);
    double n = evaluate_builtin(*noise, std::vector<Value>{point}).value().numbers[0];
    EXPECT_LE(std::fabs(n), 1.0);
  }
}

}  // namespace
}  // namespace mpshade::lang
