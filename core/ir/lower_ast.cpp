// Lowering of the typed AST to the IR by partial evaluation (see lower_ast.h).
#include "core/ir/lower_ast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "core/ir/shader_builder.h"
#include "core/lang/builtins.h"
#include "core/pass/user_table.h"
#include "core/support/internal_error.h"
#include "core/support/user_error.h"

namespace mpshade::ir {

namespace {

using namespace lang::ast;
using lang::BaseType;
using lang::BuiltinFunction;
using lang::DataClass;
using lang::Value;

// A user error at a source range: unwinds the lowering to lower_shader, which reports it.
struct LoweringFailure {
  lang::SourceRange range;
  std::string message;
};

[[noreturn]] void fail(const lang::SourceRange& range, std::string message) {
  throw LoweringFailure{range, std::move(message)};
}

// A uniform or parameter value. Uniform: `current` is the value. Parameter: `current` is its value at the
// lowering's parameter values and `compute` recomputes it from any parameter values (seed 002's symbolic
// parameter expressions, as closures over the already-lowered operands).
struct Operand {
  Value current;
  std::function<Value(const ParameterValues&)> compute;  // null for uniform values
  bool is_parameter() const { return static_cast<bool>(compute); }
  Value at(const ParameterValues& values) const { return compute ? compute(values) : current; }
};

Operand uniform(Value value) { return Operand{std::move(value), nullptr}; }

// Applies `f` to operands: a uniform result when every operand is uniform, else a parameter closure.
Operand lift(std::vector<Operand> operands, std::function<Value(const std::vector<Value>&)> f) {
  std::vector<Value> currents;
  bool parameter = false;
  for (const Operand& operand : operands) {
    currents.push_back(operand.current);
    parameter = parameter || operand.is_parameter();
  }
  Value current = f(currents);
  if (!parameter) return uniform(std::move(current));
  auto shared = std::make_shared<std::vector<Operand>>(std::move(operands));
  return Operand{std::move(current), [shared, f = std::move(f)](const ParameterValues& values) {
                   std::vector<Value> at;
                   for (const Operand& operand : *shared) at.push_back(operand.at(values));
                   return f(at);
                 }};
}

pass::Colour colour_of(const Value& value) {
  Value c = lang::convert_value(value, BaseType::color);
  return {c.numbers[0], c.numbers[1], c.numbers[2], c.numbers[3]};
}

pass::Colour clamped(pass::Colour c) {
  for (double& x : c) x = std::clamp(x, 0.0, 1.0);
  return c;
}

scene::Matrix4 matrix_of(const Value& value) {
  scene::Matrix4 m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m[i][j] = value.numbers[static_cast<std::size_t>(i) * 4 + static_cast<std::size_t>(j)];
  }
  return m;
}

// normalize() of a varying colour divides by max(length, this): the reciprocal table needs a domain without 0.
constexpr double shortest_normalized_length = 0.125;

pass::Comparison comparison_of(BinaryOp op, bool swapped) {
  switch (op) {
    case BinaryOp::less: return swapped ? pass::Comparison::greater : pass::Comparison::less;
    case BinaryOp::less_equal: return swapped ? pass::Comparison::greater_equal : pass::Comparison::less_equal;
    case BinaryOp::greater: return swapped ? pass::Comparison::less : pass::Comparison::greater;
    case BinaryOp::greater_equal: return swapped ? pass::Comparison::less_equal : pass::Comparison::greater_equal;
    case BinaryOp::equal: return pass::Comparison::equal;
    case BinaryOp::not_equal: return pass::Comparison::not_equal;
    default: MPSHADE_UNREACHABLE("not a comparison");
  }
}

class Lowerer {
 public:
  Lowerer(const lang::TypedProgram& program, const lang::SourceManager& sources, const LoweringInputs& inputs)
      : program_(program),
        sources_(sources),
        inputs_(inputs),
        builder_(program.dialect == lang::Dialect::isl, inputs.saved_one_pass_variables, inputs.drawable_in_one_pass),
        builder_clamps_(program.dialect == lang::Dialect::isl) {}

  LoweredShader run() {
    const FunctionDef* shader = program_.shader;
    if (!shader || !shader->body) fail(program_.ast->range, "the file defines no shader to compile");
    frames_.emplace_back();  // globals
    for (const auto& item : program_.ast->items) {
      if (item->kind == NodeKind::VarDecl) declare(static_cast<const VarDecl&>(*item));
    }
    frames_.emplace_back();
    for (const auto& parameter : shader->parameters) bind_shader_argument(*parameter);
    execute(*shader->body);
    frames_.pop_back();
    LoweredShader lowered;
    lowered.shader = builder_.finish();
    lowered.hidden_parameters = std::move(hidden_);
    lowered.parameters = parameters_;
    lowered.fixed_parameter_uses = std::move(fixed_uses_);
    lowered.statement_ranges = std::move(statement_ranges_);
    if (auto assigned = light_vector_assignments_.begin(); assigned != light_vector_assignments_.end())
      lowered.light_vector_assignment = *assigned;
    return lowered;
  }

 private:
  // ---------------------------------------------------------------- environment
  struct Binding {
    std::optional<Operand> value;  // uniform and parameter variables
    std::string varying_name;      // varying variables: the builder's variable name
    int varying_depth = 0;         // varying conditionals and loops open where it was declared
  };

  void bind_shader_argument(const VarDecl& parameter) {
    const lang::ast::Symbol* symbol = parameter.symbol;
    if (!symbol) return;
    const std::string& name = parameter.name;
    if (symbol->type.data_class == DataClass::uniform) {
      auto given = inputs_.uniforms.shader_arguments.find(name);
      if (given != inputs_.uniforms.shader_arguments.end()) {
        frames_.back()[symbol].value = uniform(lang::convert_value(given->second, symbol->type.base));
      } else if (parameter.initializer) {
        frames_.back()[symbol].value = evaluate(*parameter.initializer);
      }
      return;
    }
    // A parameter argument: read from the parameter values, its default when they do not set it.
    Value current;
    auto given = inputs_.parameters.find(name);
    if (given != inputs_.parameters.end()) {
      current = lang::convert_value(given->second, symbol->type.base);
    } else if (parameter.initializer) {
      current = evaluate(*parameter.initializer).current;
    } else {
      fail(parameter.range, "parameter '" + name + "' has no default and no value");
    }
    parameters_[name] = current;
    BaseType base = symbol->type.base;
    frames_.back()[symbol].value =
        Operand{current, [name, current, base](const ParameterValues& values) {
                  auto found = values.find(name);
                  return found == values.end() ? current : lang::convert_value(found->second, base);
                }};
  }

  Binding* slot(const lang::ast::Symbol* symbol) {
    auto local = frames_.back().find(symbol);
    if (local != frames_.back().end()) return &local->second;
    auto global = frames_.front().find(symbol);
    if (global != frames_.front().end()) return &global->second;
    return nullptr;
  }

  // A parameter value taken at its current value because the pass list depends on it.
  const Operand& fixed(const Operand& operand, const lang::SourceRange& range, const char* what) {
    if (operand.is_parameter()) {
      pass::SourceOrigin at = origin(range);
      std::string use = at.file + ":" + std::to_string(at.line) + ": " + what;
      if (std::find(fixed_uses_.begin(), fixed_uses_.end(), use) == fixed_uses_.end()) fixed_uses_.push_back(use);
    }
    return operand;
  }

  pass::SourceOrigin origin(const lang::SourceRange& range) {
    if (!range.valid()) return {};
    pass::SourceOrigin at{sources_.file(range.begin.file).path, static_cast<int>(range.begin.line)};
    statement_ranges_.emplace(std::pair{at.file, at.line}, range);
    return at;
  }

  void spend(const lang::SourceRange& range) {
    if (++statements_ > inputs_.statement_budget) {
      fail(range, "the shader unrolls to more than " + std::to_string(inputs_.statement_budget) +
                      " statements (repeat counts multiply); a multipass target would need at least that many passes");
    }
  }

