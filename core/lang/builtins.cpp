// The built-in function table (spec VIII, the older forms of the paper's figures, and isl+) and the
// fp64 evaluation of the pure ones.
#include "core/lang/builtins.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/support/internal_error.h"

namespace mpshade::lang {

namespace {

constexpr DataClass U = DataClass::uniform;
constexpr DataClass P = DataClass::parameter;
constexpr DataClass V = DataClass::varying;
constexpr BaseType F = BaseType::float_;
constexpr BaseType C = BaseType::color;
constexpr BaseType M = BaseType::matrix;
constexpr BaseType S = BaseType::string;

BuiltinParameter arg(BaseType base, DataClass max_class, const char* name) { return {base, max_class, false, name}; }
BuiltinParameter array_arg(BaseType base, DataClass max_class, const char* name) {
  return {base, max_class, true, name};
}

std::vector<BuiltinSignature> make_table() {
  using BF = BuiltinFunction;
  std::vector<BuiltinSignature> table;
  auto add = [&](BF function, const char* name, Dialect dialect, BaseType result, ResultClass result_class,
                 std::vector<BuiltinParameter> parameters, unsigned flags, const char* meaning) {
    table.push_back(
        BuiltinSignature{function, name, dialect, result, result_class, std::move(parameters), flags, meaning});
  };
  const auto join = ResultClass::join_of_arguments;
  const auto varying = ResultClass::varying;
  const auto isl = Dialect::isl;
  const auto plus = Dialect::isl_plus;

  // Math on uniform and parameter floats (spec VIII, each listed there for both classes). In isl+ the
  // same functions also take varying floats and colors (component by component).
  struct Math {
    BF function;
    const char* name;
    std::vector<const char*> names;
    const char* meaning;
  };
  const std::vector<Math> math = {
      {BF::abs, "abs", {"x"}, "absolute value of x"},
      {BF::acos, "acos", {"x"}, "inverse cosine, in [0, pi]"},
      {BF::asin, "asin", {"y"}, "inverse sine, in [-pi/2, pi/2]"},
      {BF::atan, "atan", {"f"}, "inverse tangent, in [-pi/2, pi/2]"},
      {BF::atan, "atan", {"y", "x"}, "inverse tangent of y/x, in [-pi, pi]"},
      {BF::ceil, "ceil", {"x"}, "smallest integer >= x"},
      {BF::clamp, "clamp", {"x", "a", "b"}, "x clamped to [a, b]: min(max(x, a), b)"},
      {BF::cos, "cos", {"r"}, "cosine of r radians"},
      {BF::exp, "exp", {"x"}, "e to the power x"},
      {BF::floor, "floor", {"x"}, "largest integer <= x"},
      {BF::log, "log", {"x"}, "natural logarithm of x"},
      {BF::max, "max", {"x", "y"}, "maximum of x and y"},
      {BF::min, "min", {"f", "s"}, "minimum of f and s"},
      {BF::mod, "mod", {"n", "d"}, "n - d*floor(n/d)"},
      {BF::pow, "pow", {"x", "y"}, "x to the power y"},
      {BF::round, "round", {"x"}, "x rounded to the nearest integer (halves away from zero)"},
      {BF::sign, "sign", {"x"}, "-1, 0 or 1"},
      {BF::sin, "sin", {"r"}, "sine of r radians"},
      {BF::smoothstep, "smoothstep", {"a", "b", "x"}, "0 for x < a, 1 for x > b, t*t*(3-2t) between"},
      {BF::sqrt, "sqrt", {"x"}, "square root of x"},
      {BF::step, "step", {"a", "x"}, "0 for x < a, 1 for x >= a"},
      {BF::tan, "tan", {"r"}, "tangent of r radians"},
  };
  for (const Math& entry : math) {
    std::vector<BuiltinParameter> parameters;
    for (const char* name : entry.names) parameters.push_back(arg(F, P, name));
    add(entry.function, entry.name, isl, F, join, parameters, builtin_none, entry.meaning);
  }
  for (const Math& entry : math) {
    for (BaseType base : {F, C}) {
      std::vector<BuiltinParameter> parameters;
      for (const char* name : entry.names) parameters.push_back(arg(base, V, name));
      add(entry.function, entry.name, plus, base, join, parameters, builtin_none, entry.meaning);
    }
  }

  add(BF::inverse, "inverse", isl, M, join, {arg(M, P, "m")}, builtin_none, "matrix inverse");
  add(BF::perspective, "perspective", isl, M, join, {arg(F, P, "d")}, builtin_none,
      "perspective projection down z, field of view d degrees");
  add(BF::rotate, "rotate", isl, M, join, {arg(F, P, "x"), arg(F, P, "y"), arg(F, P, "z"), arg(F, P, "r")},
      builtin_none, "rotation by r radians around the axis (x, y, z)");
  add(BF::scale, "scale", isl, M, join, {arg(F, P, "x"), arg(F, P, "y"), arg(F, P, "z")}, builtin_none,
      "matrix(x,0,0,0, 0,y,0,0, 0,0,z,0, 0,0,0,1)");
  add(BF::translate, "translate", isl, M, join, {arg(F, P, "x"), arg(F, P, "y"), arg(F, P, "z")}, builtin_none,
      "matrix(1,0,0,0, 0,1,0,0, 0,0,1,0, x,y,z,1)");
  add(BF::spline, "spline", isl, F, join, {arg(F, P, "x"), array_arg(F, P, "c")}, builtin_none,
      "Catmull-Rom spline through the control points c, x in [0, 1]");
  add(BF::spline, "spline", isl, C, join, {arg(F, P, "x"), array_arg(C, P, "c")}, builtin_none,
      "Catmull-Rom spline through the control colors c, x in [0, 1]");
  add(BF::color, "color", isl, C, join, {arg(F, P, "r"), arg(F, P, "g"), arg(F, P, "b"), arg(F, P, "a")}, builtin_none,
      "the color (r, g, b, a)");
  add(BF::color, "color", plus, C, join, {arg(F, V, "r"), arg(F, V, "g"), arg(F, V, "b"), arg(F, V, "a")}, builtin_none,
      "the color (r, g, b, a) from varying channels");
  {
    std::vector<BuiltinParameter> elements;
    static const char* const names[16] = {"m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13",
                                          "m20", "m21", "m22", "m23", "m30", "m31", "m32", "m33"};
    for (const char* name : names) elements.push_back(arg(F, P, name));
    add(BF::matrix, "matrix", isl, M, join, elements, builtin_none, "the matrix with these rows (row-major)");
  }

  // Functions returning varying colors (spec VIII, second list).
  for (BaseType map : {S, F, C}) {
    BuiltinParameter name = map == S ? arg(S, U, "texturename") : array_arg(map, U, "texturearray");
    add(BF::texture, "texture", isl, C, varying, {name}, geometry_pass,
        "texture mapped with the geometry's texture coordinates");
    add(BF::texture, "texture", isl, C, varying, {name, arg(M, P, "xform")}, geometry_pass,
        "texture, coordinates transformed by xform");
    add(BF::texture, "texture", isl, C, varying, {name, arg(M, P, "xform"), arg(F, U, "texgen")}, geometry_pass,
        "texture, coordinates from the application's texgen mode, transformed by xform");
    add(BF::environment, "environment", isl, C, varying, {name}, geometry_pass, "spherical environment map");
    add(BF::environment, "environment", isl, C, varying, {name, arg(M, P, "xform")}, geometry_pass,
        "spherical environment map, coordinates transformed by xform");
    add(BF::project, "project", isl, C, varying, {name}, geometry_pass, "parallel projection down the z axis");
    add(BF::project, "project", isl, C, varying, {name, arg(M, P, "xform")}, geometry_pass,
        "parallel projection down z after xform");
  }
  add(BF::transform, "transform", isl, C, varying, {arg(M, P, "xform")}, reads_framebuffer,
      "FB * xform (channels as a row vector)");
  add(BF::lookup, "lookup", isl, C, varying, {array_arg(F, P, "lut")}, reads_framebuffer,
      "each FB channel looked up in the float table");
  add(BF::lookup, "lookup", isl, C, varying, {array_arg(C, P, "lut")}, reads_framebuffer,
      "each FB channel looked up in the matching channel of the color table");
  add(BF::blend, "blend", isl, C, varying, {arg(C, V, "v")}, reads_framebuffer, "FB*(1-v) + v");
  add(BF::over, "over", isl, C, varying, {arg(C, V, "v")}, reads_framebuffer, "v*(1-FB.a) + FB*FB.a");
  add(BF::under, "under", isl, C, varying, {arg(C, V, "v")}, reads_framebuffer, "FB*(1-v.a) + v*v.a");
  add(BF::setupLight, "setupLight", isl, C, varying, {arg(F, P, "lightnum")}, surface_only | call_statement,
      "configures light lightnum; sets lightVector");
  add(BF::ambient, "ambient", isl, C, varying, {}, geometry_pass | surface_only, "sum of the ambient lights");
  add(BF::ambient, "ambient", isl, C, varying, {arg(F, U, "lightnum")}, geometry_pass | surface_only,
      "ambient light lightnum (black when out of range)");
  add(BF::diffuse, "diffuse", isl, C, varying, {}, geometry_pass | surface_only,
      "sum over direct lights of light color * max(0, N.L)");
  add(BF::diffuse, "diffuse", isl, C, varying, {arg(F, U, "lightnum")}, geometry_pass | surface_only,
      "diffuse contribution of light lightnum");
  add(BF::runDiffuse, "runDiffuse", isl, C, varying, {arg(C, P, "lvector")}, geometry_pass | surface_only,
      "diffuse contribution of the configured light from direction lvector");
  add(BF::specular, "specular", isl, C, varying, {arg(F, P, "e")}, geometry_pass | surface_only,
      "sum over direct lights of light color * (N.H)^e where N.L > 0");
  add(BF::specular, "specular", isl, C, varying, {arg(F, U, "lightnum"), arg(F, P, "e")}, geometry_pass | surface_only,
      "specular contribution of light lightnum");
  add(BF::runSpecular, "runSpecular", isl, C, varying, {arg(F, P, "e"), arg(C, P, "lvector")},
      geometry_pass | surface_only, "specular contribution of the configured light from direction lvector");

  // isl+ only.
  add(BF::texture, "texture", plus, C, varying, {arg(S, U, "texturename"), arg(C, V, "coordinates")}, builtin_none,
      "pixel texture: texture at s = coordinates.r, t = coordinates.g");
  for (BaseType base : {F, C}) {
    add(BF::mix, "mix", plus, base, join, {arg(base, V, "a"), arg(base, V, "b"), arg(base, V, "t")}, builtin_none,
        "a*(1-t) + b*t");
  }
  add(BF::dot, "dot", plus, F, join, {arg(C, V, "a"), arg(C, V, "b")}, builtin_none, "a.r*b.r + a.g*b.g + a.b*b.b");
  add(BF::length, "length", plus, F, join, {arg(C, V, "v")}, builtin_none, "sqrt(dot(v, v)) (rgb part)");
  add(BF::normalize, "normalize", plus, C, join, {arg(C, V, "v")}, builtin_none,
      "rgb divided by length(v), alpha kept");
  add(BF::noise, "noise", plus, F, join, {arg(C, V, "p")}, builtin_none,
      "improved Perlin noise at (p.r, p.g, p.b), in [-1, 1]");
  return table;
}

}  // namespace

std::string BuiltinSignature::signature_text() const {
  // A join-class result has the latest class of its arguments; "float" alone would hide that.
  std::string out = std::string(result_class == ResultClass::varying ? "varying " : "joined ") +
                    base_type_name(result_base) + " " + name + "(";
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const BuiltinParameter& parameter = parameters[i];
    out += (i ? "; " : "") + std::string(data_class_name(parameter.max_class)) + " " + base_type_name(parameter.base) +
           " " + parameter.name + (parameter.array ? "[]" : "");
  }
  return out + ")";
}

