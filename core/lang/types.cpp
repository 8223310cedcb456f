// Names and conversion rules of the ISL type system.
#include "core/lang/types.h"

namespace mpshade::lang {

const char* data_class_name(DataClass data_class) {
  switch (data_class) {
    case DataClass::uniform: return "uniform";
    case DataClass::parameter: return "parameter";
    case DataClass::varying: return "varying";
  }
  return "?";
}

const char* base_type_name(BaseType base) {
  switch (base) {
    case BaseType::float_: return "float";
    case BaseType::color: return "color";
    case BaseType::matrix: return "matrix";
    case BaseType::string: return "string";
    case BaseType::relation: return "relation";
    case BaseType::error: return "<error>";
  }
  return "?";
}

DataClass join(DataClass a, DataClass b) { return a > b ? a : b; }

std::string Type::to_string() const {
  if (is_error()) return "<error>";
  std::string text = std::string(data_class_name(data_class)) + " " + base_type_name(base);
  if (is_array()) text += "[" + std::to_string(array_size) + "]";
  return text;
}

bool base_converts(BaseType from, BaseType to) {
  if (from == BaseType::error || to == BaseType::error) return true;
  if (from == to) return true;
  return from == BaseType::float_ && (to == BaseType::color || to == BaseType::matrix);
}

bool converts(const Type& from, const Type& to) {
  if (from.is_error() || to.is_error()) return true;
  if (from.is_array() || to.is_array())
    return from == to || (from.base == to.base && from.array_size == to.array_size && from.data_class <= to.data_class);
  return from.data_class <= to.data_class && base_converts(from.base, to.base);
}

}  // namespace mpshade::lang