  // ---------------------------------------------------------------- uniform and parameter values
  Operand predefined(const VariableRef& ref) {
    const auto& u = inputs_.uniforms;
    const std::string& name = ref.name;
    if (name == "pi") return uniform(Value::of_float(std::numbers::pi));
    if (name == "frame") return uniform(Value::of_float(u.frame.value_or(0)));
    if (name == "time") return uniform(Value::of_float(u.time.value_or(0)));
    if (name == "numambientlights") return uniform(Value::of_float(u.numambientlights.value_or(0)));
    if (name == "numdirectlights") return uniform(Value::of_float(u.numdirectlights.value_or(0)));
    if (name == "objectmatrix") {
      Value m = Value::identity_matrix();
      if (u.objectmatrix) m.numbers = *u.objectmatrix;
      return uniform(m);
    }
    if (name == "shadermatrix" || name == "lightVector") {
      if (auto assigned = predefined_values_.find(name); assigned != predefined_values_.end()) return assigned->second;
      Value fallback = name == "shadermatrix" ? Value::identity_matrix() : Value::of_color(0, 0, 1, 0);
      auto given = inputs_.parameters.find(name);
      Value current = given == inputs_.parameters.end() ? fallback : given->second;
      parameters_[name] = current;
      return Operand{current, [name, current](const ParameterValues& values) {
                       auto found = values.find(name);
                       return found == values.end() ? current : found->second;
                     }};
    }
    fail(ref.range, "'" + name + "' has no value at compile time");
  }

  Operand evaluate(const Expr& expr) {
    switch (expr.kind) {
      case NodeKind::FloatLiteral: return uniform(Value::of_float(static_cast<const FloatLiteral&>(expr).value));
      case NodeKind::StringLiteral: return uniform(Value::of_string(static_cast<const StringLiteral&>(expr).value));
      case NodeKind::VariableRef: {
        const auto& ref = static_cast<const VariableRef&>(expr);
        if (!ref.symbol) fail(ref.range, "unresolved name '" + ref.name + "'");
        if (ref.symbol->kind == lang::ast::Symbol::Kind::predefined) return predefined(ref);
        Binding* binding = slot(ref.symbol);
        if (!binding || !binding->value)
          fail(ref.range, "'" + ref.name + "' is used before it has a value (mpshade needs it at compile time)");
        return *binding->value;
      }
      case NodeKind::Unary: {
        const auto& unary = static_cast<const Unary&>(expr);
        UnaryOp op = unary.op;
        return lift({evaluate(*unary.operand)},
                    [op](const std::vector<Value>& v) { return lang::unary_value(op, v[0]); });
      }
      case NodeKind::Binary: {
        const auto& binary = static_cast<const Binary&>(expr);
        BinaryOp op = binary.op;
        return lift({evaluate(*binary.left), evaluate(*binary.right)},
                    [op](const std::vector<Value>& v) { return lang::binary_value(op, v[0], v[1]); });
      }
      case NodeKind::Index: return index(static_cast<const Index&>(expr));
      case NodeKind::Call: return call(static_cast<const Call&>(expr));
      case NodeKind::Aggregate: {
        const auto& list = static_cast<const Aggregate&>(expr);
        std::vector<Operand> elements;
        for (const ExprPtr& element : list.elements) elements.push_back(evaluate(*element));
        lang::Type type = list.type;
        return lift(std::move(elements), [type](const std::vector<Value>& v) {
          Value value;
          value.base = type.base;
          if (type.is_array()) {
            value.is_array = true;
            value.elements = v;
          } else {
            for (std::size_t i = 0; i < v.size() && i < 16; ++i) value.numbers[i] = v[i].numbers[0];
          }
          return value;
        });
      }
      case NodeKind::Convert: {
        // Also a uniform or parameter value converted to varying (then `clamps` applies: isl's [0, 1]).
        const auto& convert = static_cast<const Convert&>(expr);
        BaseType to = convert.type.base;
        bool clamps = convert.clamps;
        return lift({evaluate(*convert.operand)}, [to, clamps](const std::vector<Value>& v) {
          Value converted = lang::convert_value(v[0], to);
          if (clamps)
            for (double& x : converted.numbers) x = std::clamp(x, 0.0, 1.0);
          return converted;
        });
      }
      default:
        fail(expr.range, std::string("mpshade cannot evaluate a ") + node_kind_name(expr.kind) + " at compile time");
    }
  }

  static Value checked(std::variant<Value, std::string> result, const lang::SourceRange& range) {
    if (auto* problem = std::get_if<std::string>(&result)) fail(range, *problem);
    return std::get<Value>(std::move(result));
  }

  Operand index(const Index& index) {
    if (index.base->type.is_varying())
      fail(index.range, "a varying channel FB[ch] is only lowered as the left side of a relation");
    if (index.base->kind == NodeKind::Index) {
      const auto& inner = static_cast<const Index&>(*index.base);
      if (!inner.base->type.is_array() && inner.base->type.base == BaseType::matrix) {
        lang::SourceRange range = index.range;
        return lift({evaluate(*inner.base), evaluate(*inner.index), evaluate(*index.index)},
                    [range](const std::vector<Value>& v) {
                      return checked(lang::matrix_element_value(v[0], v[1].scalar(), v[2].scalar()), range);
                    });
      }
    }
    Operand at = evaluate(*index.index);
    if (at.is_parameter()) fail(index.index->range, "mpshade needs a uniform index here, not a parameter one");
    lang::SourceRange range = index.index->range;
    double i = at.current.scalar();
    return lift({evaluate(*index.base)},
                [range, i](const std::vector<Value>& v) { return checked(lang::index_value(v[0], i), range); });
  }

  Operand call(const Call& call) {
    if (call.function) {
      if (call.function->result.is_varying())
        fail(call.range, "a varying function's result is used as a uniform value");
      return call_function(*call.function, call);
    }
    if (!call.builtin) fail(call.range, "unresolved call to '" + call.callee + "'");
    if (call.builtin->result_class == lang::ResultClass::varying)
      fail(call.range, std::string(call.builtin->name) + "() is per pixel: it has no value at compile time");
    std::vector<Operand> arguments;
    for (const ExprPtr& argument : call.arguments) arguments.push_back(evaluate(*argument));
    const lang::BuiltinSignature* signature = call.builtin;
    lang::SourceRange range = call.range;
    return lift(std::move(arguments), [signature, range](const std::vector<Value>& v) {
      std::optional<Value> result = lang::evaluate_builtin(*signature, v);
      if (!result) fail(range, std::string(signature->name) + "() has no value for these arguments");
      return *result;
    });
  }

  // Inlines a user function: binds its formals, runs its body, and returns the value of its return
  // statement (uniform and parameter functions) — varying functions write FB through the builder.
  Operand call_function(const FunctionDef& function, const Call& call) {
    if (!function.body) fail(call.range, "function '" + function.name + "' has no body");
    if (frames_.size() > 200) fail(call.range, "function calls nested more than 200 deep");
    std::unordered_map<const lang::ast::Symbol*, Binding> frame;
    for (std::size_t i = 0; i < function.parameters.size(); ++i) {
      const VarDecl& formal = *function.parameters[i];
      Binding binding;
      if (i < call.arguments.size()) {
        binding.value = evaluate(*call.arguments[i]);
      } else if (formal.initializer) {
        binding.value = evaluate(*formal.initializer);
      }
      frame[formal.symbol] = std::move(binding);
    }
    frames_.push_back(std::move(frame));
    std::optional<Operand> returned;
    for (const StmtPtr& statement : function.body->statements) {
      if (statement->kind == NodeKind::Return) {
        const auto& ret = static_cast<const Return&>(*statement);
        if (ret.value && function.result.is_varying()) {
          lower_return_into_framebuffer(*ret.value, ret.range);
        } else if (ret.value) {
          returned = evaluate(*ret.value);
        }
      } else {
        execute(*statement);
      }
    }
    frames_.pop_back();
    if (function.result.is_varying()) return uniform(Value::of_float(0));
    if (!returned) fail(call.range, "function '" + function.name + "' returned no value");
    return *returned;
  }

  // ---------------------------------------------------------------- varying values
  int hidden_parameter(std::string description, const lang::SourceRange& range,
                       std::function<pass::Colour(const ParameterValues&)> compute) {
    int slot = builder_.add_hidden_parameter();
    MPSHADE_ASSERT(slot == static_cast<int>(hidden_.size()), "hidden parameter slots out of step");
    hidden_.push_back(HiddenParameter{std::move(description), origin(range), std::move(compute)});
    return slot;
  }

