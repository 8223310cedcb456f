// Printing, comparison and conversion of fp64 values.
#include "core/lang/value.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/lang/ast.h"
#include "core/lang/builtins.h"

namespace mpshade::lang {

namespace {

std::string number_text(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

}  // namespace

bool Value::same_as(const Value& other) const {
  if (base != other.base || is_array != other.is_array || text != other.text) return false;
  if (elements.size() != other.elements.size()) return false;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (!elements[i].same_as(other.elements[i])) return false;
  }
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    // NaN compares equal to NaN here: the question is "did the computation give the same result".
    if (numbers[i] != other.numbers[i] && !(numbers[i] != numbers[i] && other.numbers[i] != other.numbers[i])) {
      return false;
    }
  }
  return true;
}

std::string Value::to_string() const {
  if (is_array) {
    std::string out = "{";
    for (std::size_t i = 0; i < elements.size(); ++i) out += (i ? ", " : "") + elements[i].to_string();
    return out + "}";
  }
  switch (base) {
    case BaseType::float_: return number_text(numbers[0]);
    case BaseType::relation: return numbers[0] != 0 ? "true" : "false";
    case BaseType::string: return "\"" + text + "\"";
    case BaseType::color:
    case BaseType::matrix: {
      int count = base == BaseType::color ? 4 : 16;
      std::string out = base == BaseType::color ? "color(" : "matrix(";
      for (int i = 0; i < count; ++i) out += (i ? ", " : "") + number_text(numbers[i]);
      return out + ")";
    }
    case BaseType::error: break;
  }
  return "<error>";
}

Value zero_value(const Type& type) {
  Value element;
  element.base = type.base;
  if (!type.is_array()) return element;
  Value array;
  array.base = type.base;
  array.is_array = true;
  array.elements.assign(static_cast<std::size_t>(std::max(type.array_size, 0)), element);
  return array;
}

Value convert_value(const Value& value, BaseType to) {
  if (value.base == to || value.base != BaseType::float_) return value;
  double x = value.numbers[0];
  Value result;
  result.base = to;
  if (to == BaseType::color) result.numbers = {x, x, x, x};
  if (to == BaseType::matrix) {
    for (std::size_t i = 0; i < 4; ++i) result.numbers[i * 5] = x;
  }
  return result;
}

namespace {

int number_count(const Value& value) {
  return value.base == BaseType::matrix ? 16 : value.base == BaseType::color ? 4 : 1;
}

}  // namespace

Value unary_value(ast::UnaryOp op, const Value& operand) {
  if (op == ast::UnaryOp::logical_not) return Value::of_relation(!operand.truth());
  Value negated = operand;
  for (double& x : negated.numbers) x = -x;
  return negated;
}

Value binary_value(ast::BinaryOp op, const Value& a, const Value& b, bool* divided_by_zero) {
  using ast::BinaryOp;
  auto all_equal = [&] {
    if (a.base == BaseType::string) return a.text == b.text;
    for (int i = 0; i < number_count(a); ++i) {
      if (a.numbers[i] != b.numbers[i]) return false;
    }
    return true;
  };
  switch (op) {
    case BinaryOp::logical_and: return Value::of_relation(a.truth() && b.truth());
    case BinaryOp::logical_or: return Value::of_relation(a.truth() || b.truth());
    case BinaryOp::equal: return Value::of_relation(all_equal());
    case BinaryOp::not_equal: return Value::of_relation(!all_equal());
    case BinaryOp::less: return Value::of_relation(a.scalar() < b.scalar());
    case BinaryOp::less_equal: return Value::of_relation(a.scalar() <= b.scalar());
    case BinaryOp::greater: return Value::of_relation(a.scalar() > b.scalar());
    case BinaryOp::greater_equal: return Value::of_relation(a.scalar() >= b.scalar());
    default: break;
  }
  Value result = a;
  if (op == BinaryOp::multiply && a.base == BaseType::matrix) {
    result.numbers = multiply_matrices(a.numbers, b.numbers);
    return result;
  }
  for (int i = 0; i < number_count(a); ++i) {
    double x = a.numbers[i], y = b.numbers[i];
    switch (op) {
      case BinaryOp::add: result.numbers[i] = x + y; break;
      case BinaryOp::subtract: result.numbers[i] = x - y; break;
      case BinaryOp::multiply: result.numbers[i] = x * y; break;
      case BinaryOp::divide:
        if (y == 0 && divided_by_zero) *divided_by_zero = true;
        result.numbers[i] = x / y;
        break;
      default: break;
    }
  }
  return result;
}