const std::vector<BuiltinSignature>& builtin_signatures() {
  static const std::vector<BuiltinSignature> table = make_table();
  return table;
}

std::vector<const BuiltinSignature*> builtin_overloads(std::string_view name, Dialect dialect) {
  std::vector<const BuiltinSignature*> found;
  for (const BuiltinSignature& signature : builtin_signatures()) {
    if (signature.name == name && (signature.dialect == Dialect::isl || dialect == Dialect::isl_plus)) {
      found.push_back(&signature);
    }
  }
  return found;
}

bool is_builtin_name(std::string_view name) { return !builtin_overloads(name, Dialect::isl_plus).empty(); }

namespace {

// The permutation of improved_noise: a Fisher-Yates shuffle of 0..255 driven by xorshift32 from seed
// 0x1505CADE (see README.md), computed once.
const std::array<int, 512>& noise_permutation() {
  static const std::array<int, 512> table = [] {
    std::array<int, 256> base{};
    for (int i = 0; i < 256; ++i) base[i] = i;
    std::uint32_t state = 0x1505CADEu;
    for (int i = 255; i > 0; --i) {
      state ^= state << 13;
      state ^= state >> 17;
      state ^= state << 5;
      int j = static_cast<int>(state % static_cast<std::uint32_t>(i + 1));
      std::swap(base[i], base[j]);
    }
    std::array<int, 512> doubled{};
    for (int i = 0; i < 512; ++i) doubled[i] = base[i & 255];
    return doubled;
  }();
  return table;
}

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerp(double t, double a, double b) { return a + t * (b - a); }

// The 12 gradients (±1, ±1, 0), (±1, 0, ±1), (0, ±1, ±1), chosen by the low 4 bits of the hash
// (16 cases, the last four repeating four of the twelve).
double gradient(int hash, double x, double y, double z) {
  int h = hash & 15;
  double u = h < 8 ? x : y;
  double v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

std::array<double, 16> multiply(const std::array<double, 16>& a, const std::array<double, 16>& b) {
  std::array<double, 16> result{};
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) {
      double sum = 0;
      for (int j = 0; j < 4; ++j) sum += a[i * 4 + j] * b[j * 4 + k];
      result[i * 4 + k] = sum;
    }
  }
  return result;
}