  // A uniform or parameter value drawn as a constant colour (clamped to [0, 1] in isl).
  NodeId constant_colour(const Operand& operand, bool clamps, const lang::SourceRange& range) {
    if (!operand.is_parameter()) {
      pass::Colour c = colour_of(operand.current);
      return builder_.constant(clamps ? clamped(c) : c);
    }
    auto compute = operand.compute;
    int slot = hidden_parameter(clamps ? "clamp(parameter colour)" : "parameter colour", range,
                                [compute, clamps](const ParameterValues& values) {
                                  pass::Colour c = colour_of(compute(values));
                                  return clamps ? clamped(c) : c;
                                });
    return builder_.parameter(slot);
  }

  std::string table_name(const Expr& expr) const {
    if (expr.kind == NodeKind::VariableRef) return static_cast<const VariableRef&>(expr).name;
    return "table";
  }

  int lookup_table(const Expr& table_expr) {
    Operand table = evaluate(table_expr);
    if (table.is_parameter())
      fail(table_expr.range, "mpshade builds lookup tables at compile time: the table must be uniform, not parameter");
    const Value& value = table.current;
    if (!value.is_array || value.elements.size() < 2)
      fail(table_expr.range,
           "a lookup table needs at least two entries (GL colour tables interpolate between entries)");
    pass::LookupTable lut;
    lut.function = std::string(pass::user_table_prefix) + table_name(table_expr);
    lut.size = static_cast<int>(value.elements.size());
    for (const Value& entry : value.elements) {
      pass::Colour c = colour_of(entry);
      for (std::size_t channel = 0; channel < 4; ++channel) lut.entries[channel].push_back(c[channel]);
    }
    // Tables with one function name but different contents must not merge: name them by content too.
    for (std::size_t i = 0; i < table_contents_.size(); ++i) {
      if (table_contents_[i].first == lut.function && table_contents_[i].second != lut.entries) {
        lut.function += " #" + std::to_string(i + 1);
      }
    }
    table_contents_.emplace_back(lut.function, lut.entries);
    return builder_.add_lookup_table(std::move(lut));
  }

  scene::Matrix4 matrix_argument(const Expr& expr) {
    return matrix_of(fixed(evaluate(expr), expr.range, "parameter matrix").current);
  }

  std::string string_argument(const Expr& expr) {
    Operand name = evaluate(expr);
    if (name.current.base != BaseType::string || name.current.is_array)
      fail(expr.range, "mpshade takes textures by name: a texture array is not lowered");
    return name.current.text;
  }

  NodeId varying_builtin(const Call& call) {
    const lang::BuiltinSignature& signature = *call.builtin;
    const auto& args = call.arguments;
    auto not_lowered = [&](const std::string& what, const std::string& note = "") -> NodeId {
      fail(call.range, what + " is not lowered by mpshade yet" + note);
    };
    switch (signature.function) {
      case BuiltinFunction::texture:
        if (args.size() == 2 && args[1]->type.is_varying())
          return builder_.dependent_read(varying(*args[1]), string_argument(*args[0]));
        if (args.size() == 3) return not_lowered("texture() with a texgen mode");
        return builder_.texture(string_argument(*args[0]),
                                args.size() == 2 ? matrix_argument(*args[1]) : scene::Matrix4::identity());
      case BuiltinFunction::project:
        return builder_.project(string_argument(*args[0]),
                                args.size() == 2 ? matrix_argument(*args[1]) : scene::Matrix4::identity());
      case BuiltinFunction::environment:
        if (args.size() == 2) return not_lowered("environment() with a coordinate matrix");
        return builder_.environment(string_argument(*args[0]));
      case BuiltinFunction::ambient:
        return lighting(call.range, pass::LightingTerm::ambient, 0,
                        args.empty() ? std::optional<int>() : light_number(*args[0]));
      case BuiltinFunction::diffuse:
        return lighting(call.range, pass::LightingTerm::diffuse, 0,
                        args.empty() ? std::optional<int>() : light_number(*args[0]));
      case BuiltinFunction::specular: {
        const Expr& exponent = *args[args.size() == 1 ? 0 : 1];
        double e = fixed(evaluate(exponent), exponent.range, "parameter specular exponent").current.scalar();
        return lighting(call.range, pass::LightingTerm::specular, e,
                        args.size() == 1 ? std::optional<int>() : light_number(*args[0]));
      }
      case BuiltinFunction::transform: {
        NodeId fb = builder_.framebuffer();
        return builder_.transform(fb, matrix_argument(*args[0]));
      }
      case BuiltinFunction::lookup: {
        int table = lookup_table(*args[0]);
        return builder_.lookup(builder_.framebuffer(), table);
      }
      case BuiltinFunction::blend:
      case BuiltinFunction::over:
      case BuiltinFunction::under: {
        NodeId fb = builder_.framebuffer();
        NodeId v = varying(*args[0]);
        if (signature.function == BuiltinFunction::blend) return builder_.blend(fb, v);
        if (signature.function == BuiltinFunction::over) return builder_.over(fb, v);
        return builder_.under(fb, v);
      }
      case BuiltinFunction::min:
      case BuiltinFunction::max: {
        if (args.size() != 2) return not_lowered(std::string(signature.name) + "() of more than two values");
        NodeId a = varying(*args[0]);
        NodeId b = varying(*args[1]);
        return signature.function == BuiltinFunction::min ? builder_.minimum(a, b) : builder_.maximum(a, b);
      }
      case BuiltinFunction::runDiffuse:
        require_configured_light_vector(call, *args[0]);
        return lighting(call.range, pass::LightingTerm::diffuse, 0, configured_light_);
      case BuiltinFunction::runSpecular: {
        require_configured_light_vector(call, *args[1]);
        double e = fixed(evaluate(*args[0]), args[0]->range, "parameter specular exponent").current.scalar();
        return lighting(call.range, pass::LightingTerm::specular, e, configured_light_);
      }
      case BuiltinFunction::setupLight:
        return not_lowered("the value of setupLight() (its light's colour)",
                           ": call setupLight(n) as a statement and light with runDiffuse(lightVector) or "
                           "runSpecular(e, lightVector), or use diffuse(n) and specular(n, e)");
      default: return varying_math(call);
    }
  }

  // ---------------------------------------------------------------- lights
  // The light a lightnum argument names: floor(n) (spec: lights are numbered from 0), also when no light has
  // that number, so that lighting() can give black for it.
  int light_number(const Expr& argument) {
    double n = fixed(evaluate(argument), argument.range, "parameter light number").current.scalar();
    // NaN and numbers far outside int's range name no light; -1 stands for all of them.
    if (!(n >= 0 && n < 1e6)) return -1;
    return static_cast<int>(std::floor(n));
  }

  // setupLight(n) as a statement: configures direct light n for runDiffuse and runSpecular (and sets
  // lightVector to its placement, which is all a surface shader can do with it here).
  void setup_light(const Call& call) {
    if (varying_depth_ > 0)
      fail(call.range,
           "setupLight() under a varying condition is not lowered by mpshade: the configured light would differ "
           "between pixels; call it before the varying if or while");
    configured_light_ = light_number(*call.arguments[0]);
  }

  // runDiffuse and runSpecular light along the vector setupLight() set: gl12's lighting pass computes the
  // light direction per fragment from the light's placement, so any other vector cannot be drawn.
  void require_configured_light_vector(const Call& call, const Expr& vector) {
    const Expr* inner = &vector;
    while (inner->kind == NodeKind::Convert) inner = static_cast<const Convert*>(inner)->operand.get();
    bool is_light_vector = inner->kind == NodeKind::VariableRef &&
                           static_cast<const VariableRef*>(inner)->name == "lightVector" &&
                           static_cast<const VariableRef*>(inner)->symbol &&
                           static_cast<const VariableRef*>(inner)->symbol->kind == Symbol::Kind::predefined;
    if (!is_light_vector)
      fail(vector.range, std::string(call.builtin->name) +
                             "() along a computed light vector is not lowered by mpshade: its lighting pass takes the "
                             "direction from the light configured by setupLight(); pass lightVector itself");
  }

