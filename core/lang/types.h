// The ISL type system: a data class (uniform / parameter / varying) times a base type (float, color,
// matrix, string, or the relation produced by a comparison), optionally a 1-D array.
#pragma once

#include <string>

namespace mpshade::lang {

// Ordered by how late a value is known: uniform at compile time, parameter per frame, varying per pixel.
// A value converts implicitly to any later class (uniform -> parameter -> varying), never back.
enum class DataClass : unsigned char { uniform, parameter, varying };

// `relation` is the type of comparisons: usable only as a condition, never stored (spec V.F, VI.D, VII.B).
// `error` marks an expression that already produced a diagnostic; everything accepts it silently, so
// one mistake gives one message (no cascades).
enum class BaseType : unsigned char { float_, color, matrix, string, relation, error };

const char* data_class_name(DataClass data_class);
const char* base_type_name(BaseType base);

// The later of two data classes: the class of an operation on both.
DataClass join(DataClass a, DataClass b);

struct Type {
  static constexpr int not_array = -1;

  DataClass data_class = DataClass::uniform;
  BaseType base = BaseType::error;
  int array_size = not_array;  // not_array, or the element count (>= 1)

  static Type error() { return Type{DataClass::uniform, BaseType::error, not_array}; }
  static Type of(DataClass data_class, BaseType base) { return Type{data_class, base, not_array}; }

  bool is_error() const { return base == BaseType::error; }
  bool is_array() const { return array_size != not_array; }
  bool is_varying() const { return data_class == DataClass::varying; }
  Type element() const { return Type{data_class, base, not_array}; }
  Type with_class(DataClass new_class) const { return Type{new_class, base, array_size}; }

  // "uniform color", "parameter float[4]", "varying relation".
  std::string to_string() const;

  friend bool operator==(const Type&, const Type&) = default;
};

// Whether a value of base type `from` converts implicitly to `to`: identity, float -> color
// (color(f,f,f,f)) and float -> matrix (matrix(f,0,0,0, 0,f,0,0, 0,0,f,0, 0,0,0,f)), spec V.B and V.C.
bool base_converts(BaseType from, BaseType to);

// Whether a whole value (class and base, never arrays) converts implicitly to `to`.
bool converts(const Type& from, const Type& to);

}  // namespace mpshade::lang