std::optional<std::array<double, 16>> invert(const std::array<double, 16>& m) {
  // Gauss-Jordan elimination with partial pivoting on [m | I].
  double work[4][8];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      work[i][j] = m[i * 4 + j];
      work[i][j + 4] = i == j ? 1 : 0;
    }
  }
  for (int column = 0; column < 4; ++column) {
    int pivot = column;
    for (int row = column + 1; row < 4; ++row) {
      if (std::fabs(work[row][column]) > std::fabs(work[pivot][column])) pivot = row;
    }
    if (work[pivot][column] == 0 || !std::isfinite(work[pivot][column])) return std::nullopt;
    if (pivot != column) std::swap(work[pivot], work[column]);
    double scale = work[column][column];
    for (double& x : work[column]) x /= scale;
    for (int row = 0; row < 4; ++row) {
      if (row == column) continue;
      double factor = work[row][column];
      for (int j = 0; j < 8; ++j) work[row][j] -= factor * work[column][j];
    }
  }
  std::array<double, 16> result{};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) result[i * 4 + j] = work[i][j + 4];
  }
  return result;
}

double apply_math(BuiltinFunction function, std::span<const double> x) {
  using BF = BuiltinFunction;
  switch (function) {
    case BF::abs: return std::fabs(x[0]);
    case BF::acos: return std::acos(x[0]);
    case BF::asin: return std::asin(x[0]);
    case BF::atan: return x.size() == 2 ? std::atan2(x[0], x[1]) : std::atan(x[0]);
    case BF::ceil: return std::ceil(x[0]);
    case BF::clamp: return std::min(std::max(x[0], x[1]), x[2]);
    case BF::cos: return std::cos(x[0]);
    case BF::exp: return std::exp(x[0]);
    case BF::floor: return std::floor(x[0]);
    case BF::log: return std::log(x[0]);
    case BF::max: return std::max(x[0], x[1]);
    case BF::min: return std::min(x[0], x[1]);
    case BF::mod: return x[0] - x[1] * std::floor(x[0] / x[1]);
    case BF::pow: return std::pow(x[0], x[1]);
    case BF::round: return std::round(x[0]);
    case BF::sign: return x[0] > 0 ? 1 : (x[0] < 0 ? -1 : 0);
    case BF::sin: return std::sin(x[0]);
    case BF::smoothstep: {
      if (x[2] < x[0]) return 0;
      if (x[2] >= x[1]) return 1;
      double t = (x[2] - x[0]) / (x[1] - x[0]);
      return t * t * (3 - 2 * t);
    }
    case BF::sqrt: return std::sqrt(x[0]);
    case BF::step: return x[1] < x[0] ? 0 : 1;
    case BF::tan: return std::tan(x[0]);
    case BF::mix: return x[0] * (1 - x[2]) + x[1] * x[2];
    default: break;
  }
  MPSHADE_UNREACHABLE("apply_math on a non-math built-in");
}

