// The built-in table: invariants of its signatures and the values of the pure built-ins, checked
// against the formulas of the specification (and ISL-NOTES for the conventions it fixes).
#include "core/lang/builtins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

namespace mpshade::lang {
namespace {

const BuiltinSignature& signature(const std::string& name, std::size_t arguments, Dialect dialect = Dialect::isl,
                                  BaseType first = BaseType::error) {
  for (const BuiltinSignature* candidate : builtin_overloads(name, dialect)) {
    if (candidate->parameters.size() != arguments) continue;
    if (first != BaseType::error && candidate->parameters[0].base != first) continue;
    return *candidate;
  }
  ADD_FAILURE() << "no signature " << name << "/" << arguments;
  static const BuiltinSignature none{};
  return none;
}

Value apply(const std::string& name, std::vector<Value> arguments) {
  std::optional<Value> result = evaluate_builtin(signature(name, arguments.size()), arguments);
  EXPECT_TRUE(result.has_value()) << name;
  return result.value_or(Value{});
}

TEST(Builtins, EverySpecFunctionIsInTheTable) {
  // Spec VIII, both lists.
  for (const char* name : {"abs",         "acos",    "asin",      "atan",       "ceil",     "clamp",      "cos",
                           "exp",         "floor",   "inverse",   "log",        "max",      "min",        "mod",
                           "perspective", "pow",     "rotate",    "round",      "scale",    "sign",       "sin",
                           "smoothstep",  "spline",  "sqrt",      "step",       "tan",      "translate",  "texture",
                           "environment", "project", "transform", "lookup",     "blend",    "over",       "under",
                           "setupLight",  "ambient", "diffuse",   "runDiffuse", "specular", "runSpecular"}) {
    EXPECT_FALSE(builtin_overloads(name, Dialect::isl).empty()) << name;
  }
  for (const char* name : {"mix", "dot", "length", "normalize", "noise"}) {
    EXPECT_TRUE(builtin_overloads(name, Dialect::isl).empty()) << name;
    EXPECT_FALSE(builtin_overloads(name, Dialect::isl_plus).empty()) << name;
  }
}

TEST(Builtins, SignaturesAreUnique) {
  std::set<std::string> seen;
  for (const BuiltinSignature& s : builtin_signatures()) {
    std::string key = s.signature_text() + " " + dialect_name(s.dialect);
    EXPECT_TRUE(seen.insert(key).second) << key;
  }
}

TEST(Builtins, OptionalArgumentsOfTexture) {
  // texture(name [; xform [; texgen]]): texgen must be uniform, xform may be a parameter.
  const BuiltinSignature& full = signature("texture", 3, Dialect::isl, BaseType::string);
  EXPECT_EQ(full.parameters[1].max_class, DataClass::parameter);
  EXPECT_EQ(full.parameters[2].max_class, DataClass::uniform);
  EXPECT_TRUE(full.flags & geometry_pass);
  EXPECT_EQ(full.result_class, ResultClass::varying);
}

TEST(Builtins, MathFollowsTheSpecDefinitions) {
  auto f = [](double x) { return Value::of_float(x); };
  EXPECT_EQ(apply("mod", {f(-1), f(3)}).scalar(), 2);  // n - d*floor(n/d)
  EXPECT_EQ(apply("step", {f(1), f(1)}).scalar(), 1);  // 1 for x >= a
  EXPECT_EQ(apply("step", {f(1), f(0.5)}).scalar(), 0);
  EXPECT_EQ(apply("smoothstep", {f(0), f(1), f(0.5)}).scalar(), 0.5);
  EXPECT_EQ(apply("smoothstep", {f(0), f(1), f(2)}).scalar(), 1);
  EXPECT_EQ(apply("clamp", {f(5), f(0), f(1)}).scalar(), 1);
  EXPECT_EQ(apply("sign", {f(-3)}).scalar(), -1);
  EXPECT_EQ(apply("round", {f(2.5)}).scalar(), 3);
  EXPECT_DOUBLE_EQ(apply("atan", {f(1), f(-1)}).scalar(), 3 * std::numbers::pi / 4);
}

TEST(Builtins, MatricesFollowTheRowVectorConvention) {
  auto f = [](double x) { return Value::of_float(x); };
  Value t = apply("translate", {f(1), f(2), f(3)});
  EXPECT_EQ(t.numbers, (std::array<double, 16>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}));
  // perspective(90): cot(45 degrees) = 1 (ISL-NOTES).
  Value p = apply("perspective", {f(90)});
  EXPECT_NEAR(p.numbers[0], 1, 1e-15);
  EXPECT_NEAR(p.numbers[5], 1, 1e-15);
  EXPECT_EQ(p.numbers[10], 1);
  EXPECT_EQ(p.numbers[11], 1);
  EXPECT_EQ(p.numbers[14], -2);
  EXPECT_EQ(p.numbers[15], 0);
  // A quarter turn around z takes the row vector (1, 0, 0) to (0, 1, 0): row 0 of the matrix.
  Value r = apply("rotate", {f(0), f(0), f(1), f(std::numbers::pi / 2)});
  EXPECT_NEAR(r.numbers[0], 0, 1e-15);
  EXPECT_NEAR(r.numbers[1], 1, 1e-15);
  EXPECT_NEAR(r.numbers[4], -1, 1e-15);
  Value m =
      apply("matrix", {f(2), f(0), f(0), f(0), f(0), f(4), f(0), f(0), f(0), f(0), f(8), f(0), f(1), f(1), f(1), f(1)});
  Value inverse = apply("inverse", {m});
  std::array<double, 16> product = multiply_matrices(m.numbers, inverse.numbers);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(product[i], i % 5 == 0 ? 1 : 0, 1e-15) << i;
  Value singular = Value::identity_matrix();
  singular.numbers[0] = 0;
  EXPECT_FALSE(evaluate_builtin(signature("inverse", 1), std::vector<Value>{singular}).has_value());
}

TEST(Builtins, SplinePassesThroughTheInnerControlPoints) {
  Value points;
  points.base = BaseType::float_;
  points.is_array = true;
  for (double x : {0.0, 1.0, 3.0, 2.0, 5.0}) points.elements.push_back(Value::of_float(x));
  auto at = [&](double x) { return apply("spline", {Value::of_float(x), points}).scalar(); };
  EXPECT_EQ(at(0), 1);    // c[1]
  EXPECT_EQ(at(0.5), 3);  // c[2], the knot between the two segments
  EXPECT_EQ(at(1), 2);    // c[n-2]
}

TEST(Builtins, NoiseIsDeterministicBoundedAndZeroAtLatticePoints) {
  EXPECT_EQ(improved_noise(1, 2, 3), 0);  // every gradient is dotted with a zero offset
  double lowest = 1, highest = -1;
  for (int i = 0; i < 2000; ++i) {
    double x = i * 0.137, y = i * 0.071, z = i * 0.029;
    double n = improved_noise(x, y, z);
    EXPECT_EQ(n, improved_noise(x, y, z));
    lowest = std::min(lowest, n);
    highest = std::max(highest, n);
  }
  EXPECT_GE(lowest, -1.0);
  EXPECT_LE(highest, 1.0);
  EXPECT_LT(lowest, -0.2);  // not degenerate
  EXPECT_GT(highest, 0.2);
}

}  // namespace
}  // namespace mpshade::lang
