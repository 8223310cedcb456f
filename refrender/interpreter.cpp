// The fp64 reference interpreter of the typed ISL syntax tree (see interpreter.h and README.md,
// "Interpreter"). Obviously correct first: every pixel runs the whole shader as a tree walk over
// lang::Value, uniform parts included; nothing is cached across pixels but resolved textures.
#include "refrender/interpreter.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "core/image/image_io.h"
#include "core/lang/ast_visitor.h"
#include "core/lang/builtins.h"
#include "core/scene/scene_settings.h"
#include "core/support/internal_error.h"
#include "refrender/lighting.h"
#include "refrender/sphere_map.h"
#include "refrender/texture_sampling.h"

namespace mpshade::reference {

namespace {

namespace ast = lang::ast;
using lang::BaseType;
using lang::BuiltinFunction;
using lang::Value;

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

int width_of(BaseType base) {
  switch (base) {
    case BaseType::float_:
    case BaseType::relation: return 1;
    case BaseType::color: return 4;
    case BaseType::matrix: return 16;
    default: return 0;
  }
}

// isl's clamp to [0,1]; NaN stays NaN (so that it is counted, never hidden by the clamp).
double clamp01(double x) {
  if (std::isnan(x)) return x;
  return x < 0 ? 0 : (x > 1 ? 1 : x);
}

Value nan_of(BaseType base) {
  Value value;
  value.base = base;
  value.numbers.fill(not_a_number);
  return value;
}

// a OP b for numbers of one base type (the checker's Convert nodes made the bases equal; a float
// meeting a color or matrix is converted here too, as convert_value does).
Value arithmetic(ast::BinaryOp op, Value a, Value b) {
  if (a.base != b.base) {
    if (a.base == BaseType::float_) a = lang::convert_value(a, b.base);
    if (b.base == BaseType::float_) b = lang::convert_value(b, a.base);
  }
  MPSHADE_ASSERT(a.base == b.base, "arithmetic on different base types");
  if (op == ast::BinaryOp::multiply && a.base == BaseType::matrix) {
    Value product = a;
    product.numbers = lang::multiply_matrices(a.numbers, b.numbers);
    return product;
  }
  Value result = a;
  for (int i = 0, n = width_of(a.base); i < n; ++i) {
    double x = a.numbers[i], y = b.numbers[i];
    switch (op) {
      case ast::BinaryOp::add: result.numbers[i] = x + y; break;
      case ast::BinaryOp::subtract: result.numbers[i] = x - y; break;
      case ast::BinaryOp::multiply: result.numbers[i] = x * y; break;
      case ast::BinaryOp::divide: result.numbers[i] = x / y; break;
      default: MPSHADE_UNREACHABLE("not an arithmetic operator");
    }
  }
  return result;
}

bool compare(ast::BinaryOp op, Value a, Value b) {
  if (a.base == BaseType::string || b.base == BaseType::string) {
    bool equal = a.text == b.text;
    return op == ast::BinaryOp::equal ? equal : !equal;
  }
  if (a.base != b.base) {
    if (a.base == BaseType::float_) a = lang::convert_value(a, b.base);
    if (b.base == BaseType::float_) b = lang::convert_value(b, a.base);
  }
  if (a.base == BaseType::float_) {
    double x = a.scalar(), y = b.scalar();
    switch (op) {
      case ast::BinaryOp::equal: return x == y;
      case ast::BinaryOp::not_equal: return x != y;
      case ast::BinaryOp::less: return x < y;
      case ast::BinaryOp::less_equal: return x <= y;
      case ast::BinaryOp::greater: return x > y;
      case ast::BinaryOp::greater_equal: return x >= y;
      default: break;
    }
    MPSHADE_UNREACHABLE("not a comparison");
  }
  // Colors and matrices: == when all elements are equal, != when any differs (spec V.F).
  bool all_equal = true;
  for (int i = 0, n = width_of(a.base); i < n; ++i) all_equal = all_equal && a.numbers[i] == b.numbers[i];
  MPSHADE_ASSERT(op == ast::BinaryOp::equal || op == ast::BinaryOp::not_equal, "ordering of colors or matrices");
  return op == ast::BinaryOp::equal ? all_equal : !all_equal;
}

ast::BinaryOp binary_of(ast::AssignOp op) {
  switch (op) {
    case ast::AssignOp::add: return ast::BinaryOp::add;
    case ast::AssignOp::subtract: return ast::BinaryOp::subtract;
    case ast::AssignOp::multiply: return ast::BinaryOp::multiply;
    case ast::AssignOp::divide: return ast::BinaryOp::divide;
    case ast::AssignOp::assign: break;
  }
  MPSHADE_UNREACHABLE("plain assignment has no operator");
}

Value colour_value(const Colour& c) { return Value::of_color(c[0], c[1], c[2], c[3]); }
Value lighting_value(const LightingResult& l) { return Value::of_color(l.r, l.g, l.b, l.a); }

// A light's ISL lightVector (spec XI) as a colour value, computed here from the light's placement and not by
// scene::light_vector_of (which the compile driver uses), so that the reference and the compiler do not share
// it: a distant light's shader space z axis, (0, 0, 1, 0) · shadermatrix, points toward the light; a point
// light's origin, (0, 0, 0, 1) · shadermatrix, is where it sits (row vectors, ISL's convention); an ambient
// light has none.
Value light_vector_value(const scene::Light& light) {
  if (light.kind == scene::LightKind::ambient) return Value::of_color(0, 0, 0, 0);
  const std::array<double, 4> axis =
      light.kind == scene::LightKind::point ? std::array<double, 4>{0, 0, 0, 1} : std::array<double, 4>{0, 0, 1, 0};
  std::array<double, 4> vector{};
  for (int column = 0; column < 4; ++column)
    for (int row = 0; row < 4; ++row)
      vector[static_cast<std::size_t>(column)] += axis[static_cast<std::size_t>(row)] * light.shadermatrix[row][column];
  return Value::of_color(vector[0], vector[1], vector[2], vector[3]);
}

bool is_light_kind(const ast::FunctionDef& function) {
  return function.shader && ast::is_light_shader(*function.shader);
}

// Calls `visit` on every direct child node of `node`.
template <typename Visit>
void for_each_child(const ast::Node& node, Visit&& visit) {
  auto expr = [&](const ast::ExprPtr& e) {
    if (e) visit(*e);
  };
  switch (node.kind) {
    case ast::NodeKind::ChannelMask: expr(static_cast<const ast::ChannelMask&>(node).base); break;
    case ast::NodeKind::Unary: expr(static_cast<const ast::Unary&>(node).operand); break;
    case ast::NodeKind::Binary:
      expr(static_cast<const ast::Binary&>(node).left);
      expr(static_cast<const ast::Binary&>(node).right);
      break;
    case ast::NodeKind::Index:
      expr(static_cast<const ast::Index&>(node).base);
      expr(static_cast<const ast::Index&>(node).index);
      break;
    case ast::NodeKind::Call:
      for (const auto& argument : static_cast<const ast::Call&>(node).arguments) expr(argument);
      break;
    case ast::NodeKind::Aggregate:
      for (const auto& element : static_cast<const ast::Aggregate&>(node).elements) expr(element);
      break;
    case ast::NodeKind::Convert: expr(static_cast<const ast::Convert&>(node).operand); break;
    case ast::NodeKind::Block:
      for (const auto& statement : static_cast<const ast::Block&>(node).statements) visit(*statement);
      break;
    case ast::NodeKind::Assign:
      for (const auto& target : static_cast<const ast::Assign&>(node).targets) expr(target);
      expr(static_cast<const ast::Assign&>(node).value);
      break;
    case ast::NodeKind::If: {
      const auto& s = static_cast<const ast::If&>(node);
      expr(s.condition);
      visit(*s.then_branch);
      if (s.else_branch) visit(*s.else_branch);
      break;
    }
    case ast::NodeKind::Repeat:
      expr(static_cast<const ast::Repeat&>(node).count);
      visit(*static_cast<const ast::Repeat&>(node).body);
      break;
    case ast::NodeKind::While:
      expr(static_cast<const ast::While&>(node).condition);
      visit(*static_cast<const ast::While&>(node).body);
      break;
    case ast::NodeKind::Return: expr(static_cast<const ast::Return&>(node).value); break;
    case ast::NodeKind::CallStmt: expr(static_cast<const ast::CallStmt&>(node).call); break;
    case ast::NodeKind::VarDecl: expr(static_cast<const ast::VarDecl&>(node).initializer); break;
    case ast::NodeKind::FunctionDef: {
      const auto& f = static_cast<const ast::FunctionDef&>(node);
      for (const auto& parameter : f.parameters) visit(*parameter);
      if (f.body) visit(*f.body);
      break;
    }
    case ast::NodeKind::Program:
      for (const auto& item : static_cast<const ast::Program&>(node).items) visit(*item);
      break;
    default: break;  // leaves
  }
}

// The value of a --param setting typed against the shader's declaration of that name.
Value parse_argument(const ast::VarDecl& formal, const scene::ParameterSetting& setting,
                     const std::string& shader_name) {
  const lang::Type& type = formal.symbol->type;
  std::string where = "--param '" + setting.name + "=" + setting.value + "': ";
  if (type.is_array())
    throw InterpreterError(where + "'" + setting.name + "' of shader '" + shader_name +
                           "' is an array, and array parameters are not visible to the application (spec XI)");
  if (type.base == BaseType::string) return Value::of_string(setting.value);
  auto numbers = [&](std::initializer_list<size_t> counts, const char* expected) -> std::vector<double> {
    for (size_t count : counts) {
      auto parsed = scene::parse_numbers(setting.value, count);
      if (auto* values = std::get_if<std::vector<double>>(&parsed)) return *values;
    }
    throw InterpreterError(where + "'" + setting.name + "' of shader '" + shader_name + "' is a " + type.to_string() +
                           ": expected " + expected);
  };
  switch (type.base) {
    case BaseType::float_: return Value::of_float(numbers({1}, "one number")[0]);
    case BaseType::color: {
      auto v = numbers({4, 1}, "R,G,B,A (four comma-separated numbers) or one number for all four");
      return v.size() == 1 ? Value::of_color(v[0], v[0], v[0], v[0]) : Value::of_color(v[0], v[1], v[2], v[3]);
    }
    case BaseType::matrix: {
      auto v = numbers({16, 1}, "16 comma-separated numbers (row-major) or one number for the diagonal");
      if (v.size() == 1) return lang::convert_value(Value::of_float(v[0]), BaseType::matrix);
      Value m = Value::identity_matrix();
      std::copy(v.begin(), v.end(), m.numbers.begin());
      return m;
    }
    default: break;
  }
  throw InterpreterError(where + "'" + setting.name + "' cannot be set");
}

// One shader with its bound arguments.
struct BoundShader {
  const lang::TypedProgram* program = nullptr;
  std::unordered_map<const ast::VarDecl*, Value> arguments;  // formals set by the scene
};

// The per-pixel geometric inputs.
struct PixelInputs {
  scene::Vec3 position;
  scene::Vec3 normal;
  double s = 0, t = 0;
  int x = 0, y = 0;
};

class Interpreter : public ast::ConstVisitor<Interpreter, Value> {
 public:
  Interpreter(const scene::Scene& scene, const scene::TextureResolver& resolve_texture)
      : scene_(scene),
        resolve_texture_(resolve_texture),
        world_to_view_(scene::view_matrix(scene.camera)),
        lights_(scene.lights) {
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      (scene.lights[i].kind == scene::LightKind::ambient ? ambient_lights_ : direct_lights_).push_back(i);
    }
  }