  // The number of lights of `term`'s kind, when the scene is known.
  std::optional<double> light_count(pass::LightingTerm term) const {
    return term == pass::LightingTerm::ambient ? inputs_.uniforms.numambientlights : inputs_.uniforms.numdirectlights;
  }

  NodeId lighting_leaf(pass::LightingTerm term, double exponent, const pass::LightSelection& lights) {
    switch (term) {
      case pass::LightingTerm::ambient: return builder_.ambient(lights);
      case pass::LightingTerm::diffuse: return builder_.diffuse(lights);
      case pass::LightingTerm::specular: return builder_.specular(exponent, lights);
    }
    MPSHADE_UNREACHABLE("LightingTerm");
  }

  // ambient(), diffuse(), specular(e) over every light of the term's kind (number nullopt) or light `number`
  // alone (refrender/README.md, "Lighting"). Without light shaders that is one lighting leaf; a light with a
  // light shader contributes its own term (core/ir/README.md, "Light shaders").
  NodeId lighting(const lang::SourceRange& range, pass::LightingTerm term, double exponent, std::optional<int> number) {
    const Colour black{0, 0, 0, 1};
    std::optional<double> count = light_count(term);
    if (number && (*number < 0 || (count && *number >= *count))) return builder_.constant(black);
    bool ambient = term == pass::LightingTerm::ambient;
    std::vector<const ShadedLight*> shaded;
    for (const ShadedLight& light : inputs_.shaded_lights)
      if (light.ambient == ambient && (!number || light.number == *number)) shaded.push_back(&light);
    if (shaded.empty()) {
      pass::LightSelection all;
      if (number) all.lights = std::vector<int>{*number};
      return lighting_leaf(term, exponent, all);
    }
    MPSHADE_ASSERT(count.has_value(), "light shaders given without the scene's light counts");
    std::vector<int> plain;  // the lights summed at their own colour
    for (int i = 0; i < static_cast<int>(*count); ++i) {
      bool is_shaded = std::any_of(inputs_.shaded_lights.begin(), inputs_.shaded_lights.end(),
                                   [&](const ShadedLight& l) { return l.ambient == ambient && l.number == i; });
      if (!is_shaded && (!number || *number == i)) plain.push_back(i);
    }
    // Varying terms first, then what one pass draws, so that each sum is a blend onto the framebuffer.
    std::vector<NodeId> varying_terms, drawn_terms;
    for (const ShadedLight* light : shaded) {
      // isl clamps every varying value of the light shader and isl+ none: the light's colour must be
      // computed under the rules of the program it is drawn in.
      if (light->shader->shader.clamp_to_unit_range != builder_clamps_)
        fail(range,
             std::string("mpshade draws a light shader's colour inside the surface shader's passes, so both must "
                         "be in one dialect; this surface shader is ") +
                 (builder_clamps_ ? "isl" : "isl+") + " and the light shader of light " +
                 std::to_string(light->number) + " is not");
      pass::LightSelection one{std::vector<int>{light->number}, std::nullopt};
      const Shader& colour_shader = light->shader->shader;
      std::optional<NodeId> tree;
      if (!colour_shader.body.empty()) tree = std::get<FramebufferWrite>(colour_shader.body.front()).tree;
      if (!tree || colour_shader.expressions[*tree].kind == Kind::Constant) {
        // A uniform colour: the lighting pass draws the light in it (isl: clamped, as the light's result is).
        Colour c = tree ? colour_shader.expressions[*tree].colour : light->start;
        if (builder_clamps_)
          for (double& channel : c) channel = std::clamp(channel, 0.0, 1.0);
        one.colour = c;
        drawn_terms.push_back(lighting_leaf(term, exponent, one));
        continue;
      }
      NodeId colour =
          builder_.import_tree(colour_shader, *tree, light->start, light->shader->hidden_parameter_values());
      if (ambient) {
        varying_terms.push_back(colour);
      } else {
        one.colour = Colour{1, 1, 1, 1};
        varying_terms.push_back(builder_.multiply(colour, lighting_leaf(term, exponent, one)));
      }
    }
    if (!plain.empty()) drawn_terms.push_back(lighting_leaf(term, exponent, {plain, std::nullopt}));
    std::vector<NodeId> terms = varying_terms;
    terms.insert(terms.end(), drawn_terms.begin(), drawn_terms.end());
    NodeId sum = terms.front();
    for (std::size_t i = 1; i < terms.size(); ++i) sum = builder_.add(sum, terms[i]);
    // A lighting term's alpha is 1; a light shader's colour carries its own alpha, which the sum drops.
    if (!varying_terms.empty()) sum = builder_.masked(sum, builder_.constant(Colour{1, 1, 1, 1}), 0x8);
    return sum;
  }

  // isl+ math on varying colours (core/select/README.md, "isl+ math"): what blend arithmetic computes exactly
  // (abs, clamp, mix) is built from it; smooth functions of one varying argument become Function nodes, which
  // core/select computes through a lookup table over the argument's value range.
  NodeId varying_math(const Call& call) {
    const lang::BuiltinSignature& signature = *call.builtin;
    const auto& args = call.arguments;
    const std::string name = signature.name;
    switch (signature.function) {
      case BuiltinFunction::abs: {  // max(x, −x): two blends, exact
        NodeId negated = builder_.subtract(builder_.constant({0, 0, 0, 0}), varying(*args[0]));
        return builder_.maximum(varying(*args[0]), negated);
      }
      case BuiltinFunction::clamp:  // min(max(x, a), b), exact
        return builder_.minimum(builder_.maximum(varying(*args[0]), varying(*args[1])), varying(*args[2]));
      case BuiltinFunction::mix: {  // a·(1 − t) + b·t, exact
        NodeId one_minus_t = builder_.subtract(builder_.constant({1, 1, 1, 1}), varying(*args[2]));
        NodeId first = builder_.multiply(varying(*args[0]), one_minus_t);
        return builder_.add(first, builder_.multiply(varying(*args[1]), varying(*args[2])));
      }
      case BuiltinFunction::floor:
      case BuiltinFunction::ceil:
      case BuiltinFunction::round:
      case BuiltinFunction::sign:
      case BuiltinFunction::step:
      case BuiltinFunction::mod:
        fail(call.range,
             name +
                 "() of a varying value is not lowered by mpshade: it jumps, and a lookup table interpolates "
                 "linearly across a jump (an error up to the jump's height). Compare instead: "
                 "if (FB[0] > k) selects per pixel exactly");
      case BuiltinFunction::sqrt:
      case BuiltinFunction::exp:
      case BuiltinFunction::log:
      case BuiltinFunction::sin:
      case BuiltinFunction::cos:
      case BuiltinFunction::tan:
      case BuiltinFunction::asin:
      case BuiltinFunction::acos:
      case BuiltinFunction::atan:
      case BuiltinFunction::pow:
      case BuiltinFunction::smoothstep: break;  // per channel and smooth: a table
      case BuiltinFunction::dot: return dot_product(varying(*args[0]), varying(*args[1]), false);
      case BuiltinFunction::length: return length_of(*args[0], false);
      case BuiltinFunction::normalize: return normalized(*args[0]);
      default:
        // noise mixes the channels through its lattice: neither a per-channel table nor a colour matrix has it.
        fail(call.range, name +
                             "() of a varying value is not lowered by mpshade yet: it combines channels in a way "
                             "neither a lookup table (one channel at a time) nor a colour matrix computes; mpshade "
                             "lowers dot, length and normalize of varying colours");
    }
    // One argument varies per pixel; the others are fixed into the table.
    std::vector<std::size_t> per_pixel;
    for (std::size_t i = 0; i < args.size(); ++i)
      if (depends_on_pixel(*args[i])) per_pixel.push_back(i);
    if (per_pixel.size() != 1)
      fail(call.range, name + "() is computed by mpshade through a lookup table of one varying argument; here " +
                           std::to_string(per_pixel.size()) + " arguments vary per pixel");
    const std::size_t varying_argument = per_pixel.front();
    std::vector<Value> fixed_arguments;
    std::string text = name + "(";
    for (std::size_t i = 0; i < args.size(); ++i) {
      Value value = Value::of_color(0, 0, 0, 0);
      if (i != varying_argument) {
        value = lang::convert_value(
            fixed(evaluate(*args[i]), args[i]->range, "parameter argument of a math table").current, BaseType::color);
      }
      fixed_arguments.push_back(value);
      text += (i ? ", " : "") + (i == varying_argument ? std::string("x") : colour_text(value));
    }
    text += ")";
    const lang::BuiltinSignature* table_signature = &signature;
    // A varying float is a colour whose four channels hold it: the float built-in computes channel 0 only.
    const bool on_floats = signature.result_base != BaseType::color;
    ChannelFunction f{text, [table_signature, fixed_arguments, varying_argument, on_floats](int channel, double x) {
                        std::vector<Value> arguments = fixed_arguments;
                        arguments[varying_argument] = Value::of_color(x, x, x, x);
                        std::optional<Value> result = lang::evaluate_builtin(*table_signature, arguments);
                        MPSHADE_ASSERT(result.has_value(), "a math built-in without a value");
                        return result->numbers[on_floats ? 0 : static_cast<std::size_t>(channel)];
                      }};
    return builder_.function(varying(*args[varying_argument]), std::move(f));
  }

