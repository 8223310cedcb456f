// The value of a uniform (or, for the reference interpreter, parameter) expression, in fp64.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "core/lang/types.h"

namespace mpshade::lang {

namespace ast {
enum class UnaryOp : unsigned char;
enum class BinaryOp : unsigned char;
enum class AssignOp : unsigned char;
}  // namespace ast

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

// The value of a variable declared without an initializer: every number 0 (arrays: every element so). The
// reference and the compiler's lowering both start such variables here.
Value zero_value(const Type& type);

// Implicit base conversion (float -> color, float -> matrix), as the checker's Convert nodes state.
Value convert_value(const Value& value, BaseType to);

// ---- The arithmetic of ISL values (spec V), shared by uniform folding and the compiler's lowering ----
// Operands are already converted to a common base type (the checker's Convert nodes), except that
// a matrix product takes two matrices. Nothing here reports: operations that can go wrong return why.

// -x (every number negated) and !r.
Value unary_value(ast::UnaryOp op, const Value& operand);
// a op b: + - * / per element (matrix * matrix is the product of spec V.C), comparisons and logic give
// relations; == and != compare every element (strings by text). Sets *divided_by_zero for x / 0.
Value binary_value(ast::BinaryOp op, const Value& a, const Value& b, bool* divided_by_zero = nullptr);
// current op= operand (op = assign gives operand); a float operand is converted to current's base first.
Value combine_assign(ast::AssignOp op, const Value& current, const Value& operand);

// floor(index) when it lies in 0..limit-1, else the message "WHAT index I is outside 0..N (the spec
// leaves the result undefined)".
std::variant<int, std::string> element_index(double index, std::size_t limit, const char* what);
// base[index]: an array element, a color channel (a float) or a matrix row (a color).
std::variant<Value, std::string> index_value(const Value& base, double index);
// m[i][j] of a matrix: element floor(4i + j) (spec V.A, README decision 15).
std::variant<Value, std::string> matrix_element_value(const Value& matrix, double row, double column);
// Assigns `operand` combined by `op` at the element `indexes` (outermost first) names inside `into`:
// array elements, color channels, matrix rows, and m[i][j] as element floor(4i + j). Returns the problem
// (an index out of range, a value that cannot be indexed) or an empty string.
std::string store_value(Value& into, std::span<const double> indexes, ast::AssignOp op, const Value& operand);

}  // namespace mpshade::lang