  long long while_bound_hits = 0;
  long long node_evaluations = 0;

  // Every node evaluated passes here: counted for the throughput figure (interpreter_benchmark).
  Value dispatch(const ast::Node& node) {
    ++node_evaluations;
    return ast::ConstVisitor<Interpreter, Value>::dispatch(node);
  }
  StatementObserver after_statement;  // empty: nobody observes

  // Runs the light shaders of the scene at one pixel: each light's colour becomes the FB its shader
  // leaves (intensity 1) and its placement the lightVector the shader leaves (README: "Light shaders").
  void run_light_shaders(const std::vector<std::optional<BoundShader>>& light_shaders, const PixelInputs& pixel,
                         const scene::SceneObject& object) {
    for (size_t i = 0; i < light_shaders.size(); ++i) {
      if (!light_shaders[i]) continue;
      const scene::Light& light = scene_.lights[i];
      Value start = Value::of_color(light.colour.x * light.intensity, light.colour.y * light.intensity,
                                    light.colour.z * light.intensity, 1);
      Value colour = run(*light_shaders[i], start, pixel, object, &light);
      scene::Light& lit = lights_[i];
      lit = light;
      lit.colour = {colour.numbers[0], colour.numbers[1], colour.numbers[2]};
      lit.intensity = 1;
      if (light.kind != scene::LightKind::ambient) {
        auto& row = lit.shadermatrix[light.kind == scene::LightKind::point ? 3 : 2];
        for (size_t k = 0; k < 4; ++k) row[k] = light_vector_.numbers[k];
      }
    }
  }