  // "2.2" for a colour whose channels agree, else "(1 2 3 4)": how a fixed argument reads in a table's name.
  static std::string colour_text(const Value& value) {
    auto number = [](double x) {
      char text[32];
      std::snprintf(text, sizeof text, "%.9g", x);
      return std::string(text);
    };
    const auto& n = value.numbers;
    if (n[0] == n[1] && n[1] == n[2] && n[2] == n[3]) return number(n[0]);
    return "(" + number(n[0]) + " " + number(n[1]) + " " + number(n[2]) + " " + number(n[3]) + ")";
  }

  // dot(a, b) = a.r·b.r + a.g·b.g + a.b·b.b (rgb only, as lang::evaluate_builtin): one multiply blend, then one
  // colour matrix whose first three rows are ones sums the channels into every column, which is how a varying
  // float is held (all four channels equal). alpha_one: alpha is 1 instead, for a divisor that must keep alpha.
  NodeId dot_product(NodeId a, NodeId b, bool alpha_one) {
    scene::Matrix4 sum{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) sum[i][j] = (alpha_one && j == 3) ? 0 : 1;
    sum[3] = {0, 0, 0, 0};
    return builder_.transform(builder_.multiply(a, b), sum, {0, 0, 0, alpha_one ? 1.0 : 0.0});
  }

  // length(v) = sqrt(dot(v, v)): the sum of squares (each square a product of two copies of one tree, which the
  // range analysis knows is ≥ 0) through the sqrt table. at_least: the sum of squares is raised to that first.
  NodeId length_of(const Expr& v, bool alpha_one, double at_least = 0) {
    NodeId squares = dot_product(varying(v), varying(v), alpha_one);
    if (at_least > 0) squares = builder_.maximum(squares, builder_.constant({at_least, at_least, at_least, 1}));
    const lang::BuiltinSignature* sqrt_signature = nullptr;
    for (const lang::BuiltinSignature* overload : lang::builtin_overloads("sqrt", lang::Dialect::isl_plus))
      if (overload->result_base == BaseType::float_) sqrt_signature = overload;
    MPSHADE_ASSERT(sqrt_signature != nullptr, "the built-in table has sqrt(float)");
    ChannelFunction f{"sqrt(x)", [sqrt_signature](int, double x) {
                        const Value argument = Value::of_float(x);
                        std::optional<Value> result = lang::evaluate_builtin(*sqrt_signature, {&argument, 1});
                        MPSHADE_ASSERT(result.has_value(), "sqrt without a value");
                        return result->numbers[0];
                      }};
    return builder_.function(squares, std::move(f));
  }

  // normalize(v) = v.rgb / length(v), alpha kept: a Divide by the length with alpha 1. The sum of squares is
  // raised to 2^-6 first (a length of at least 1/8) so the reciprocal table has a finite domain: vectors
  // shorter than 1/8 come out as 8·v instead (the reference divides by their length; at 0 it has no value).
  NodeId normalized(const Expr& v) {
    NodeId length = length_of(v, true, shortest_normalized_length * shortest_normalized_length);
    return builder_.divide(varying(v), length);
  }

  // A varying float read from channel k of a varying colour: a colour matrix copies channel k into all four.
  NodeId channel_of(NodeId colour, int k) {
    scene::Matrix4 replicate{};
    for (int j = 0; j < 4; ++j) replicate[k][j] = 1;
    return builder_.transform(colour, replicate);
  }

  // Whether an expression reads a per-pixel value (FB, a varying variable, a per-pixel built-in). A
  // varying-typed expression that does not (isl+: color(.1, .1, .1, 1) converted argument by argument) is
  // one uniform or parameter colour.
  static bool depends_on_pixel(const Expr& expr) {
    switch (expr.kind) {
      case NodeKind::VariableRef: return expr.type.is_varying();
      case NodeKind::Unary: return depends_on_pixel(*static_cast<const Unary&>(expr).operand);
      case NodeKind::Binary: {
        const auto& binary = static_cast<const Binary&>(expr);
        return depends_on_pixel(*binary.left) || depends_on_pixel(*binary.right);
      }
      case NodeKind::Index: {
        const auto& index = static_cast<const Index&>(expr);
        return depends_on_pixel(*index.base) || depends_on_pixel(*index.index);
      }
      case NodeKind::Call: {
        const auto& call = static_cast<const Call&>(expr);
        if (call.function) return call.function->result.is_varying();
        if (!call.builtin || call.builtin->result_class == lang::ResultClass::varying) return true;
        return std::any_of(call.arguments.begin(), call.arguments.end(),
                           [](const ExprPtr& argument) { return depends_on_pixel(*argument); });
      }
      case NodeKind::Aggregate: {
        const auto& list = static_cast<const Aggregate&>(expr);
        return std::any_of(list.elements.begin(), list.elements.end(),
                           [](const ExprPtr& element) { return depends_on_pixel(*element); });
      }
      case NodeKind::Convert: return depends_on_pixel(*static_cast<const Convert&>(expr).operand);
      default: return false;
    }
  }

  // The tree of a varying expression (reads FB's current value where the expression names FB).
  NodeId varying(const Expr& expr) {
    if (!depends_on_pixel(expr)) {
      if (expr.type.base != BaseType::color && expr.type.base != BaseType::float_)
        fail(expr.range, "mpshade draws only colour values");
      // Convert nodes inside apply isl's clamp; saying it again at the top names the hidden slot (idempotent).
      bool clamps = expr.kind == NodeKind::Convert && static_cast<const Convert&>(expr).clamps;
      return constant_colour(evaluate(expr), clamps, expr.range);
    }
    switch (expr.kind) {
      case NodeKind::VariableRef: {
        const auto& ref = static_cast<const VariableRef&>(expr);
        if (ref.name == "FB" && ref.symbol && ref.symbol->kind == lang::ast::Symbol::Kind::predefined)
          return builder_.framebuffer();
        Binding* binding = ref.symbol ? slot(ref.symbol) : nullptr;
        if (!binding || binding->varying_name.empty() || !saved_.count(binding->varying_name))
          fail(ref.range, "varying variable '" + ref.name + "' is read before it is assigned");
        return builder_.variable(binding->varying_name);
      }
      case NodeKind::Convert: {
        const auto& convert = static_cast<const Convert&>(expr);
        if (convert.operand->type.is_varying()) {
          // A varying float is already a colour with the value in every channel, which is what converting a
          // float to a colour means (lang::convert_value), so a float → colour conversion is the value itself.
          bool float_or_colour =
              convert.operand->type.base == BaseType::color ||
              (convert.operand->type.base == BaseType::float_ && convert.type.base == BaseType::color);
          if (!float_or_colour || (convert.type.base != BaseType::color && convert.type.base != BaseType::float_))
            fail(expr.range, "mpshade converts varying values only between float and color");
          return varying(*convert.operand);
        }
        return constant_colour(evaluate(*convert.operand), convert.clamps, expr.range);
      }
      case NodeKind::Call: {
        const auto& call = static_cast<const Call&>(expr);
        if (call.function) fail(call.range, "mpshade lowers a varying function call only as FB = f(...)");
        return varying_builtin(call);
      }
      case NodeKind::Binary: {
        const auto& binary = static_cast<const Binary&>(expr);
        switch (binary.op) {
          case BinaryOp::add: return builder_.add(varying(*binary.left), varying(*binary.right));
          case BinaryOp::subtract: return builder_.subtract(varying(*binary.left), varying(*binary.right));
          case BinaryOp::multiply: return builder_.multiply(varying(*binary.left), varying(*binary.right));
          case BinaryOp::divide: {
            NodeId left = varying(*binary.left);
            if (depends_on_pixel(*binary.right)) return builder_.divide(left, varying(*binary.right));
            return builder_.multiply(left, reciprocal(*binary.right));
          }
          default: fail(expr.range, "a relation is not a value");
        }
      }
      case NodeKind::Unary: {
        const auto& unary = static_cast<const Unary&>(expr);
        NodeId zero = builder_.constant({0, 0, 0, 0});
        return builder_.subtract(zero, varying(*unary.operand));
      }
      case NodeKind::Index: {  // c[k]: channel k of a varying colour, as a varying float
        const auto& index = static_cast<const Index&>(expr);
        return channel_of(varying(*index.base), uniform_channel(*index.index));
      }
      default: fail(expr.range, std::string("mpshade does not lower a varying ") + node_kind_name(expr.kind) + " yet");
    }
  }

