// The value of a uniform (or, for the reference interpreter, parameter) expression, in fp64.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/lang/types.h"

namespace mpshade::lang {

struct Value {
  BaseType base = BaseType::error;
  // float: numbers[0]; color: numbers[0..3] (r, g, b, a); matrix: numbers[0..15], row-major;
  // relation: numbers[0] is 1 (true) or 0 (false).
  std::array<double, 16> numbers{};
  std::string text;             // string values
  std::vector<Value> elements;  // arrays (then `base` is the element base type)
  bool is_array = false;

  static Value of_float(double x) {
    Value value;
    value.base = BaseType::float_;
    value.numbers[0] = x;
    return value;
  }
  static Value of_color(double r, double g, double b, double a) {
    Value value;
    value.base = BaseType::color;
    value.numbers = {r, g, b, a};
    return value;
  }
  static Value of_relation(bool truth) {
    Value value;
    value.base = BaseType::relation;
    value.numbers[0] = truth ? 1 : 0;
    return value;
  }
  static Value of_string(std::string text) {
    Value value;
    value.base = BaseType::string;
    value.text = std::move(text);
    return value;
  }
  static Value identity_matrix() {
    Value value;
    value.base = BaseType::matrix;
    for (std::size_t i = 0; i < 4; ++i) value.numbers[i * 5] = 1;
    return value;
  }

  double scalar() const { return numbers[0]; }
  bool truth() const { return numbers[0] != 0; }
  // Exact equality (same bits for numbers): folding decides whether an expression is invariant.
  bool same_as(const Value& other) const;
  // "0.5", "color(1, 0, 0, 1)", "matrix(...)", "\"name\"", "{1, 2}".
  std::string to_string() const;
};

// Implicit base conversion (float -> color, float -> matrix), as the checker's Convert nodes state.
Value convert_value(const Value& value, BaseType to);

}  // namespace mpshade::lang