  // Runs one surface shader at one pixel; FB starts as `framebuffer`, the result is what the shader
  // leaves in FB (or returns).
  Value run_shader(const BoundShader& shader, const Value& framebuffer, const PixelInputs& pixel,
                   const scene::SceneObject& object) {
    return run(shader, framebuffer, pixel, object, nullptr);
  }

 private:
  // Runs a surface shader (light == nullptr) or the light shader of `light`.
  Value run(const BoundShader& shader, const Value& framebuffer, const PixelInputs& pixel,
            const scene::SceneObject& object, const scene::Light* light) {
    pixel_ = &pixel;
    object_ = &object;
    shader_ = &shader;
    running_light_shader_ = light != nullptr;
    dialect_ = shader.program->dialect;
    fb_ = framebuffer;
    steps_ = 0;
    returned_ = false;
    if (light) {
      // Spec XI: a light shader's shadermatrix is the light's; lightVector starts as shadermatrix[2]
      // (distant) or [3] (point); an ambient light has none.
      shadermatrix_ = Value::identity_matrix();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          shadermatrix_.numbers[static_cast<size_t>(r) * 4 + static_cast<size_t>(c)] = light->shadermatrix[r][c];
      light_vector_ =
          light->kind == scene::LightKind::ambient ? Value::of_color(0, 0, 0, 0) : light_vector_value(*light);
      configured_light_ = -1;
    } else {
      shadermatrix_ = Value::identity_matrix();  // a surface shader's: identity
      // Before any setupLight, lightVector and the configured light are those of setupLight(0).
      configured_light_ = direct_lights_.empty() ? -1 : static_cast<int>(direct_lights_.front());
      light_vector_ = configured_light_ >= 0 ? light_vector_value(lights_[static_cast<size_t>(configured_light_)])
                                             : Value::of_color(0, 0, 0, 0);
    }
    for (const auto& item : shader.program->ast->items) {
      if (item->kind == ast::NodeKind::VarDecl) dispatch(*item);
    }
    const ast::FunctionDef& function = *shader.program->shader;
    for (const auto& formal : function.parameters) {
      auto bound = shader.arguments.find(formal.get());
      if (bound != shader.arguments.end()) {
        slot(*formal->symbol) = bound->second;
      } else {
        dispatch(*formal);
      }
    }
    dispatch(*function.body);
    Value result = returned_ ? as_colour(return_value_) : fb_;
    if (dialect_ == lang::Dialect::isl) {
      for (int c = 0; c < 4; ++c) result.numbers[c] = clamp01(result.numbers[c]);
    }
    return result;
  }

 public:
  // ---- expressions ----
  Value visit(const ast::FloatLiteral& e) { return Value::of_float(e.value); }
  Value visit(const ast::StringLiteral& e) { return Value::of_string(e.value); }

  Value visit(const ast::VariableRef& e) {
    const ast::Symbol& symbol = *e.symbol;
    if (symbol.kind == ast::Symbol::Kind::predefined) return predefined(symbol.name);
    return slot(symbol);
  }

  Value visit(const ast::ChannelMask& e) { return dispatch(*e.base); }

  Value visit(const ast::Unary& e) {
    Value operand = dispatch(*e.operand);
    if (e.op == ast::UnaryOp::logical_not) return Value::of_relation(!operand.truth());
    for (int i = 0, n = width_of(operand.base); i < n; ++i) operand.numbers[i] = -operand.numbers[i];
    return operand;
  }

  Value visit(const ast::Binary& e) {
    if (e.op == ast::BinaryOp::logical_and) {
      return Value::of_relation(dispatch(*e.left).truth() && dispatch(*e.right).truth());
    }
    if (e.op == ast::BinaryOp::logical_or) {
      return Value::of_relation(dispatch(*e.left).truth() || dispatch(*e.right).truth());
    }
    Value left = dispatch(*e.left);
    Value right = dispatch(*e.right);
    if (ast::is_comparison(e.op)) return Value::of_relation(compare(e.op, left, right));
    return varying_result(e, arithmetic(e.op, std::move(left), std::move(right)));
  }

  // isl: "the primary varying data type is limited to the range [0,1]; results outside this range are
  // clamped" (spec, section I.B; and VII.A for varying colours). So every varying result — an arithmetic
  // result, a built-in's value such as diffuse() under lights summing to more than 1 — is clamped where it
  // is produced, not only when it is written to FB. isl+ never clamps.
  Value varying_result(const ast::Expr& e, Value value) const {
    if (dialect_ != lang::Dialect::isl || !e.type.is_varying() || value.is_array) return value;
    if (value.base != BaseType::color && value.base != BaseType::float_) return value;
    for (int i = 0, n = width_of(value.base); i < n; ++i) value.numbers[i] = clamp01(value.numbers[i]);
    return value;
  }