  // The channel index of c[k] (floor(k), 0 red … 3 alpha): uniform, since gl12 picks the channel at compile time.
  int uniform_channel(const Expr& index) {
    Operand channel = evaluate(index);
    if (channel.is_parameter() || depends_on_pixel(index))
      fail(index.range, "mpshade reads a varying colour's channel only at a uniform index (0 red … 3 alpha)");
    double ch = std::floor(channel.current.scalar());
    if (!(ch >= 0 && ch <= 3))
      fail(index.range, "framebuffer channel index " + channel.current.to_string() + " is not 0 to 3");
    return static_cast<int>(ch);
  }

  // 1 / x of a uniform or parameter divisor as a colour (a per-pixel divisor is a Divide node instead).
  NodeId reciprocal(const Expr& divisor) {
    const Expr* inner = &divisor;
    if (inner->kind == NodeKind::Convert && !static_cast<const Convert*>(inner)->operand->type.is_varying())
      inner = static_cast<const Convert*>(inner)->operand.get();
    MPSHADE_ASSERT(!depends_on_pixel(*inner), "a per-pixel divisor is lowered as a Divide node");
    Operand one_over = lift({evaluate(*inner)}, [](const std::vector<Value>& v) {
      Value c = lang::convert_value(v[0], BaseType::color);
      for (std::size_t i = 0; i < 4; ++i) c.numbers[i] = 1 / c.numbers[i];
      return c;
    });
    return constant_colour(one_over, false, divisor.range);
  }

  // ---------------------------------------------------------------- statements
  void declare(const VarDecl& declaration) {
    if (!declaration.symbol) return;
    Binding& binding = frames_.back()[declaration.symbol];
    binding = Binding{};
    binding.varying_depth = varying_depth_;
    if (declaration.symbol->type.is_varying()) {
      binding.varying_name = declaration.name + "#" + std::to_string(++varying_count_);
      if (declaration.initializer) {
        spend(declaration.range);
        assign_varying_variable(binding.varying_name, *declaration.initializer, declaration.range);
      }
      return;
    }
    if (declaration.initializer) binding.value = evaluate(*declaration.initializer);
  }

  void assign_varying_variable(const std::string& name, const Expr& value, const lang::SourceRange& range) {
    const Expr* inner = &value;
    while (inner->kind == NodeKind::Convert && static_cast<const Convert*>(inner)->operand->type.is_varying())
      inner = static_cast<const Convert*>(inner)->operand.get();
    bool is_fb = inner->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(inner)->name == "FB";
    if (is_fb) {
      builder_.save_framebuffer(name, origin(range));
      saved_.insert(name);
      return;
    }
    compute_into_variable(
        name, [&] { return varying(value); }, range);
  }

  // isl+: v = tree. Keep FB, compute the tree in FB, save it as v, put FB back. The tree is built after FB is
  // kept, so an FB it reads is still FB's value.
  void compute_into_variable(const std::string& name, const std::function<NodeId()>& tree,
                             const lang::SourceRange& range) {
    std::string keep = keep_framebuffer(range);
    builder_.assign_framebuffer(tree(), origin(range));
    builder_.save_framebuffer(name, origin(range));
    builder_.assign_framebuffer(builder_.variable(keep), origin(range));
    saved_.insert(name);
  }

  // Saves FB in a fresh temporary variable and returns its name.
  std::string keep_framebuffer(const lang::SourceRange& range) {
    std::string keep = "FB#" + std::to_string(++varying_count_);
    builder_.save_framebuffer(keep, origin(range));
    saved_.insert(keep);
    return keep;
  }

  // v op= e on a varying variable (isl+): v = v op e. (Channel masks v.C apply to FB only: the checker says so.)
  void update_varying_variable(const Binding& binding, const Assign& assign) {
    const std::string& name = binding.varying_name;
    if (!saved_.count(name))
      fail(assign.range, "varying variable is updated (" + std::string(lang::ast::assign_op_spelling(assign.op)) +
                             ") before it is assigned");
    compute_into_variable(
        name, [&] { return combined(builder_.variable(name), assign.op, *assign.value); }, assign.range);
  }

  // `old op value` for op= (a uniform or parameter divisor is a multiplication by its reciprocal).
  NodeId combined(NodeId old, AssignOp op, const Expr& value) {
    switch (op) {
      case AssignOp::add: return builder_.add(old, varying(value));
      case AssignOp::subtract: return builder_.subtract(old, varying(value));
      case AssignOp::multiply: return builder_.multiply(old, varying(value));
      case AssignOp::divide:
        return depends_on_pixel(value) ? builder_.divide(old, varying(value))
                                       : builder_.multiply(old, reciprocal(value));
      case AssignOp::assign: break;
    }
    MPSHADE_UNREACHABLE("an assignment that combines");
  }

  void execute(const Stmt& statement) {
    switch (statement.kind) {
      case NodeKind::Block:
        for (const StmtPtr& inner : static_cast<const Block&>(statement).statements) execute(*inner);
        return;
      case NodeKind::VarDecl: return declare(static_cast<const VarDecl&>(statement));
      case NodeKind::Assign: spend(statement.range); return assign(static_cast<const Assign&>(statement));
      case NodeKind::If: return lower_if(static_cast<const If&>(statement));
      case NodeKind::Repeat: {
        const auto& loop = static_cast<const Repeat&>(statement);
        if (loop.count->type.is_varying()) fail(loop.count->range, "mpshade does not lower a varying repeat count yet");
        double times = std::max(
            0.0,
            std::floor(fixed(evaluate(*loop.count), loop.count->range, "parameter repeat count").current.scalar()));
        if (!loop.body) return;
        for (double i = 0; i < times; ++i) {
          spend(statement.range);
          execute(*loop.body);
        }
        return;
      }
      case NodeKind::While: {
        const auto& loop = static_cast<const While&>(statement);
        Relation relation = varying_relation(*loop.condition);
        builder_.begin_while(relation, 1000, origin(statement.range));
        ++varying_depth_;
        if (loop.body) execute(*loop.body);
        --varying_depth_;
        builder_.end_while();
        return;
      }
      case NodeKind::Return: {
        // Only a shader's own body reaches here (functions handle their returns when inlined).
        const auto& ret = static_cast<const Return&>(statement);
        if (ret.value && ret.value->type.is_varying()) lower_return_into_framebuffer(*ret.value, ret.range);
        return;
      }
      case NodeKind::CallStmt: {
        const auto& call = static_cast<const CallStmt&>(statement);
        const auto* builtin =
            call.call->kind == NodeKind::Call ? static_cast<const Call&>(*call.call).builtin : nullptr;
        if (!builtin || builtin->function != BuiltinFunction::setupLight)
          fail(statement.range, "mpshade lowers only setupLight(n) as a call statement");
        setup_light(static_cast<const Call&>(*call.call));
        return;
      }
      default: fail(statement.range, std::string("mpshade cannot lower a ") + node_kind_name(statement.kind));
    }
  }