bool is_componentwise_math(BuiltinFunction function) {
  using BF = BuiltinFunction;
  switch (function) {
    case BF::abs:
    case BF::acos:
    case BF::asin:
    case BF::atan:
    case BF::ceil:
    case BF::clamp:
    case BF::cos:
    case BF::exp:
    case BF::floor:
    case BF::log:
    case BF::max:
    case BF::min:
    case BF::mod:
    case BF::pow:
    case BF::round:
    case BF::sign:
    case BF::sin:
    case BF::smoothstep:
    case BF::sqrt:
    case BF::step:
    case BF::tan:
    case BF::mix: return true;
    default: return false;
  }
}

// Catmull-Rom through n >= 4 control points; as in RenderMan, the first and last points only shape
// the ends, so the curve runs from c[1] (x = 0) to c[n-2] (x = 1) over n-3 segments.
std::optional<Value> catmull_rom(double x, const Value& points) {
  std::size_t n = points.elements.size();
  if (n < 4) return std::nullopt;
  double position = std::clamp(x, 0.0, 1.0) * static_cast<double>(n - 3);
  std::size_t segment = std::min(static_cast<std::size_t>(position), n - 4);
  double t = position - static_cast<double>(segment);
  Value result = points.elements[0];
  result.is_array = false;
  for (int channel = 0; channel < (points.base == BaseType::color ? 4 : 1); ++channel) {
    double p0 = points.elements[segment].numbers[channel], p1 = points.elements[segment + 1].numbers[channel];
    double p2 = points.elements[segment + 2].numbers[channel], p3 = points.elements[segment + 3].numbers[channel];
    result.numbers[channel] = 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t * t +
                                     (-p0 + 3 * p1 - 3 * p2 + p3) * t * t * t);
  }
  return result;
}

}  // namespace