  Value visit(const ast::Index& e) {
    // um[i][j] is element floor(4i + j) of the matrix (spec V.A; lang README decision 15).
    if (e.base->kind == ast::NodeKind::Index) {
      const auto& inner = static_cast<const ast::Index&>(*e.base);
      if (inner.base->type.base == BaseType::matrix && !inner.base->type.is_array()) {
        Value matrix = dispatch(*inner.base);
        double element = std::floor(4 * dispatch(*inner.index).scalar() + dispatch(*e.index).scalar());
        if (!(element >= 0 && element < 16)) return nan_of(BaseType::float_);
        return Value::of_float(matrix.numbers[static_cast<size_t>(element)]);
      }
    }
    Value base = dispatch(*e.base);
    double index = std::floor(dispatch(*e.index).scalar());
    if (base.is_array) {
      if (!(index >= 0 && index < static_cast<double>(base.elements.size()))) return nan_of(base.base);
      return base.elements[static_cast<size_t>(index)];
    }
    if (base.base == BaseType::color) {
      if (!(index >= 0 && index < 4)) return nan_of(BaseType::float_);
      return Value::of_float(base.numbers[static_cast<size_t>(index)]);
    }
    MPSHADE_ASSERT(base.base == BaseType::matrix, "index into a " + std::string(lang::base_type_name(base.base)));
    if (!(index >= 0 && index < 4)) return nan_of(BaseType::color);
    size_t row = static_cast<size_t>(index) * 4;
    return Value::of_color(base.numbers[row], base.numbers[row + 1], base.numbers[row + 2], base.numbers[row + 3]);
  }

  Value visit(const ast::Call& e) {
    count_step();
    if (e.function) return call_function(*e.function, e.arguments);
    MPSHADE_ASSERT(e.builtin != nullptr, "call resolved to nothing: " + e.callee);
    std::vector<Value> arguments;
    arguments.reserve(e.arguments.size());
    for (const auto& argument : e.arguments) arguments.push_back(dispatch(*argument));
    return varying_result(e, call_builtin(*e.builtin, arguments));
  }

  Value visit(const ast::Aggregate& e) {
    if (e.type.is_array()) {
      Value array;
      array.base = e.type.base;
      array.is_array = true;
      for (const auto& element : e.elements) array.elements.push_back(dispatch(*element));
      return array;
    }
    Value value;
    value.base = e.type.base;
    for (size_t i = 0; i < e.elements.size() && i < 16; ++i) value.numbers[i] = dispatch(*e.elements[i]).scalar();
    return value;
  }

  Value visit(const ast::Convert& e) {
    Value value = dispatch(*e.operand);
    if (value.base != e.type.base) value = lang::convert_value(value, e.type.base);
    if (e.clamps) {
      for (int i = 0, n = width_of(value.base); i < n; ++i) value.numbers[i] = clamp01(value.numbers[i]);
    }
    return value;
  }

  Value visit(const ast::ErrorExpr&) { MPSHADE_UNREACHABLE("the interpreter met an error node"); }

  // ---- statements (their value is unused) ----
  Value visit(const ast::Block& s) {
    for (const auto& statement : s.statements) {
      if (returned_) break;
      dispatch(*statement);
    }
    return {};
  }

  Value visit(const ast::Assign& s) {
    count_step();
    Value value = dispatch(*s.value);
    for (auto target = s.targets.rbegin(); target != s.targets.rend(); ++target) assign(**target, s.op, value);
    observe(s);
    return {};
  }

  Value visit(const ast::If& s) {
    count_step();
    if (dispatch(*s.condition).truth()) {
      dispatch(*s.then_branch);
    } else if (s.else_branch) {
      dispatch(*s.else_branch);
    }
    return {};
  }

  Value visit(const ast::Repeat& s) {
    count_step();
    double count = std::floor(dispatch(*s.count).scalar());  // max(0, floor(n)); NaN runs 0 times
    for (double i = 0; i < count && !returned_; ++i) {
      count_step();
      dispatch(*s.body);
    }
    return {};
  }

  Value visit(const ast::While& s) {
    int iterations = 0;
    while (!returned_ && dispatch(*s.condition).truth()) {
      if (iterations == while_iteration_bound) {
        ++while_bound_hits;
        break;
      }
      ++iterations;
      count_step();
      dispatch(*s.body);
    }
    return {};
  }

  Value visit(const ast::Return& s) {
    return_value_ = dispatch(*s.value);
    returned_ = true;
    return {};
  }

  Value visit(const ast::CallStmt& s) {
    dispatch(*s.call);
    observe(s);
    return {};
  }

  void observe(const ast::Node& statement) {
    if (!after_statement || running_light_shader_) return;
    after_statement(pixel_->x, pixel_->y, static_cast<int>(statement.range.begin.line),
                    {fb_.numbers[0], fb_.numbers[1], fb_.numbers[2], fb_.numbers[3]});
  }

  Value visit(const ast::VarDecl& d) {
    count_step();
    slot(*d.symbol) = d.initializer ? dispatch(*d.initializer) : lang::zero_value(d.symbol->type);
    return {};
  }

  Value visit(const ast::FunctionDef&) { MPSHADE_UNREACHABLE("function definitions are not executed"); }
  Value visit(const ast::Program&) { MPSHADE_UNREACHABLE("programs are not executed"); }

 private:
  void count_step() {
    if (++steps_ > pixel_step_budget) {
      throw InterpreterError("shader '" + shader_->program->shader->name + "' did not finish at pixel (" +
                             std::to_string(pixel_->x) + ", " + std::to_string(pixel_->y) + ") after " +
                             std::to_string(pixel_step_budget) + " evaluation steps (a repeat count too large?)");
    }
  }

  Value& slot(const ast::Symbol& symbol) {
    auto found = slot_index_.find(&symbol);
    if (found == slot_index_.end()) {
      found = slot_index_.emplace(&symbol, slots_.size()).first;
      slots_.emplace_back(lang::zero_value(symbol.type));
    }
    return slots_[found->second];
  }

  Value predefined(const std::string& name) {
    if (name == "FB") return fb_;
    if (name == "lightVector") return light_vector_;
    if (name == "shadermatrix") return shadermatrix_;
    if (name == "pi") return Value::of_float(3.14159265358979323846);
    if (name == "numambientlights") return Value::of_float(static_cast<double>(ambient_lights_.size()));
    if (name == "numdirectlights") return Value::of_float(static_cast<double>(direct_lights_.size()));
    if (name == "frame") return Value::of_float(scene_.frame);
    if (name == "time") return Value::of_float(scene_.time());
    if (name == "objectmatrix") {
      Value m = Value::identity_matrix();
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          m.numbers[static_cast<size_t>(i) * 4 + static_cast<size_t>(j)] = object_->object_to_world[i][j];
      return m;
    }
    MPSHADE_UNREACHABLE("unknown predefined variable " + name);
  }