  // `return value;` of a shader or varying function: its value becomes FB (nothing to do for FB itself).
  void lower_return_into_framebuffer(const Expr& value, const lang::SourceRange& range) {
    const Expr* inner = &value;
    while (inner->kind == NodeKind::Convert && static_cast<const Convert*>(inner)->operand->type.is_varying())
      inner = static_cast<const Convert*>(inner)->operand.get();
    if (inner->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(inner)->name == "FB") return;
    builder_.assign_framebuffer(varying(value), origin(range));
  }

  void lower_if(const If& branch) {
    if (!branch.condition->type.is_varying()) {
      // Parameter conditions take the branch of the current values.
      Operand condition = fixed(evaluate(*branch.condition), branch.condition->range, "parameter condition");
      const Stmt* taken = condition.current.truth() ? branch.then_branch.get() : branch.else_branch.get();
      if (taken) execute(*taken);
      return;
    }
    // A relation of varying floats leaves FB holding the compared value: each branch starts by putting FB back
    // (both branches, so an else is made when the source has none).
    std::string restore;
    const Expr& condition = *branch.condition;
    bool compound =
        condition.kind == NodeKind::Binary && lang::ast::is_logical(static_cast<const Binary&>(condition).op);
    Relation relation = compound ? varying_relation(condition) : single_relation(condition, &restore);
    auto put_back = [&] {
      if (!restore.empty()) builder_.assign_framebuffer(builder_.variable(restore), origin(branch.condition->range));
    };
    builder_.begin_if(relation, origin(branch.range));
    ++varying_depth_;
    put_back();
    if (branch.then_branch) execute(*branch.then_branch);
    if (branch.else_branch || !restore.empty()) {
      builder_.begin_else();
      put_back();
      if (branch.else_branch) execute(*branch.else_branch);
    }
    --varying_depth_;
    builder_.end_if();
  }

  // FB[ch] op value (or value op FB[ch]), value uniform or parameter; in isl+ also chains of them joined by
  // && and ||, combined left to right into one stencil bit ((a && b) || c; the right operand of each
  // connective must be a single relation).
  Relation varying_relation(const Expr& condition) {
    if (condition.kind == NodeKind::Binary && lang::ast::is_logical(static_cast<const Binary&>(condition).op)) {
      const auto& compound = static_cast<const Binary&>(condition);
      Relation result = varying_relation(*compound.left);
      Relation next = varying_relation(*compound.right);
      if (!next.combined.empty()) {
        std::string outer = lang::ast::binary_op_spelling(compound.op);
        std::string inner = next.combined.front().connective == Connective::all_of ? "&&" : "||";
        fail(compound.right->range,
             "mpshade combines varying relations left to right into one stencil bit, so the right "
             "operand of " +
                 outer +
                 " must be a single relation: write the compound part "
                 "first, e.g. (b " +
                 inner + " c) " + outer + " a for a " + outer + " (b " + inner + " c)");
      }
      Connective connective = compound.op == BinaryOp::logical_and ? Connective::all_of : Connective::any_of;
      result.combined.push_back(
          CombinedRelation{connective, next.channel, next.comparison, next.value, next.parameter_slot});
      return result;
    }
    return single_relation(condition);
  }

  // FB[ch] op value. In isl+ also a relation of varying floats, `e op value` or `e op f` with both varying:
  // when `restore` is given, FB is kept in a temporary whose name goes there, e (or (e − f)/2 + ½, compared
  // with ½) is computed into FB, and the relation reads its channel 0; the caller puts FB back in each branch.
  // `restore` null (a loop's condition, the parts of a compound relation): only FB[ch] op value.
  Relation single_relation(const Expr& condition, std::string* restore = nullptr) {
    auto refuse = [&]() -> Relation {
      fail(condition.range,
           "mpshade lowers a varying condition as FB[channel] op value, with a uniform channel and a uniform "
           "or parameter value (isl+ also compares varying floats, in an if with one relation)");
    };
    if (condition.kind != NodeKind::Binary) return refuse();
    const auto& relation = static_cast<const Binary&>(condition);
    if (!is_comparison(relation.op)) return refuse();
    auto strip = [](const Expr* e) {
      while (e->kind == NodeKind::Convert) e = static_cast<const Convert*>(e)->operand.get();
      return e;
    };
    const Expr* left = strip(relation.left.get());
    const Expr* right = strip(relation.right.get());
    bool swapped = false;
    if (!left->type.is_varying()) {
      std::swap(left, right);
      swapped = true;
    }
    auto reads_framebuffer_channel = [&](const Expr* side) {
      if (side->kind != NodeKind::Index) return false;
      const Expr* base = strip(static_cast<const Index*>(side)->base.get());
      return base->kind == NodeKind::VariableRef && static_cast<const VariableRef*>(base)->name == "FB";
    };
    Relation result;
    result.comparison = comparison_of(relation.op, swapped);
    if (!right->type.is_varying() && reads_framebuffer_channel(left)) {
      const auto& channel_of = static_cast<const Index&>(*left);
      Operand channel = evaluate(*channel_of.index);
      if (channel.is_parameter()) return refuse();
      double ch = std::floor(channel.current.scalar());
      if (!(ch >= 0 && ch <= 3))
        fail(channel_of.index->range, "framebuffer channel index " + channel.current.to_string() + " is not 0 to 3");
      result.channel = static_cast<int>(ch);
    } else if (restore && program_.dialect == lang::Dialect::isl_plus && left->type.base == BaseType::float_) {
      // Computed into FB: a varying float holds its value in every channel, so channel 0 is the value.
      std::string keep = keep_framebuffer(condition.range);
      // Both varying: (e·½ + ½) − f·½ op ½, which stays in [0, 1] for e and f in [0, 1], so an rgba8 store
      // (which clamps) keeps its sign; e − f op 0 would clamp every negative difference to 0.
      NodeId compared = varying(*left);
      if (right->type.is_varying()) {
        NodeId half = builder_.constant({0.5, 0.5, 0.5, 0.5});
        compared = builder_.subtract(builder_.scale_bias(compared, {0.5, 0.5, 0.5, 0.5}, {0.5, 0.5, 0.5, 0.5}),
                                     builder_.multiply(varying(*right), half));
      }
      builder_.assign_framebuffer(compared, origin(condition.range));
      *restore = keep;
      result.channel = 0;
      if (right->type.is_varying()) {
        result.value = 0.5;
        return result;
      }
    } else {
      return refuse();
    }
    Operand value = evaluate(*right);
    result.value = value.current.scalar();
    if (value.is_parameter()) {
      auto compute = value.compute;
      result.parameter_slot =
          hidden_parameter("relation bias 0.5 - value", condition.range, [compute](const ParameterValues& values) {
            return pass::Colour{0, 0, 0, 0.5 - compute(values).scalar()};
          });
    }
    return result;
  }

  void assign(const Assign& assign) {
    if (assign.targets.size() > 1 && assign.value->type.is_varying())
      fail(assign.range, "a chained assignment of a varying value is not lowered by mpshade");
    const Expr& first_target = *assign.targets.front();
    if (first_target.type.is_varying()) return assign_varying(assign, first_target);
    Operand value = evaluate(*assign.value);
    for (const ExprPtr& target : assign.targets) store(*target, assign.op, value, assign.range);
  }

