// The lowering's partial evaluation: uniform and parameter values, folded as the lowering goes, and the environment
// that binds them (lowering.h).
#include "core/ir/lowering.h"

namespace mpshade::ir::lowering {

void Lowerer::bind_shader_argument(const VarDecl& parameter) {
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

Lowerer::Binding* Lowerer::slot(const lang::ast::Symbol* symbol) {
  auto local = frames_.back().find(symbol);
  if (local != frames_.back().end()) return &local->second;
  auto global = frames_.front().find(symbol);
  if (global != frames_.front().end()) return &global->second;
  return nullptr;
}

const Operand& Lowerer::fixed(const Operand& operand, const lang::SourceRange& range, const char* what) {
  if (operand.is_parameter()) {
    pass::SourceOrigin at = origin(range);
    std::string use = at.file + ":" + std::to_string(at.line) + ": " + what;
    if (std::find(fixed_uses_.begin(), fixed_uses_.end(), use) == fixed_uses_.end()) fixed_uses_.push_back(use);
  }
  return operand;
}

pass::SourceOrigin Lowerer::origin(const lang::SourceRange& range) {
  if (!range.valid()) return {};
  pass::SourceOrigin at{sources_.file(range.begin.file).path, static_cast<int>(range.begin.line)};
  statement_ranges_.emplace(std::pair{at.file, at.line}, range);
  return at;
}

void Lowerer::spend(const lang::SourceRange& range) {
  if (++statements_ > inputs_.statement_budget) {
    fail(range, "the shader unrolls to more than " + std::to_string(inputs_.statement_budget) +
                    " statements (repeat counts multiply); a multipass target would need at least that many passes");
  }
}

Operand Lowerer::predefined(const VariableRef& ref) {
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

Operand Lowerer::evaluate(const Expr& expr) {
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

Value Lowerer::checked(std::variant<Value, std::string> result, const lang::SourceRange& range) {
  if (auto* problem = std::get_if<std::string>(&result)) fail(range, *problem);
  return std::get<Value>(std::move(result));
}

Operand Lowerer::index(const Index& index) {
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

Operand Lowerer::call(const Call& call) {
  if (call.function) {
    if (call.function->result.is_varying()) fail(call.range, "a varying function's result is used as a uniform value");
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

Operand Lowerer::call_function(const FunctionDef& function, const Call& call) {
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

int Lowerer::hidden_parameter(std::string description, const lang::SourceRange& range,
                              std::function<pass::Colour(const ParameterValues&)> compute) {
  int slot = builder_.add_hidden_parameter();
  MPSHADE_ASSERT(slot == static_cast<int>(hidden_.size()), "hidden parameter slots out of step");
  hidden_.push_back(HiddenParameter{std::move(description), origin(range), std::move(compute)});
  return slot;
}

NodeId Lowerer::constant_colour(const Operand& operand, bool clamps, const lang::SourceRange& range) {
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

std::string Lowerer::table_name(const Expr& expr) const {
  if (expr.kind == NodeKind::VariableRef) return static_cast<const VariableRef&>(expr).name;
  return "table";
}

int Lowerer::lookup_table(const Expr& table_expr) {
  Operand table = evaluate(table_expr);
  if (table.is_parameter())
    fail(table_expr.range, "mpshade builds lookup tables at compile time: the table must be uniform, not parameter");
  const Value& value = table.current;
  if (!value.is_array || value.elements.size() < 2)
    fail(table_expr.range, "a lookup table needs at least two entries (GL colour tables interpolate between entries)");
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

scene::Matrix4 Lowerer::matrix_argument(const Expr& expr) {
  return matrix_of(fixed(evaluate(expr), expr.range, "parameter matrix").current);
}

std::string Lowerer::string_argument(const Expr& expr) {
  Operand name = evaluate(expr);
  if (name.current.base != BaseType::string || name.current.is_array)
    fail(expr.range, "mpshade takes textures by name: a texture array is not lowered");
  return name.current.text;
}

std::string Lowerer::colour_text(const Value& value) {
  auto number = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return std::string(text);
  };
  const auto& n = value.numbers;
  if (n[0] == n[1] && n[1] == n[2] && n[2] == n[3]) return number(n[0]);
  return "(" + number(n[0]) + " " + number(n[1]) + " " + number(n[2]) + " " + number(n[3]) + ")";
}

int Lowerer::uniform_channel(const Expr& index) {
  Operand channel = evaluate(index);
  if (channel.is_parameter() || depends_on_pixel(index))
    fail(index.range, "mpshade reads a varying colour's channel only at a uniform index (0 red … 3 alpha)");
  double ch = std::floor(channel.current.scalar());
  if (!(ch >= 0 && ch <= 3))
    fail(index.range, "framebuffer channel index " + channel.current.to_string() + " is not 0 to 3");
  return static_cast<int>(ch);
}

}  // namespace mpshade::ir::lowering