  static Value as_colour(const Value& value) {
    return value.base == BaseType::color ? value : lang::convert_value(value, BaseType::color);
  }

  // ---- assignment ----
  void write_framebuffer(unsigned mask, ast::AssignOp op, const Value& raw) {
    Value value = as_colour(raw);
    for (int c = 0; c < 4; ++c) {
      if (!(mask & (1u << c))) continue;
      double x = fb_.numbers[c], v = value.numbers[c], r = v;
      switch (op) {
        case ast::AssignOp::assign: r = v; break;
        case ast::AssignOp::add: r = x + v; break;
        case ast::AssignOp::subtract: r = x - v; break;
        case ast::AssignOp::multiply: r = x * v; break;
        case ast::AssignOp::divide: r = x / v; break;
      }
      fb_.numbers[c] = dialect_ == lang::Dialect::isl ? clamp01(r) : r;
    }
  }

  static Value combine(const Value& old, ast::AssignOp op, const Value& value) {
    if (op == ast::AssignOp::assign) {
      if (old.base != value.base && value.base == BaseType::float_ && !old.is_array)
        return lang::convert_value(value, old.base);
      return value;
    }
    return arithmetic(binary_of(op), old, value);
  }

  void assign(const ast::Expr& target, ast::AssignOp op, const Value& value) {
    if (target.kind == ast::NodeKind::ChannelMask) {
      write_framebuffer(static_cast<const ast::ChannelMask&>(target).mask, op, value);
      return;
    }
    if (target.kind == ast::NodeKind::VariableRef) {
      const ast::Symbol& symbol = *static_cast<const ast::VariableRef&>(target).symbol;
      if (symbol.kind == ast::Symbol::Kind::predefined) {
        if (symbol.name == "FB") {
          write_framebuffer(0xF, op, value);
        } else {
          MPSHADE_ASSERT(symbol.name == "lightVector", "assignment to predefined " + symbol.name);
          light_vector_ = combine(light_vector_, op, value);
        }
        return;
      }
      Value& variable = slot(symbol);
      variable = combine(variable, op, value);
      return;
    }
    MPSHADE_ASSERT(target.kind == ast::NodeKind::Index,
                   "assignment target of kind " + std::string(ast::node_kind_name(target.kind)));
    // Collect the index chain down to the variable: v[i], v[i][j], v[k][i][j].
    std::vector<double> indexes;
    const ast::Expr* root = &target;
    while (root->kind == ast::NodeKind::Index) {
      const auto& index = static_cast<const ast::Index&>(*root);
      indexes.push_back(dispatch(*index.index).scalar());
      root = index.base.get();
    }
    std::reverse(indexes.begin(), indexes.end());
    MPSHADE_ASSERT(root->kind == ast::NodeKind::VariableRef, "element assignment into a non-variable");
    Value* current = &slot(*static_cast<const ast::VariableRef&>(*root).symbol);
    size_t next = 0;
    if (current->is_array) {
      double k = std::floor(indexes[next++]);
      if (!(k >= 0 && k < static_cast<double>(current->elements.size()))) return;  // undefined: ignored
      current = &current->elements[static_cast<size_t>(k)];
    }
    if (next == indexes.size()) {
      *current = combine(*current, op, value);
      return;
    }
    size_t first = 0, count = 0;
    if (current->base == BaseType::color) {
      double k = std::floor(indexes[next]);
      if (!(k >= 0 && k < 4)) return;
      first = static_cast<size_t>(k), count = 1;
    } else if (current->base == BaseType::matrix && indexes.size() - next == 2) {
      double k = std::floor(4 * indexes[next] + indexes[next + 1]);
      if (!(k >= 0 && k < 16)) return;
      first = static_cast<size_t>(k), count = 1;
    } else {
      MPSHADE_ASSERT(current->base == BaseType::matrix, "element assignment into a non-color, non-matrix");
      double k = std::floor(indexes[next]);
      if (!(k >= 0 && k < 4)) return;
      first = static_cast<size_t>(k) * 4, count = 4;
    }
    Value old;
    old.base = count == 1 ? BaseType::float_ : BaseType::color;
    std::copy_n(current->numbers.begin() + static_cast<std::ptrdiff_t>(first), count, old.numbers.begin());
    Value updated = combine(old, op, value);
    if (count == 4) updated = as_colour(updated);
    std::copy_n(updated.numbers.begin(), count, current->numbers.begin() + static_cast<std::ptrdiff_t>(first));
  }

  // ---- user functions ----
  Value call_function(const ast::FunctionDef& function, const std::vector<ast::ExprPtr>& argument_nodes) {
    std::vector<Value> arguments;
    arguments.reserve(argument_nodes.size());
    for (const auto& argument : argument_nodes) arguments.push_back(dispatch(*argument));
    for (size_t i = 0; i < function.parameters.size(); ++i) {
      const ast::VarDecl& formal = *function.parameters[i];
      if (i < arguments.size()) {
        Value& variable = slot(*formal.symbol);
        variable = arguments[i];
        if (variable.base != formal.symbol->type.base && !variable.is_array)
          variable = lang::convert_value(variable, formal.symbol->type.base);
      } else {
        dispatch(formal);
      }
    }
    // The function sees the caller's FB and works on its own copy of it (README: "Interpreter").
    Value saved_fb = fb_;
    bool saved_returned = returned_;
    Value saved_return = std::move(return_value_);
    returned_ = false;
    dispatch(*function.body);
    Value result = returned_ ? return_value_ : fb_;
    fb_ = std::move(saved_fb);
    returned_ = saved_returned;
    return_value_ = std::move(saved_return);
    return result;
  }

  // ---- built-ins that need the scene ----
  const scene::TextureImage& named_texture(const std::string& name) {
    auto found = textures_.find(name);
    if (found != textures_.end()) return found->second;
    std::optional<scene::TextureImage> image;
    try {
      image = resolve_texture_(name);
    } catch (const image::ImageFileError& error) {
      throw InterpreterError(std::string("texture \"") + name + "\": " + error.what());
    }
    if (!image)
      throw InterpreterError(
          "shader '" + shader_->program->shader->name + "': unknown texture \"" + name +
          "\" (neither a built-in texture nor NAME.png, NAME.exr or NAME.tif in the texture folder)");
    return textures_.emplace(name, std::move(*image)).first->second;
  }

