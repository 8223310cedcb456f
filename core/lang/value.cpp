// Printing, comparison and conversion of fp64 values.
#include "core/lang/value.h"

#include <cstdio>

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

}  // namespace mpshade::lang