Value combine_assign(ast::AssignOp op, const Value& current, const Value& operand) {
  using ast::AssignOp;
  if (op == AssignOp::assign) return operand;
  Value result = current;
  if (op == AssignOp::multiply && current.base == BaseType::matrix) {
    result.numbers = multiply_matrices(current.numbers, operand.numbers);
    return result;
  }
  Value converted = convert_value(operand, current.base);
  for (std::size_t i = 0; i < result.numbers.size(); ++i) {
    double x = current.numbers[i], y = converted.numbers[i];
    switch (op) {
      case AssignOp::add: result.numbers[i] = x + y; break;
      case AssignOp::subtract: result.numbers[i] = x - y; break;
      case AssignOp::multiply: result.numbers[i] = x * y; break;
      case AssignOp::divide: result.numbers[i] = x / y; break;
      case AssignOp::assign: break;
    }
  }
  return result;
}

std::variant<int, std::string> element_index(double index, std::size_t limit, const char* what) {
  double floored = std::floor(index);
  if (!(floored >= 0 && floored < static_cast<double>(limit))) {
    return std::string(what) + " index " + Value::of_float(index).to_string() + " is outside 0.." +
           std::to_string(limit - 1) + " (the spec leaves the result undefined)";
  }
  return static_cast<int>(floored);
}

std::variant<Value, std::string> index_value(const Value& base, double index) {
  auto pick = [&](std::size_t limit, const char* what) { return element_index(index, limit, what); };
  if (base.is_array) {
    auto element = pick(base.elements.size(), "array");
    if (auto* problem = std::get_if<std::string>(&element)) return *problem;
    return base.elements[static_cast<std::size_t>(std::get<int>(element))];
  }
  if (base.base == BaseType::color) {
    auto channel = pick(4, "color channel");
    if (auto* problem = std::get_if<std::string>(&channel)) return *problem;
    return Value::of_float(base.numbers[static_cast<std::size_t>(std::get<int>(channel))]);
  }
  if (base.base == BaseType::matrix) {
    auto row = pick(4, "matrix row");
    if (auto* problem = std::get_if<std::string>(&row)) return *problem;
    std::size_t r = static_cast<std::size_t>(std::get<int>(row)) * 4;
    const auto& m = base.numbers;
    return Value::of_color(m[r], m[r + 1], m[r + 2], m[r + 3]);
  }
  return std::string("a ") + base_type_name(base.base) + " cannot be indexed";
}

std::variant<Value, std::string> matrix_element_value(const Value& matrix, double row, double column) {
  auto element = element_index(4 * row + column, 16, "matrix element");
  if (auto* problem = std::get_if<std::string>(&element)) return *problem;
  return Value::of_float(matrix.numbers[static_cast<std::size_t>(std::get<int>(element))]);
}

std::string store_value(Value& into, std::span<const double> indexes, ast::AssignOp op, const Value& operand) {
  if (indexes.empty()) {
    bool was_array = into.is_array;
    into = combine_assign(op, into, operand);
    into.is_array = was_array && into.is_array;
    return {};
  }
  double at = indexes[0];
  auto store_number = [&](double& number, const std::variant<int, std::string>& checked) -> std::string {
    if (auto* problem = std::get_if<std::string>(&checked)) return *problem;
    number = combine_assign(op, Value::of_float(number), operand).numbers[0];
    return {};
  };
  if (into.is_array) {
    auto element = element_index(at, into.elements.size(), "array");
    if (auto* problem = std::get_if<std::string>(&element)) return *problem;
    return store_value(into.elements[static_cast<std::size_t>(std::get<int>(element))], indexes.subspan(1), op,
                       operand);
  }
  if (into.base == BaseType::matrix) {
    if (indexes.size() == 2) {  // m[i][j]: element floor(4i + j)
      auto element = element_index(4 * at + indexes[1], 16, "matrix element");
      if (auto* problem = std::get_if<std::string>(&element)) return *problem;
      return store_number(into.numbers[static_cast<std::size_t>(std::get<int>(element))], element);
    }
    if (indexes.size() != 1) return "a matrix takes at most two indexes";
    auto row = element_index(at, 4, "matrix row");
    if (auto* problem = std::get_if<std::string>(&row)) return *problem;
    std::size_t first = static_cast<std::size_t>(std::get<int>(row)) * 4;
    Value current =
        Value::of_color(into.numbers[first], into.numbers[first + 1], into.numbers[first + 2], into.numbers[first + 3]);
    Value combined = combine_assign(op, current, operand);
    for (std::size_t i = 0; i < 4; ++i) into.numbers[first + i] = combined.numbers[i];
    return {};
  }
  if (into.base == BaseType::color && indexes.size() == 1) {
    auto channel = element_index(at, 4, "color channel");
    return store_number(into.numbers[static_cast<std::size_t>(channel.index() == 0 ? std::get<int>(channel) : 0)],
                        channel);
  }
  return std::string("a ") + base_type_name(into.base) + " element cannot be assigned";
}

}  // namespace mpshade::lang