  // A uniform float or color array as a 1-D texture: n × 1 texels, bilinear, clamp-to-edge; a float
  // element v is the texel (v, v, v, 1).
  static scene::TextureImage array_texture(const Value& array) {
    scene::TextureImage image;
    image.name = "(array)";
    image.width = static_cast<int>(array.elements.size());
    image.height = 1;
    image.wrap = scene::TextureWrap::clamp_to_edge;
    image.filter = scene::TextureFilter::linear;
    for (const Value& element : array.elements) {
      if (array.base == BaseType::color) {
        image.texels.push_back({static_cast<float>(element.numbers[0]), static_cast<float>(element.numbers[1]),
                                static_cast<float>(element.numbers[2]), static_cast<float>(element.numbers[3])});
      } else {
        auto v = static_cast<float>(element.scalar());
        image.texels.push_back({v, v, v, 1});
      }
    }
    return image;
  }

  // Samples the map argument (a texture name, or an array as a 1-D texture at s) at (s, t).
  Value sample(const Value& map, double s, double t) {
    if (!std::isfinite(s) || !std::isfinite(t)) return nan_of(BaseType::color);
    if (map.is_array) {
      if (map.elements.empty()) return nan_of(BaseType::color);
      return colour_value(sample_texture(array_texture(map), s, 0.5));
    }
    return colour_value(sample_texture(named_texture(map.text), s, t));
  }

  // (x, y, z, w) · M divided by its last coordinate: the texture-matrix step of texture(), environment().
  static std::pair<double, double> projective(double x, double y, double z, double w, const Value& matrix) {
    const auto& m = matrix.numbers;
    double c[4];
    for (int k = 0; k < 4; ++k) c[k] = x * m[k] + y * m[4 + k] + z * m[8 + k] + w * m[12 + k];
    return {c[0] / c[3], c[1] / c[3]};
  }

  const scene::Light* light_at(const std::vector<size_t>& list, double number) const {
    double index = std::floor(number);
    if (!(index >= 0 && index < static_cast<double>(list.size()))) return nullptr;
    return &lights_[list[static_cast<size_t>(index)]];
  }

  void setup_light(double number) {
    const scene::Light* light = light_at(direct_lights_, number);
    if (!light) {
      configured_light_ = -1;
      return;
    }
    configured_light_ = static_cast<int>(light - lights_.data());
    light_vector_ = light_vector_value(*light);
  }

  // The configured light with its placement replaced by `vector` (a direction for a distant light, a
  // position for a point light), as runDiffuse and runSpecular take it.
  std::optional<scene::Light> configured_light_from(const Value& vector) const {
    if (configured_light_ < 0) return std::nullopt;
    scene::Light light = lights_[static_cast<size_t>(configured_light_)];
    auto& row = light.shadermatrix[light.kind == scene::LightKind::point ? 3 : 2];
    for (size_t k = 0; k < 4; ++k) row[k] = vector.numbers[k];
    return light;
  }

  static Value black() { return Value::of_color(0, 0, 0, 1); }

  Value run_diffuse(const Value& vector) {
    auto light = configured_light_from(vector);
    if (!light) return black();
    return lighting_value(diffuse_light({*light}, pixel_->position, pixel_->normal));
  }
  Value run_specular(double exponent, const Value& vector) {
    auto light = configured_light_from(vector);
    if (!light) return black();
    return lighting_value(specular_light({*light}, scene_.camera, pixel_->position, pixel_->normal, exponent));
  }

  Value call_builtin(const lang::BuiltinSignature& signature, const std::vector<Value>& arguments) {
    using BF = BuiltinFunction;
    switch (signature.function) {
      case BF::texture: {
        if (signature.parameters.size() == 2 && signature.parameters[1].base == BaseType::color) {
          return sample(arguments[0], arguments[1].numbers[0], arguments[1].numbers[1]);  // isl+ pixel texture
        }
        double s = pixel_->s, t = pixel_->t;
        if (arguments.size() >= 2) std::tie(s, t) = projective(s, t, 0, 1, arguments[1]);
        return sample(arguments[0], s, t);  // the texgen argument selects nothing here (README)
      }
      case BF::environment: {
        SphereMapCoordinates st =
            sphere_map_coordinates(scene_.camera, world_to_view_, pixel_->position, pixel_->normal);
        double s = st.s, t = st.t;
        if (arguments.size() >= 2) std::tie(s, t) = projective(s, t, 0, 1, arguments[1]);
        return sample(arguments[0], s, t);
      }
      case BF::project: {
        const scene::Vec3& p = pixel_->position;
        auto [s, t] = projective(p.x, p.y, p.z, 1, arguments.size() >= 2 ? arguments[1] : Value::identity_matrix());
        return sample(arguments[0], s, t);
      }
      case BF::transform: {
        const auto& m = arguments[0].numbers;
        Value result = Value::of_color(0, 0, 0, 0);
        for (int k = 0; k < 4; ++k) {
          double sum = 0;
          for (int j = 0; j < 4; ++j)
            sum += fb_.numbers[static_cast<size_t>(j)] * m[static_cast<size_t>(j) * 4 + static_cast<size_t>(k)];
          result.numbers[k] = sum;
        }
        return result;
      }
      case BF::lookup: return lookup(arguments[0]);
      case BF::blend: {
        Value v = as_colour(arguments[0]), result = v;
        for (int c = 0; c < 4; ++c) result.numbers[c] = fb_.numbers[c] * (1 - v.numbers[c]) + v.numbers[c];
        return result;
      }
      case BF::over: {
        Value v = as_colour(arguments[0]), result = v;
        double a = fb_.numbers[3];
        for (int c = 0; c < 4; ++c) result.numbers[c] = v.numbers[c] * (1 - a) + fb_.numbers[c] * a;
        return result;
      }
      case BF::under: {
        Value v = as_colour(arguments[0]), result = v;
        double a = v.numbers[3];
        for (int c = 0; c < 4; ++c) result.numbers[c] = fb_.numbers[c] * (1 - a) + v.numbers[c] * a;
        return result;
      }
      case BF::setupLight: {
        setup_light(arguments[0].scalar());
        if (configured_light_ < 0) return black();
        const scene::Light& light = lights_[static_cast<size_t>(configured_light_)];
        return Value::of_color(light.colour.x * light.intensity, light.colour.y * light.intensity,
                               light.colour.z * light.intensity, 1);
      }
      case BF::ambient: {
        if (arguments.empty()) return lighting_value(ambient_light(lights_));
        const scene::Light* light = light_at(ambient_lights_, arguments[0].scalar());
        return light ? lighting_value(ambient_light({*light})) : black();
      }
      case BF::diffuse: {
        if (arguments.empty()) return lighting_value(diffuse_light(lights_, pixel_->position, pixel_->normal));
        setup_light(arguments[0].scalar());  // diffuse(n) = setupLight(n); runDiffuse(lightVector)
        return configured_light_ < 0 ? black() : run_diffuse(light_vector_);
      }
      case BF::runDiffuse: return run_diffuse(arguments[0]);
      case BF::specular: {
        if (arguments.size() == 1)
          return lighting_value(
              specular_light(lights_, scene_.camera, pixel_->position, pixel_->normal, arguments[0].scalar()));
        setup_light(arguments[0].scalar());  // specular(n, e) = setupLight(n); runSpecular(e, lightVector)
        return configured_light_ < 0 ? black() : run_specular(arguments[1].scalar(), light_vector_);
      }
      case BF::runSpecular: return run_specular(arguments[0].scalar(), arguments[1]);
      default: break;
    }
    std::optional<Value> value = lang::evaluate_builtin(signature, arguments);
    // Undefined results (the inverse of a singular matrix, a spline with fewer than 4 points) are NaN.
    return value ? *value : nan_of(signature.result_base);
  }