  void assign_varying(const Assign& assign, const Expr& target) {
    pass::SourceOrigin here = origin(assign.range);
    unsigned mask = 0xf;
    const Expr* root = &target;
    if (root->kind == NodeKind::ChannelMask) {
      mask = static_cast<const ChannelMask*>(root)->mask;
      root = static_cast<const ChannelMask*>(root)->base.get();
    }
    if (root->kind != NodeKind::VariableRef) fail(target.range, "mpshade cannot assign to this varying target");
    const auto& ref = static_cast<const VariableRef&>(*root);
    if (ref.name != "FB" || !ref.symbol || ref.symbol->kind != lang::ast::Symbol::Kind::predefined) {
      Binding* binding = slot(ref.symbol);
      if (!binding || binding->varying_name.empty()) fail(target.range, "unknown varying variable '" + ref.name + "'");
      MPSHADE_ASSERT(mask == 0xf, "the checker allows channel masks on FB only");
      if (assign.op != AssignOp::assign) return update_varying_variable(*binding, assign);
      assign_varying_variable(binding->varying_name, *assign.value, assign.range);
      return;
    }
    // FB = f(...): inline the varying function, which computes into FB.
    const Expr* value = assign.value.get();
    while (value->kind == NodeKind::Convert && static_cast<const Convert*>(value)->operand->type.is_varying())
      value = static_cast<const Convert*>(value)->operand.get();
    if (value->kind == NodeKind::Call && static_cast<const Call*>(value)->function) {
      if (assign.op != AssignOp::assign || mask != 0xf)
        fail(assign.range, "mpshade lowers a varying function call only as FB = f(...)");
      call_function(*static_cast<const Call*>(value)->function, *static_cast<const Call*>(value));
      return;
    }
    NodeId tree = assign.op == AssignOp::assign ? varying(*assign.value)
                                                : combined(builder_.framebuffer(), assign.op, *assign.value);
    if (mask != 0xf) tree = builder_.masked(builder_.framebuffer(), tree, mask);
    builder_.assign_framebuffer(tree, here);
  }

  // A uniform or parameter variable (or element) assigned: recompute its binding.
  void store(const Expr& target, AssignOp op, const Operand& value, const lang::SourceRange& range) {
    std::vector<const Index*> path;
    const Expr* root = &target;
    while (root->kind == NodeKind::Index) {
      path.push_back(static_cast<const Index*>(root));
      root = static_cast<const Index*>(root)->base.get();
    }
    if (root->kind != NodeKind::VariableRef) fail(target.range, "mpshade cannot assign to this target");
    const auto& ref = static_cast<const VariableRef&>(*root);
    bool is_predefined = ref.symbol && ref.symbol->kind == lang::ast::Symbol::Kind::predefined;
    Binding* binding = is_predefined ? nullptr : slot(ref.symbol);
    if (!is_predefined && !binding) fail(target.range, "unknown variable '" + ref.name + "'");
    if (varying_depth_ > (binding ? binding->varying_depth : 0))
      fail(range, "'" + ref.name +
                      "' is assigned under a varying condition: its value would differ per pixel, which mpshade "
                      "cannot hold in a uniform variable");
    std::vector<double> indexes;
    for (std::size_t i = path.size(); i-- > 0;) {
      Operand at = evaluate(*path[i]->index);
      if (at.is_parameter()) fail(path[i]->index->range, "mpshade needs a uniform index here, not a parameter one");
      indexes.push_back(at.current.scalar());
    }
    std::optional<Operand> current;
    if (is_predefined) {
      if (auto found = predefined_values_.find(ref.name); found != predefined_values_.end()) current = found->second;
    } else {
      current = binding->value;
    }
    BaseType base = target.type.base;
    lang::SourceRange where = target.range;
    Operand updated;
    if (!current && indexes.empty() && op == AssignOp::assign) {
      updated = lift({value}, [base](const std::vector<Value>& v) { return lang::convert_value(v[0], base); });
    } else {
      if (!current && !is_predefined && !indexes.empty() && op == AssignOp::assign && ref.symbol) {
        // Filling an array declared without initializer element by element (`uniform color t[3]; t[0] = ...`):
        // its other elements start at zero, as the reference starts every such variable (lang::zero_value).
        current = uniform(lang::zero_value(ref.symbol->type));
      } else if (!current) {
        if (!is_predefined) fail(target.range, "'" + ref.name + "' is used before it has a value");
        current = predefined(ref);
      }
      updated = lift({*current, value}, [indexes, op, base, where](const std::vector<Value>& v) {
        Value into = v[0];
        if (indexes.empty() && op == AssignOp::assign) return lang::convert_value(v[1], base);
        std::string problem = lang::store_value(into, indexes, op, lang::convert_value(v[1], base));
        if (!problem.empty()) fail(where, problem);
        return into;
      });
    }
    if (is_predefined) {
      predefined_values_[ref.name] = updated;
      if (ref.name == "lightVector") light_vector_assignments_.push_back(where);
    } else {
      binding->value = updated;
    }
  }

  const lang::TypedProgram& program_;
  const lang::SourceManager& sources_;
  const LoweringInputs& inputs_;
  ShaderBuilder builder_;
  std::vector<std::unordered_map<const lang::ast::Symbol*, Binding>> frames_;
  std::map<std::string, Operand> predefined_values_;  // lightVector assigned by a light shader
  std::vector<HiddenParameter> hidden_;
  std::vector<std::string> fixed_uses_;
  std::map<std::pair<std::string, int>, lang::SourceRange> statement_ranges_;
  ParameterValues parameters_;
  std::set<std::string> saved_;  // varying variables that hold a value
  std::vector<std::pair<std::string, std::array<std::vector<double>, 4>>> table_contents_;
  int varying_count_ = 0;
  int varying_depth_ = 0;
  // The direct light setupLight() configured: before any call, light 0 ("the most recent light").
  int configured_light_ = 0;
  std::vector<lang::SourceRange> light_vector_assignments_;
  bool builder_clamps_ = false;
  long long statements_ = 0;
};

}  // namespace

std::vector<pass::Colour> LoweredShader::hidden_parameter_values(const ParameterValues& values) const {
  ParameterValues merged = parameters;
  for (const auto& [name, value] : values) merged[name] = value;
  std::vector<pass::Colour> colours;
  for (const HiddenParameter& hidden : hidden_parameters) {
    try {
      colours.push_back(hidden.compute(merged));
    } catch (const LoweringFailure& failure) {
      throw UserError(hidden.origin.file + ":" + std::to_string(hidden.origin.line) + ": " + failure.message);
    }
  }
  return colours;
}

namespace {

// Whether the tree at `root` calls a lighting built-in or reads a varying variable.
bool reads_lights_or_variables(const Shader& shader, NodeId root) {
  const Node& node = shader.expressions[root];
  if (node.kind == Kind::Ambient || node.kind == Kind::Diffuse || node.kind == Kind::Specular ||
      node.kind == Kind::Variable)
    return true;
  return std::any_of(node.operands.begin(), node.operands.end(),
                     [&](NodeId operand) { return reads_lights_or_variables(shader, operand); });
}

}  // namespace

std::optional<LightShaderProblem> light_shader_problem(const LoweredShader& light) {
  auto range_of = [&](const pass::SourceOrigin& origin) {
    auto found = light.statement_ranges.find({origin.file, origin.line});
    return found == light.statement_ranges.end() ? lang::SourceRange{} : found->second;
  };
  if (light.light_vector_assignment)
    return LightShaderProblem{*light.light_vector_assignment,
                              "mpshade does not render a light shader that assigns lightVector (its lighting pass "
                              "places the light where the scene puts it); move the light with [light-shader at "
                              "X,Y,Z] or --light FILE@X,Y,Z instead"};
  const std::vector<Statement>& body = light.shader.body;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const auto* write = std::get_if<FramebufferWrite>(&body[i]);
    if (!write || i > 0) {
      pass::SourceOrigin origin = std::visit([](const auto& statement) { return statement.origin; }, body[i]);
      return LightShaderProblem{range_of(origin),
                                "mpshade renders a light shader whose colour is one framebuffer expression; this one "
                                "needs a varying if or while, or saves FB in a varying variable (compute the "
                                "colour in one expression, e.g. FB *= project(...) * 0.5)"};
    }
    if (reads_lights_or_variables(light.shader, write->tree))
      return LightShaderProblem{range_of(write->origin),
                                "mpshade does not render a light shader that calls ambient(), diffuse() or "
                                "specular() or reads a varying variable"};
  }
  return std::nullopt;
}

std::optional<LoweredShader> lower_shader(const lang::TypedProgram& program, const lang::SourceManager& sources,
                                          const LoweringInputs& inputs, lang::Diagnostics& diagnostics) {
  try {
    return Lowerer(program, sources, inputs).run();
  } catch (const LoweringFailure& failure) {
    diagnostics.error(failure.range, failure.message);
    return std::nullopt;
  }
}

}  // namespace mpshade::ir
