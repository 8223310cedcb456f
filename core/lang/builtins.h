// The one table of ISL's built-in functions: every signature (argument types and data classes,
// result, dialect, pass properties), used by the checker, the folder, the reference interpreter and
// the compiler. Nothing else in mpshade lists built-ins.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/lang/dialect.h"
#include "core/lang/types.h"
#include "core/lang/value.h"

namespace mpshade::lang {

// Every built-in function, by the semantics it has (one entry may have several signatures).
// clang-format off
#define MPSHADE_BUILTIN_FUNCTIONS(X) \
  X(abs) X(acos) X(asin) X(atan) X(ceil) X(clamp) X(cos) X(exp) \
  X(floor) X(inverse) X(log) X(max) X(min) X(mod) X(perspective) X(pow) \
  X(rotate) X(round) X(scale) X(sign) X(sin) X(smoothstep) X(spline) X(sqrt) \
  X(step) X(tan) X(translate) X(color) X(matrix) X(texture) X(environment) X(project) \
  X(transform) X(lookup) X(blend) X(over) X(under) X(setupLight) X(ambient) X(diffuse) \
  X(runDiffuse) X(specular) X(runSpecular) X(mix) X(dot) X(length) X(normalize) X(noise)
// clang-format on

enum class BuiltinFunction : unsigned char {
#define MPSHADE_BUILTIN_ENUM(name) name,
  MPSHADE_BUILTIN_FUNCTIONS(MPSHADE_BUILTIN_ENUM)
#undef MPSHADE_BUILTIN_ENUM
};

struct BuiltinParameter {
  BaseType base;
  DataClass max_class;  // the latest class an argument may have (uniform: must be known at compile time)
  bool array = false;   // a 1-D array of any size (lookup tables, spline control points, 1-D textures)
  const char* name = "";
};

enum class ResultClass : unsigned char {
  join_of_arguments,  // uniform if every argument is uniform, else parameter (or varying in isl+)
  varying,            // always per pixel (texturing, lighting, framebuffer operations)
};

// Properties the checker and the compiler need.
enum BuiltinFlags : unsigned {
  builtin_none = 0,
  geometry_pass = 1u << 0,      // one geometry pass: older form "FB op= f(...)" is accepted (texture, ...)
  reads_framebuffer = 1u << 1,  // uses FB implicitly (transform, lookup, blend, over, under)
  surface_only = 1u << 2,       // lighting: sums over the light shaders, so not callable inside a light
  call_statement = 1u << 3,     // may stand alone as a statement (setupLight sets lightVector)
};

struct BuiltinSignature {
  BuiltinFunction function;
  const char* name;
  Dialect dialect;  // isl: available in both dialects; isl_plus: an isl+ extension only
  BaseType result_base;
  ResultClass result_class;
  std::vector<BuiltinParameter> parameters;
  unsigned flags = builtin_none;
  const char* meaning = "";  // one line, for documentation and `mpshade check --list-builtins`

  // "joined float clamp(parameter float x; parameter float a; parameter float b)": "joined" is the
  // latest class of the arguments, "varying" a varying result; parameters show their latest class.
  std::string signature_text() const;
};

// Every signature, in table order (isl signatures before isl+ ones of the same name).
const std::vector<BuiltinSignature>& builtin_signatures();

// The signatures named `name` that exist in `dialect` (isl+ sees both dialects' signatures).
std::vector<const BuiltinSignature*> builtin_overloads(std::string_view name, Dialect dialect);

// Whether any dialect has a built-in of this name (to say "is an isl+ extension").
bool is_builtin_name(std::string_view name);

// The value of a pure built-in (math, matrices, constructors, noise) applied to known arguments,
// arguments already converted to the signature's parameter types. nullopt for built-ins that need a
// scene (texture, lighting, framebuffer) or when the result is undefined (inverse of a singular matrix).
std::optional<Value> evaluate_builtin(const BuiltinSignature& signature, std::span<const Value> arguments);

// The noise of isl+: Perlin's improved gradient noise (2002: quintic fade, 12 edge gradients), in [-1, 1],
// with mpshade's own fixed permutation (README.md gives its generator), so it is exactly reproducible.
double improved_noise(double x, double y, double z);

// um0 * um1 of spec V.C: result[i][k] = sum over j of um0[i][j] * um1[j][k] (row-major, 16 numbers).
std::array<double, 16> multiply_matrices(const std::array<double, 16>& a, const std::array<double, 16>& b);

}  // namespace mpshade::lang