  // lookup(lut): channel c of the result is table entry clamp(FB[c], 0, 1)·(n − 1), linearly
  // interpolated between the two nearest entries (GL's colour-table convention, README).
  Value lookup(const Value& table) {
    Value result = Value::of_color(0, 0, 0, 0);
    size_t n = table.elements.size();
    for (size_t c = 0; c < 4; ++c) {
      double x = fb_.numbers[c];
      if (std::isnan(x) || n == 0) {
        result.numbers[c] = not_a_number;
        continue;
      }
      double index = std::clamp(x, 0.0, 1.0) * static_cast<double>(n - 1);
      size_t i0 = std::min(static_cast<size_t>(index), n - 1), i1 = std::min(i0 + 1, n - 1);
      double f = index - static_cast<double>(i0);
      size_t channel = table.base == BaseType::color ? c : 0;
      double a = table.elements[i0].numbers[channel], b = table.elements[i1].numbers[channel];
      result.numbers[c] = f == 0 ? a : a * (1 - f) + b * f;
    }
    return result;
  }

  const scene::Scene& scene_;
  const scene::TextureResolver& resolve_texture_;
  scene::Matrix4 world_to_view_;
  std::vector<size_t> ambient_lights_, direct_lights_;  // indexes into scene.lights
  std::map<std::string, scene::TextureImage> textures_;
  // The scene's lights as the surface shaders see them at this pixel (light shaders' results applied).
  std::vector<scene::Light> lights_;
  Value shadermatrix_;

  std::unordered_map<const ast::Symbol*, size_t> slot_index_;
  std::vector<Value> slots_;

  // Per pixel and shader.
  const PixelInputs* pixel_ = nullptr;
  const scene::SceneObject* object_ = nullptr;
  const BoundShader* shader_ = nullptr;
  lang::Dialect dialect_ = lang::Dialect::isl;
  Value fb_;
  bool running_light_shader_ = false;
  Value light_vector_;
  int configured_light_ = -1;  // index into scene.lights of the light setupLight configured
  bool returned_ = false;
  Value return_value_;
  long long steps_ = 0;
};

BoundShader bind_one(const scene::Scene& scene, const lang::TypedProgram* program,
                     std::unordered_set<std::string>& used) {
  BoundShader shader{program, {}};
  for (const scene::ParameterSetting& setting : scene.parameters) {
    for (const auto& formal : program->shader->parameters) {
      if (formal->name != setting.name) continue;
      shader.arguments[formal.get()] = parse_argument(*formal, setting, program->shader->name);
      used.insert(setting.name);
    }
  }
  return shader;
}

struct BoundScene {
  std::vector<std::vector<BoundShader>> surfaces;
  std::vector<std::optional<BoundShader>> lights;  // per scene light
};

// Binds the scene's parameter settings to the shaders that declare them.
BoundScene bind_shaders(const scene::Scene& scene, const ObjectShaders& shaders, const LightShaders& light_shaders) {
  BoundScene result;
  std::vector<std::vector<BoundShader>>& bound = result.surfaces;
  bound.resize(shaders.size());
  std::unordered_set<std::string> used;
  MPSHADE_ASSERT(light_shaders.size() <= scene.lights.size(), "more light shaders than lights");
  result.lights.resize(scene.lights.size());
  for (size_t i = 0; i < light_shaders.size(); ++i) {
    const lang::TypedProgram* program = light_shaders[i];
    if (!program) continue;
    MPSHADE_ASSERT(program->shader != nullptr, "a light program without a shader");
    if (!is_light_kind(*program->shader))
      throw InterpreterError("'" + program->shader->name + "' is a " + ast::shader_kind_name(*program->shader->shader) +
                             " shader, not a light shader (ambientlight, distantlight or pointlight)");
    result.lights[i] = bind_one(scene, program, used);
  }
  for (size_t object = 0; object < shaders.size(); ++object) {
    for (const lang::TypedProgram* program : shaders[object]) {
      MPSHADE_ASSERT(program && program->shader, "a shader program without a shader");
      if (is_light_kind(*program->shader)) {
        throw InterpreterError("'" + program->shader->name + "' is a " +
                               ast::shader_kind_name(*program->shader->shader) +
                               " shader, not a surface shader: give light shaders with --light");
      }
      bound[object].push_back(bind_one(scene, program, used));
    }
  }
  for (const scene::ParameterSetting& setting : scene.parameters) {
    if (used.count(setting.name)) continue;
    std::string declared;
    auto list_formals = [&](const lang::TypedProgram* program) {
      if (!program) return;
      for (const auto& formal : program->shader->parameters) declared += (declared.empty() ? "" : ", ") + formal->name;
    };
    for (const auto& list : shaders)
      for (const lang::TypedProgram* program : list) list_formals(program);
    for (const lang::TypedProgram* program : light_shaders) list_formals(program);
    throw InterpreterError("--param '" + setting.name + "=" + setting.value + "': no shader declares a parameter '" +
                           setting.name + "' (" +
                           (declared.empty() ? "the shaders have none" : "declared: " + declared) + ")");
  }
  return result;
}

}  // namespace