double improved_noise(double x, double y, double z) {
  const std::array<int, 512>& p = noise_permutation();
  double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  int X = static_cast<int>(static_cast<long long>(fx) & 255), Y = static_cast<int>(static_cast<long long>(fy) & 255),
      Z = static_cast<int>(static_cast<long long>(fz) & 255);
  x -= fx, y -= fy, z -= fz;
  double u = fade(x), v = fade(y), w = fade(z);
  int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
  int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
  return lerp(w,
              lerp(v, lerp(u, gradient(p[AA], x, y, z), gradient(p[BA], x - 1, y, z)),
                   lerp(u, gradient(p[AB], x, y - 1, z), gradient(p[BB], x - 1, y - 1, z))),
              lerp(v, lerp(u, gradient(p[AA + 1], x, y, z - 1), gradient(p[BA + 1], x - 1, y, z - 1)),
                   lerp(u, gradient(p[AB + 1], x, y - 1, z - 1), gradient(p[BB + 1], x - 1, y - 1, z - 1))));
}

std::optional<Value> evaluate_builtin(const BuiltinSignature& signature, std::span<const Value> arguments) {
  using BF = BuiltinFunction;
  MPSHADE_ASSERT(arguments.size() == signature.parameters.size(), std::string("argument count for ") + signature.name);
  const BF function = signature.function;
  if (is_componentwise_math(function)) {
    int channels = signature.result_base == BaseType::color ? 4 : 1;
    Value result = arguments[0];
    result.base = signature.result_base;
    for (int channel = 0; channel < channels; ++channel) {
      double x[3] = {};
      for (std::size_t i = 0; i < arguments.size(); ++i) x[i] = arguments[i].numbers[channel];
      result.numbers[channel] = apply_math(function, std::span<const double>(x, arguments.size()));
    }
    return result;
  }
  auto number = [&](std::size_t i) { return arguments[i].numbers[0]; };
  Value matrix = Value::identity_matrix();
  switch (function) {
    case BF::inverse: {
      auto inverted = invert(arguments[0].numbers);
      if (!inverted) return std::nullopt;
      matrix.numbers = *inverted;
      return matrix;
    }
    case BF::perspective: {
      double half = number(0) * std::numbers::pi / 360.0;
      double cot = std::cos(half) / std::sin(half);
      matrix.numbers = {cot, 0, 0, 0, 0, cot, 0, 0, 0, 0, 1, 1, 0, 0, -2, 0};
      return matrix;
    }
    case BF::rotate: {
      double ax = number(0), ay = number(1), az = number(2), r = number(3);
      double length = std::sqrt(ax * ax + ay * ay + az * az);
      if (length == 0 || !std::isfinite(length)) return std::nullopt;
      ax /= length, ay /= length, az /= length;
      double c = std::cos(r), s = std::sin(r), t = 1 - c;
      // Rodrigues' rotation for column vectors, transposed: ISL points are row vectors (p' = p * M).
      double column_form[9] = {t * ax * ax + c,      t * ax * ay - s * az, t * ax * az + s * ay,
                               t * ax * ay + s * az, t * ay * ay + c,      t * ay * az - s * ax,
                               t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) matrix.numbers[i * 4 + j] = column_form[j * 3 + i];
      }
      return matrix;
    }
    case BF::scale:
      matrix.numbers[0] = number(0), matrix.numbers[5] = number(1), matrix.numbers[10] = number(2);
      return matrix;
    case BF::translate:
      matrix.numbers[12] = number(0), matrix.numbers[13] = number(1), matrix.numbers[14] = number(2);
      return matrix;
    case BF::spline: return catmull_rom(number(0), arguments[1]);
    case BF::color: return Value::of_color(number(0), number(1), number(2), number(3));
    case BF::matrix:
      for (int i = 0; i < 16; ++i) matrix.numbers[i] = number(i);
      return matrix;
    case BF::dot: {
      const auto& a = arguments[0].numbers;
      const auto& b = arguments[1].numbers;
      return Value::of_float(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    }
    case BF::length: {
      // hypot scales before squaring: √(x² + y² + z²) of 1e200 or 1e-200 components neither overflows nor
      // underflows (found by conformance/unit/lang/builtins_independent_test.cpp).
      const auto& a = arguments[0].numbers;
      return Value::of_float(std::hypot(a[0], a[1], a[2]));
    }
    case BF::normalize: {
      Value result = arguments[0];
      const auto& a = arguments[0].numbers;
      double length = std::hypot(a[0], a[1], a[2]);
      for (int i = 0; i < 3; ++i) result.numbers[i] = a[i] / length;
      return result;
    }
    case BF::noise: {
      const auto& a = arguments[0].numbers;
      return Value::of_float(improved_noise(a[0], a[1], a[2]));
    }
    default: return std::nullopt;  // texturing, lighting and framebuffer operations need a scene
  }
}

std::array<double, 16> multiply_matrices(const std::array<double, 16>& a, const std::array<double, 16>& b) {
  return multiply(a, b);
}

}  // namespace mpshade::lang