image::Image Rendering::to_image() const {
  image::Image out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto& p = at(x, y);
      out.at(x, height - 1 - y) = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]),
                                   static_cast<float>(p[3])};
    }
  return out;
}

Rendering interpret(const scene::Scene& scene, const ObjectShaders& shaders, const gl::GBuffer& gbuffer,
                    const scene::TextureResolver& resolve_texture, const LightShaders& light_shaders) {
  return interpret(scene, shaders, widen_gbuffer(gbuffer), resolve_texture, light_shaders);
}

Rendering interpret(const scene::Scene& scene, const ObjectShaders& shaders, const SurfaceSamples& samples,
                    const scene::TextureResolver& resolve_texture, const LightShaders& light_shaders,
                    const StatementObserver& after_statement) {
  MPSHADE_ASSERT(shaders.size() <= scene.objects.size(), "more shader lists than scene objects");
  BoundScene bound_scene = bind_shaders(scene, shaders, light_shaders);
  const std::vector<std::vector<BoundShader>>& bound = bound_scene.surfaces;
  bool any_light_shader = false;
  for (const auto& light : bound_scene.lights) any_light_shader = any_light_shader || light.has_value();
  gl::AttributeSet needed;
  auto add_needed = [&](const lang::TypedProgram* program) {
    if (!program) return;
    gl::AttributeSet a = required_attributes(*program);
    needed.position |= a.position, needed.normal |= a.normal, needed.texcoord |= a.texcoord;
  };
  for (const auto& list : shaders)
    for (const lang::TypedProgram* program : list) add_needed(program);
  for (const lang::TypedProgram* program : light_shaders) add_needed(program);
  MPSHADE_ASSERT(!needed.position || samples.attributes.position, "the samples lack the positions the shaders read");
  MPSHADE_ASSERT(!needed.normal || samples.attributes.normal, "the samples lack the normals the shaders read");
  MPSHADE_ASSERT(!needed.texcoord || samples.attributes.texcoord, "the samples lack the texture coordinates");

  Rendering out;
  out.width = samples.width;
  out.height = samples.height;
  out.pixels.assign(static_cast<size_t>(samples.width) * static_cast<size_t>(samples.height), {0, 0, 0, 0});
  Interpreter interpreter(scene, resolve_texture);
  interpreter.after_statement = after_statement;
  PixelInputs pixel;
  for (int y = 0; y < samples.height; ++y)
    for (int x = 0; x < samples.width; ++x) {
      size_t p = samples.pixel(x, y);
      int object = samples.object_index[p];
      if (object < 0 || static_cast<size_t>(object) >= bound.size()) continue;
      pixel.x = x, pixel.y = y;
      if (samples.attributes.position) pixel.position = samples.position[p];
      if (samples.attributes.normal) pixel.normal = samples.normal[p];
      if (samples.attributes.texcoord) pixel.s = samples.texcoord[p][0], pixel.t = samples.texcoord[p][1];
      if (any_light_shader)
        interpreter.run_light_shaders(bound_scene.lights, pixel, scene.objects[static_cast<size_t>(object)]);
      Value fb = Value::of_color(0, 0, 0, 0);  // the background
      for (const BoundShader& shader : bound[static_cast<size_t>(object)]) {
        fb = interpreter.run_shader(shader, fb, pixel, scene.objects[static_cast<size_t>(object)]);
      }
      auto& result = out.pixels[p];
      bool nan = false, infinite = false;
      for (size_t c = 0; c < 4; ++c) {
        result[c] = fb.numbers[c];
        nan = nan || std::isnan(result[c]);
        infinite = infinite || std::isinf(result[c]);
      }
      if (nan) {
        ++out.nan_pixels;
      } else if (infinite) {
        ++out.infinite_pixels;
      }
    }
  out.while_bound_hits = interpreter.while_bound_hits;
  out.node_evaluations = interpreter.node_evaluations;
  return out;
}

gl::AttributeSet required_attributes(const lang::TypedProgram& program) {
  gl::AttributeSet needed;
  std::unordered_set<const ast::Node*> visited;
  std::function<void(const ast::Node&)> walk = [&](const ast::Node& node) {
    if (!visited.insert(&node).second) return;
    if (node.kind == ast::NodeKind::Call) {
      const auto& call = static_cast<const ast::Call&>(node);
      if (call.function) walk(*call.function);
      if (call.builtin) {
        using BF = BuiltinFunction;
        const lang::BuiltinSignature& signature = *call.builtin;
        switch (signature.function) {
          case BF::texture:
            // The isl+ pixel-texture form samples at computed coordinates, not the geometry's.
            if (!(signature.parameters.size() == 2 && signature.parameters[1].base == BaseType::color))
              needed.texcoord = true;
            break;
          case BF::project: needed.position = true; break;
          case BF::environment:
          case BF::diffuse:
          case BF::runDiffuse:
          case BF::specular:
          case BF::runSpecular:
            needed.position = true;
            needed.normal = true;
            break;
          default: break;
        }
      }
    }
    for_each_child(node, walk);
  };
  for (const auto& item : program.ast->items) {
    if (item->kind == ast::NodeKind::VarDecl) walk(*item);
  }
  if (program.shader) walk(*program.shader);
  return needed;
}

bool is_light_shader_program(const lang::TypedProgram& program) {
  return program.shader && is_light_kind(*program.shader);
}

}  // namespace mpshade::reference
