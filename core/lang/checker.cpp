// The ISL type checker (see checker.h). The rules cite the specification's sections; where the spec
// is silent or garbled, core/lang/README.md ("Decisions") records the reading implemented here.
#include "core/lang/checker.h"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

#include "core/lang/builtins.h"
#include "core/support/internal_error.h"

namespace mpshade::lang {

using namespace ast;

const std::vector<PredefinedVariable>& predefined_variables() {
  static const std::vector<PredefinedVariable> variables = {
      {"FB", Type::of(DataClass::varying, BaseType::color), "the framebuffer: the current varying result"},
      {"shadermatrix", Type::of(DataClass::parameter, BaseType::matrix), "matrix associated with the shader"},
      {"lightVector", Type::of(DataClass::parameter, BaseType::color),
       "direction of the light (writable in light shaders)"},
      {"pi", Type::of(DataClass::uniform, BaseType::float_), "the math constant"},
      {"numambientlights", Type::of(DataClass::uniform, BaseType::float_), "number of ambient lights"},
      {"numdirectlights", Type::of(DataClass::uniform, BaseType::float_), "number of distant and point lights"},
      {"frame", Type::of(DataClass::uniform, BaseType::float_), "frame count (a uniform global of the paper)"},
      {"time", Type::of(DataClass::uniform, BaseType::float_), "time in seconds (a uniform global of the paper)"},
      {"objectmatrix", Type::of(DataClass::uniform, BaseType::matrix), "object-space matrix (uniform global)"},
  };
  return variables;
}

namespace {

// Where an expression stands, for the rules that depend on it.
struct ExprContext {
  bool varying_relation_operand;  // isl allows FB[ch] only as the left operand of a relation
};

constexpr const char* isl_plus_hint = " (an isl+ extension: use --dialect isl+ or a .islp file)";

class Checker {
 public:
  Checker(TypedProgram& program, Diagnostics& diagnostics)
      : program_(program), dialect_(program.dialect), diagnostics_(diagnostics) {}

  void run() {
    scopes_.emplace_back();
    for (const PredefinedVariable& variable : predefined_variables()) {
      Symbol& symbol = new_symbol(Symbol::Kind::predefined, variable.name, variable.type, {});
      symbol.read_only = std::string_view(variable.name) != "FB" && std::string_view(variable.name) != "lightVector";
      scopes_.back()[variable.name] = &symbol;
      if (symbol.name == "FB") fb_symbol_ = &symbol;
      if (symbol.name == "lightVector") light_vector_symbol_ = &symbol;
    }
    scopes_.emplace_back();  // file scope
    for (auto& item : program_.ast->items) {
      if (diagnostics_.limit_reached()) break;
      if (item->kind == NodeKind::FunctionDef) {
        check_function(static_cast<FunctionDef&>(*item));
      } else {
        check_declaration(static_cast<VarDecl&>(*item), true);
      }
    }
  }

 private:
  // ---------------------------------------------------------------- symbols and scopes
  Symbol& new_symbol(Symbol::Kind kind, std::string name, Type type, SourceRange at) {
    Symbol& symbol = program_.symbols.emplace_back();
    symbol.kind = kind;
    symbol.name = std::move(name);
    symbol.type = type;
    symbol.declared_at = at;
    return symbol;
  }

  const Symbol* lookup(const std::string& name) const {
    for (std::size_t i = scopes_.size(); i-- > 0;) {  // innermost scope first
      auto found = scopes_[i].find(name);
      if (found != scopes_[i].end()) return found->second;
    }
    return nullptr;
  }

  bool declare(Symbol& symbol, SourceRange at) {
    auto& scope = scopes_.back();
    auto previous = scope.find(symbol.name);
    if (previous != scope.end()) {
      diagnostics_.error(at, "redefinition of '" + symbol.name + "'");
      if (previous->second->declared_at.valid())
        diagnostics_.note(previous->second->declared_at, "previous definition is here");
      return false;
    }
    if (auto predefined = scopes_.front().find(symbol.name); predefined != scopes_.front().end()) {
      diagnostics_.error(at, "'" + symbol.name + "' is predefined and cannot be redeclared");
      return false;
    }
    scope[symbol.name] = &symbol;
    declared_depth_[&symbol] = varying_if_depth_;
    return true;
  }

  struct ScopeGuard {
    explicit ScopeGuard(Checker& checker) : checker(checker) { checker.scopes_.emplace_back(); }
    ~ScopeGuard() { checker.scopes_.pop_back(); }
    ScopeGuard(const ScopeGuard&) = delete;
    ScopeGuard& operator=(const ScopeGuard&) = delete;
    Checker& checker;
  };

  // ---------------------------------------------------------------- conversions
  static std::string class_text(DataClass data_class) { return data_class_name(data_class); }

  // Converts `expr` to `target` (inserting a Convert node) or reports why it cannot. `what` names the
  // place for the message: "the initial value of 'x'", "argument 1 ('x') of 'sin'".
  bool coerce(ExprPtr& expr, const Type& target, const std::string& what) {
    const Type from = expr->type;
    if (from.is_error() || target.is_error()) return true;
    if (from.base == BaseType::relation && target.base != BaseType::relation) {
      diagnostics_.error(expr->range, "a relation cannot be used as a value (" + what +
                                          "): relations are only conditions of if, and cannot be stored");
      return false;
    }
    if (from.is_array() != target.is_array()) {
      diagnostics_.error(expr->range, what + " must be " + target.to_string() + ", not " + from.to_string());
      return false;
    }
    if (from.is_array()) {
      if (from.base != target.base || (target.array_size != 0 && from.array_size != target.array_size) ||
          from.data_class > target.data_class) {
        diagnostics_.error(expr->range, what + " must be " + target.to_string() + ", not " + from.to_string());
        return false;
      }
      return true;
    }
    if (!base_converts(from.base, target.base)) {
      diagnostics_.error(expr->range, what + " must be a " + base_type_name(target.base) + ", not a " +
                                          base_type_name(from.base) + " (" + from.to_string() + ")");
      return false;
    }
    if (from.data_class > target.data_class) {
      std::string why = target.data_class == DataClass::uniform
                            ? ": uniform values are fixed when the shader is compiled"
                            : ": parameter values are the same at every pixel";
      diagnostics_.error(expr->range, what + " must be " + class_text(target.data_class) + ", but this value is " +
                                          class_text(from.data_class) + why);
      return false;
    }
    if (from == target) return true;
    bool clamps =
        dialect_ == Dialect::isl && from.data_class != DataClass::varying && target.data_class == DataClass::varying;
    SourceRange range = expr->range;
    auto convert = std::make_unique<Convert>(range, std::move(expr), clamps);
    convert->type = target;
    convert->checked = true;
    expr = std::move(convert);
    return true;
  }

  static void set_type(Expr& expr, Type type) {
    expr.type = type;
    expr.checked = true;
  }

  // ---------------------------------------------------------------- expressions
  void check_expr(ExprPtr& expr) { check_expr(expr, ExprContext{false}); }

  void check_expr(ExprPtr& expr, ExprContext context) {
    switch (expr->kind) {
      case NodeKind::FloatLiteral: set_type(*expr, Type::of(DataClass::uniform, BaseType::float_)); return;
      case NodeKind::StringLiteral: set_type(*expr, Type::of(DataClass::uniform, BaseType::string)); return;
      case NodeKind::VariableRef: check_variable(expr); return;
      case NodeKind::ChannelMask:
        diagnostics_.error(expr->range, "a channel mask such as FB.rgb can only be the target of an assignment");
        mark_checked_subtree(*expr);
        set_type(*expr, Type::error());
        return;
      case NodeKind::Unary: check_unary(static_cast<Unary&>(*expr)); return;
      case NodeKind::Binary: check_binary(static_cast<Binary&>(*expr)); return;
      case NodeKind::Index: check_index(static_cast<Index&>(*expr), context); return;
      case NodeKind::Call: check_call(expr); return;
      case NodeKind::Aggregate:
        diagnostics_.error(expr->range, std::string("a ") +
                                            (static_cast<Aggregate&>(*expr).parenthesised ? "(…, …)" : "{…}") +
                                            " list can only be the initial value of a declaration");
        mark_checked_subtree(*expr);
        set_type(*expr, Type::error());
        return;
      case NodeKind::Convert: return;  // already checked (inserted by coerce)
      case NodeKind::ErrorExpr: set_type(*expr, Type::error()); return;
      default: MPSHADE_UNREACHABLE(std::string("check_expr on ") + node_kind_name(expr->kind));
    }
  }

  // Types a subtree we will not check (after an error), so that every node ends up checked.
  void mark_checked_subtree(Expr& expr) {
    expr.checked = true;
    expr.type = Type::error();
    auto mark = [&](ExprPtr& child) {
      if (child) mark_checked_subtree(*child);
    };
    switch (expr.kind) {
      case NodeKind::ChannelMask: mark(static_cast<ChannelMask&>(expr).base); break;
      case NodeKind::Unary: mark(static_cast<Unary&>(expr).operand); break;
      case NodeKind::Binary:
        mark(static_cast<Binary&>(expr).left);
        mark(static_cast<Binary&>(expr).right);
        break;
      case NodeKind::Index:
        mark(static_cast<Index&>(expr).base);
        mark(static_cast<Index&>(expr).index);
        break;
      case NodeKind::Call:
        for (ExprPtr& argument : static_cast<Call&>(expr).arguments) mark(argument);
        break;
      case NodeKind::Aggregate:
        for (ExprPtr& element : static_cast<Aggregate&>(expr).elements) mark(element);
        break;
      case NodeKind::Convert: mark(static_cast<Convert&>(expr).operand); break;
      default: break;
    }
  }

  void check_variable(ExprPtr& expr) {
    auto& ref = static_cast<VariableRef&>(*expr);
    const Symbol* symbol = lookup(ref.name);
    if (!symbol) {
      // Older form of the paper's figures: "FB = diffuse;" calls a built-in without parentheses.
      for (const BuiltinSignature* signature : builtin_overloads(ref.name, dialect_)) {
        if (signature->parameters.empty() && signature->result_class == ResultClass::varying) {
          auto call = std::make_unique<Call>(ref.range, ref.name, ref.range, std::vector<ExprPtr>{});
          call->older_form = "bare name";
          expr = std::move(call);
          check_call(expr);
          return;
        }
      }
      if (is_builtin_name(ref.name)) {
        diagnostics_.error(ref.range, "'" + ref.name + "' is a built-in function; call it with (...)");
      } else {
        diagnostics_.error(ref.range, "use of undeclared identifier '" + ref.name + "'");
      }
      set_type(ref, Type::error());
      return;
    }
    ref.symbol = symbol;
    if (symbol->kind == Symbol::Kind::function) {
      diagnostics_.error(ref.range, "'" + ref.name + "' is a function; call it with (...)");
      set_type(ref, Type::error());
      return;
    }
    note_read(*symbol, ref.range);
    set_type(ref, symbol->type);
  }

  void check_unary(Unary& unary) {
    check_expr(unary.operand);
    const Type operand = unary.operand->type;
    if (operand.is_error()) return set_type(unary, Type::error());
    if (unary.op == UnaryOp::logical_not) {
      if (operand.base != BaseType::relation) {
        diagnostics_.error(unary.range,
                           "the operand of '!' must be a relation (a comparison), not " + operand.to_string());
        return set_type(unary, Type::error());
      }
      if (operand.is_varying() && dialect_ == Dialect::isl) {
        diagnostics_.error(unary.range, std::string("'!' on a varying relation") + isl_plus_hint);
        return set_type(unary, Type::error());
      }
      return set_type(unary, operand);
    }
    if (operand.is_array() || operand.base == BaseType::string || operand.base == BaseType::relation) {
      diagnostics_.error(unary.range, "cannot negate " + operand.to_string());
      return set_type(unary, Type::error());
    }
    if (operand.is_varying() && dialect_ == Dialect::isl) {
      diagnostics_.error(unary.range, std::string("arithmetic on varying values") + isl_plus_hint +
                                          "; isl combines varying values only through FB (FB += v, FB *= v)");
      return set_type(unary, Type::error());
    }
    set_type(unary, operand);
  }

  void check_binary(Binary& binary) {
    if (is_logical(binary.op)) return check_logical(binary);
    if (is_comparison(binary.op)) return check_relation(binary);
    check_expr(binary.left);
    check_expr(binary.right);
    const Type left = binary.left->type, right = binary.right->type;
    if (left.is_error() || right.is_error()) return set_type(binary, Type::error());
    const char* op = binary_op_spelling(binary.op);
    for (const Type* side : {&left, &right}) {
      if (side->is_array() || side->base == BaseType::string || side->base == BaseType::relation) {
        diagnostics_.error(binary.range, std::string("invalid operands to '") + op + "': " + left.to_string() +
                                             " and " + right.to_string());
        return set_type(binary, Type::error());
      }
    }
    DataClass data_class = join(left.data_class, right.data_class);
    if (data_class == DataClass::varying && dialect_ == Dialect::isl) {
      diagnostics_.error(binary.range, std::string("arithmetic on varying values") + isl_plus_hint +
                                           "; isl combines varying values only through FB (FB += v, FB *= v)");
      return set_type(binary, Type::error());
    }
    BaseType base;
    if (left.base == right.base) {
      base = left.base;
    } else if (left.base == BaseType::float_ || right.base == BaseType::float_) {
      base = left.base == BaseType::float_ ? right.base : left.base;  // float converts to color / matrix
    } else {
      diagnostics_.error(binary.range, std::string("invalid operands to '") + op + "': " + left.to_string() + " and " +
                                           right.to_string() + " (a color and a matrix do not combine)");
      return set_type(binary, Type::error());
    }
    if (base == BaseType::matrix && binary.op == BinaryOp::divide) {
      diagnostics_.error(binary.range, "matrices cannot be divided (spec V.C has +, - and * for matrices)");
      return set_type(binary, Type::error());
    }
    if (base == BaseType::matrix && data_class == DataClass::varying) {
      diagnostics_.error(binary.range, "there are no varying matrices");
      return set_type(binary, Type::error());
    }
    Type result = Type::of(data_class, base);
    // Operands convert to the operation's base type only (each keeps its class: the class of the
    // result is the later one, which is what evaluation needs to know).
    coerce(binary.left, Type::of(left.data_class, base), std::string("the left operand of '") + op + "'");
    coerce(binary.right, Type::of(right.data_class, base), std::string("the right operand of '") + op + "'");
    set_type(binary, result);
  }

  void check_logical(Binary& binary) {
    check_expr(binary.left);
    check_expr(binary.right);
    const Type left = binary.left->type, right = binary.right->type;
    if (left.is_error() || right.is_error()) return set_type(binary, Type::error());
    for (const Expr* side : {binary.left.get(), binary.right.get()}) {
      if (side->type.base != BaseType::relation) {
        diagnostics_.error(side->range, std::string("the operands of '") + binary_op_spelling(binary.op) +
                                            "' must be relations (comparisons), not " + side->type.to_string());
        return set_type(binary, Type::error());
      }
    }
    DataClass data_class = join(left.data_class, right.data_class);
    if (data_class == DataClass::varying && dialect_ == Dialect::isl) {
      diagnostics_.error(binary.range, std::string("combining varying relations with '") +
                                           binary_op_spelling(binary.op) + "'" + isl_plus_hint);
      return set_type(binary, Type::error());
    }
    set_type(binary, Type::of(data_class, BaseType::relation));
  }

  static bool is_fb(const Expr& expr, const Symbol* fb) {
    return expr.kind == NodeKind::VariableRef && static_cast<const VariableRef&>(expr).symbol == fb && fb;
  }

  void check_relation(Binary& binary) {
    check_expr(binary.left, ExprContext{true});
    check_expr(binary.right, ExprContext{true});
    const Type left = binary.left->type, right = binary.right->type;
    if (left.is_error() || right.is_error()) return set_type(binary, Type::error());
    const char* op = binary_op_spelling(binary.op);
    DataClass data_class = join(left.data_class, right.data_class);
    for (const Type* side : {&left, &right}) {
      if (side->is_array() || side->base == BaseType::relation) {
        diagnostics_.error(binary.range, std::string("invalid operands to '") + op + "': " + left.to_string() +
                                             " and " + right.to_string());
        return set_type(binary, Type::error());
      }
    }
    if (data_class == DataClass::varying) {
      // Spec VII.B: FB[channel] op value, value a parameter float.
      if (dialect_ == Dialect::isl) {
        bool spec_form = binary.left->kind == NodeKind::Index &&
                         is_fb(*static_cast<Index&>(*binary.left).base, fb_symbol_) && !right.is_varying() &&
                         right.base == BaseType::float_;
        if (!spec_form) {
          diagnostics_.error(binary.range, std::string("in isl a varying relation has the form FB[channel] ") + op +
                                               " value, with a uniform or parameter float value" + isl_plus_hint);
          return set_type(binary, Type::error());
        }
      } else if (left.base != BaseType::float_ || right.base != BaseType::float_) {
        diagnostics_.error(binary.range,
                           std::string("a varying relation compares floats (such as FB[0] or v[1]), not ") +
                               left.to_string() + " and " + right.to_string());
        return set_type(binary, Type::error());
      }
      set_type(binary, Type::of(DataClass::varying, BaseType::relation));
      return;
    }
    bool ordering = binary.op != BinaryOp::equal && binary.op != BinaryOp::not_equal;
    BaseType base = left.base == right.base                                           ? left.base
                    : left.base == BaseType::float_ && right.base != BaseType::string ? right.base
                    : right.base == BaseType::float_ && left.base != BaseType::string ? left.base
                                                                                      : BaseType::error;
    if (base == BaseType::error) {
      diagnostics_.error(binary.range,
                         std::string("cannot compare ") + left.to_string() + " with " + right.to_string());
      return set_type(binary, Type::error());
    }
    if (ordering && base != BaseType::float_) {
      diagnostics_.error(binary.range, std::string("'") + op + "' compares floats; " + base_type_name(base) +
                                           " values can only be compared with == and !=");
      return set_type(binary, Type::error());
    }
    coerce(binary.left, Type::of(left.data_class, base), std::string("the left operand of '") + op + "'");
    coerce(binary.right, Type::of(right.data_class, base), std::string("the right operand of '") + op + "'");
    set_type(binary, Type::of(data_class, BaseType::relation));
  }

  bool require_uniform_index(ExprPtr& index, const char* what) {
    if (index->type.is_error()) return false;
    if (index->type.is_array() || index->type.base != BaseType::float_) {
      diagnostics_.error(index->range, std::string(what) + " must be a float, not " + index->type.to_string());
      return false;
    }
    if (index->type.data_class != DataClass::uniform) {
      diagnostics_.error(index->range, std::string(what) + " must be uniform, but this value is " +
                                           class_text(index->type.data_class) +
                                           " (spec VI: currently the index must be uniform)");
      return false;
    }
    return true;
  }

  void check_index(Index& index, ExprContext context) {
    check_expr(index.base);
    check_expr(index.index);
    const Type base = index.base->type;
    if (base.is_error() || index.index->type.is_error()) return set_type(index, Type::error());
    if (index.index->type.base != BaseType::float_ || index.index->type.is_array()) {
      diagnostics_.error(index.index->range, "an index must be a float, not " + index.index->type.to_string());
      return set_type(index, Type::error());
    }
    if (base.is_array()) {
      if (!require_uniform_index(index.index, "an array index")) return set_type(index, Type::error());
      return set_type(index, base.element());
    }
    if (base.is_varying()) {
      if (base.base != BaseType::color) {
        diagnostics_.error(index.range, "cannot index " + base.to_string());
        return set_type(index, Type::error());
      }
      if (dialect_ == Dialect::isl && !(context.varying_relation_operand && is_fb(*index.base, fb_symbol_))) {
        diagnostics_.error(index.range, std::string("in isl a framebuffer channel FB[i] can only be compared with a "
                                                    "value (if (FB[0] > 0.5) ...)") +
                                            isl_plus_hint);
        return set_type(index, Type::error());
      }
      if (!require_uniform_index(index.index, "a varying channel index")) return set_type(index, Type::error());
      return set_type(index, Type::of(DataClass::varying, BaseType::float_));
    }
    DataClass data_class = join(base.data_class, index.index->type.data_class);
    switch (base.base) {
      case BaseType::color: return set_type(index, Type::of(data_class, BaseType::float_));  // channel
      case BaseType::matrix: return set_type(index, Type::of(data_class, BaseType::color));  // row
      default:
        diagnostics_.error(index.range, "cannot index " + base.to_string() + " (only colors, matrices and arrays)");
        return set_type(index, Type::error());
    }
  }

  // ---- calls ----
  static bool argument_fits(const Type& argument, const BuiltinParameter& parameter, int& cost) {
    if (argument.is_error()) return true;
    if (argument.base == BaseType::relation) return false;
    if (parameter.array) {
      return argument.is_array() && argument.base == parameter.base && argument.data_class <= parameter.max_class;
    }
    if (argument.is_array() || argument.data_class > parameter.max_class) return false;
    if (!base_converts(argument.base, parameter.base)) return false;
    if (argument.base != parameter.base) ++cost;
    return true;
  }

  static std::string argument_list(const std::vector<ExprPtr>& arguments) {
    std::string text = "(";
    for (std::size_t i = 0; i < arguments.size(); ++i) text += (i ? ", " : "") + arguments[i]->type.to_string();
    return text + ")";
  }

  const BuiltinSignature* best_overload(const std::vector<const BuiltinSignature*>& candidates,
                                        const std::vector<ExprPtr>& arguments) {
    const BuiltinSignature* best = nullptr;
    int best_cost = 1 << 30;
    for (const BuiltinSignature* candidate : candidates) {
      if (candidate->parameters.size() != arguments.size()) continue;
      int cost = 0;
      bool fits = true;
      for (std::size_t i = 0; i < arguments.size() && fits; ++i) {
        fits = argument_fits(arguments[i]->type, candidate->parameters[i], cost);
      }
      if (fits && cost < best_cost) best = candidate, best_cost = cost;
    }
    return best;
  }

  void check_call(ExprPtr& expr) {
    auto& call = static_cast<Call&>(*expr);
    const Symbol* symbol = lookup(call.callee);
    if (symbol && symbol->kind != Symbol::Kind::function) {
      diagnostics_.error(call.callee_range, "'" + call.callee + "' is a variable, not a function");
      if (symbol->declared_at.valid()) diagnostics_.note(symbol->declared_at, "declared here");
      mark_checked_subtree(call);
      return;
    }
    for (ExprPtr& argument : call.arguments) check_expr(argument);
    if (symbol) return check_user_call(call, *symbol);

    // Older forms of the paper's figures: lookup(FB, table) and transform(FB, m) name FB explicitly.
    if ((call.callee == "lookup" || call.callee == "transform") && call.arguments.size() == 2 &&
        is_fb(*call.arguments[0], fb_symbol_)) {
      call.arguments.erase(call.arguments.begin());
      call.older_form = "FB argument";
    }
    std::vector<const BuiltinSignature*> candidates = builtin_overloads(call.callee, dialect_);
    if (candidates.empty()) {
      if (is_builtin_name(call.callee)) {
        diagnostics_.error(call.callee_range, "'" + call.callee + "' is an isl+ built-in" + isl_plus_hint);
      } else {
        diagnostics_.error(call.callee_range, "unknown function '" + call.callee + "'");
      }
      return set_type(call, Type::error());
    }
    for (const ExprPtr& argument : call.arguments) {
      if (argument->type.is_error()) return set_type(call, Type::error());  // already reported
    }
    const BuiltinSignature* chosen = best_overload(candidates, call.arguments);
    if (!chosen) return report_no_overload(call, candidates);
    call.builtin = chosen;
    if ((chosen->flags & surface_only) && current_function_ && current_function_->shader &&
        is_light_shader(*current_function_->shader)) {
      diagnostics_.error(
          call.callee_range,
          "'" + call.callee + "' sums over the light shaders and cannot be called inside a light shader");
    }
    DataClass data_class = DataClass::uniform;
    for (std::size_t i = 0; i < call.arguments.size(); ++i) {
      const BuiltinParameter& parameter = chosen->parameters[i];
      Type argument = call.arguments[i]->type;
      data_class = join(data_class, argument.data_class);
      if (parameter.array) continue;
      Type target = Type::of(argument.data_class, parameter.base);
      if (chosen->result_class == ResultClass::varying && parameter.max_class == DataClass::varying) {
        target.data_class = DataClass::varying;  // blend(v), over(v): the value becomes per pixel
      }
      coerce(call.arguments[i], target, argument_name(call, i, parameter));
      if (dialect_ == Dialect::isl && target.is_varying()) {
        require_isl_varying_operand(*call.arguments[i], argument_name(call, i, parameter));
      }
    }
    DataClass result_class = chosen->result_class == ResultClass::varying ? DataClass::varying : data_class;
    set_type(call, Type::of(result_class, chosen->result_base));
  }

  static std::string argument_name(const Call& call, std::size_t i, const BuiltinParameter& parameter) {
    return "argument " + std::to_string(i + 1) + " ('" + parameter.name + "') of '" + call.callee + "'";
  }

  void report_no_overload(Call& call, const std::vector<const BuiltinSignature*>& candidates) {
    std::set<std::size_t> counts;
    for (const BuiltinSignature* candidate : candidates) counts.insert(candidate->parameters.size());
    if (!counts.count(call.arguments.size())) {
      std::string expected;
      if (counts.size() == 1) {
        expected = std::to_string(*counts.begin());
      } else {
        std::size_t index = 0;
        for (std::size_t count : counts) {
          expected += (index == 0 ? "" : index + 1 == counts.size() ? " or " : ", ") + std::to_string(count);
          ++index;
        }
      }
      bool one = counts.size() == 1 && *counts.begin() == 1;
      diagnostics_.error(call.callee_range, "'" + call.callee + "' takes " + expected +
                                                (one ? " argument" : " arguments") + ", but " +
                                                std::to_string(call.arguments.size()) +
                                                (call.arguments.size() == 1 ? " was" : " were") + " given");
      return set_type(call, Type::error());
    }
    // In isl, would an isl+ signature have accepted these arguments?
    if (dialect_ == Dialect::isl && best_overload(builtin_overloads(call.callee, Dialect::isl_plus), call.arguments)) {
      diagnostics_.error(call.callee_range,
                         "'" + call.callee + "' with arguments " + argument_list(call.arguments) + isl_plus_hint);
      return set_type(call, Type::error());
    }
    std::vector<const BuiltinSignature*> same_count;
    for (const BuiltinSignature* candidate : candidates) {
      if (candidate->parameters.size() == call.arguments.size()) same_count.push_back(candidate);
    }
    if (same_count.size() == 1) {
      // Name the first argument that does not fit.
      const BuiltinSignature& only = *same_count.front();
      for (std::size_t i = 0; i < call.arguments.size(); ++i) {
        int cost = 0;
        const BuiltinParameter& parameter = only.parameters[i];
        if (argument_fits(call.arguments[i]->type, parameter, cost)) continue;
        const Type& argument = call.arguments[i]->type;
        std::string expected = parameter.array ? std::string("an array of ") + base_type_name(parameter.base) + "s"
                                               : std::string("a ") + base_type_name(parameter.base);
        std::string message = argument_name(call, i, parameter) + " must be " + expected + " of class " +
                              class_text(parameter.max_class) +
                              (parameter.max_class == DataClass::uniform ? "" : " or earlier") + ", not " +
                              argument.to_string();
        diagnostics_.error(call.arguments[i]->range, message);
        return set_type(call, Type::error());
      }
    }
    diagnostics_.error(call.callee_range,
                       "no signature of '" + call.callee + "' accepts " + argument_list(call.arguments));
    int shown = 0;
    for (const BuiltinSignature* candidate : same_count) {
      if (++shown > 8) break;
      diagnostics_.note({}, "candidate: " + candidate->signature_text());
    }
    set_type(call, Type::error());
  }

  void check_user_call(Call& call, const Symbol& symbol) {
    const FunctionDef& function = *symbol.function;
    call.function = &function;
    if (function.shader) {
      diagnostics_.error(call.callee_range, "'" + call.callee + "' is a shader and cannot be called");
      return set_type(call, Type::error());
    }
    if (&function == current_function_) {
      diagnostics_.error(call.callee_range, "recursive call to '" + call.callee +
                                                "': ISL functions cannot recurse (each call is expanded into passes)");
      return set_type(call, Type::error());
    }
    if (call.arguments.size() != function.parameters.size()) {
      diagnostics_.error(call.callee_range, "'" + call.callee + "' takes " +
                                                std::to_string(function.parameters.size()) +
                                                (function.parameters.size() == 1 ? " argument" : " arguments") +
                                                ", but " + std::to_string(call.arguments.size()) +
                                                (call.arguments.size() == 1 ? " was" : " were") + " given");
      diagnostics_.note(function.name_range, "'" + function.name + "' is defined here");
      return set_type(call, Type::error());
    }
    for (std::size_t i = 0; i < call.arguments.size(); ++i) {
      const VarDecl& parameter = *function.parameters[i];
      Type target = parameter.symbol ? parameter.symbol->type : parameter.declared;
      coerce(call.arguments[i], target,
             "argument " + std::to_string(i + 1) + " ('" + parameter.name + "') of '" + call.callee + "'");
    }
    set_type(call, function.result);
  }

  // ---------------------------------------------------------------- isl's varying forms (spec VII.A)
  // A varying operand in isl: FB, a varying variable, or a uniform/parameter value converted to varying.
  bool is_isl_varying_operand(const Expr& expr) const {
    if (expr.type.is_error()) return true;
    if (expr.kind == NodeKind::VariableRef) return true;
    if (expr.kind == NodeKind::Convert) return !static_cast<const Convert&>(expr).operand->type.is_varying();
    return false;
  }

  void require_isl_varying_operand(const Expr& expr, const std::string& what) {
    if (is_isl_varying_operand(expr)) return;
    diagnostics_.error(
        expr.range,
        "in isl " + what + " must be FB, a varying variable, or a uniform or parameter value" + isl_plus_hint);
  }

  // ---------------------------------------------------------------- statements
  void check_statement(StmtPtr& statement) {
    if (!statement || diagnostics_.limit_reached()) return;
    switch (statement->kind) {
      case NodeKind::Block: {
        ScopeGuard scope(*this);
        for (StmtPtr& inner : static_cast<Block&>(*statement).statements) check_statement(inner);
        return;
      }
      case NodeKind::VarDecl: check_declaration(static_cast<VarDecl&>(*statement), false); return;
      case NodeKind::Assign: check_assign(static_cast<Assign&>(*statement)); return;
      case NodeKind::If: check_if(static_cast<If&>(*statement)); return;
      case NodeKind::Repeat: check_repeat(static_cast<Repeat&>(*statement)); return;
      case NodeKind::While: check_while(static_cast<While&>(*statement)); return;
      case NodeKind::Return: check_return(static_cast<Return&>(*statement)); return;
      case NodeKind::CallStmt: check_call_statement(static_cast<CallStmt&>(*statement)); return;
      default: MPSHADE_UNREACHABLE(std::string("check_statement on ") + node_kind_name(statement->kind));
    }
  }

  void check_condition(ExprPtr& condition, const char* keyword) {
    check_expr(condition);
    if (condition->type.is_error()) return;
    if (condition->type.base != BaseType::relation) {
      diagnostics_.error(condition->range, std::string("the condition of '") + keyword +
                                               "' must be a relation (a comparison such as x > 0.5), not " +
                                               condition->type.to_string());
    }
  }

  void check_if(If& statement) {
    check_condition(statement.condition, "if");
    bool varying = statement.condition->type.is_varying() && statement.condition->type.base == BaseType::relation;
    if (varying) {
      ++varying_if_depth_;
      assigned_in_varying_if_.emplace_back();
    }
    {
      ScopeGuard scope(*this);
      check_statement(statement.then_branch);
    }
    {
      ScopeGuard scope(*this);
      check_statement(statement.else_branch);
    }
    if (varying) {
      std::vector<std::pair<const Symbol*, SourceRange>> assigned = std::move(assigned_in_varying_if_.back());
      assigned_in_varying_if_.pop_back();
      --varying_if_depth_;
      for (const auto& [symbol, at] : assigned) {
        if (declared_depth_[symbol] > varying_if_depth_) continue;  // declared inside this if
        if (!undefined_after_.count(symbol)) undefined_after_[symbol] = at;
        if (!assigned_in_varying_if_.empty()) assigned_in_varying_if_.back().emplace_back(symbol, at);
      }
    }
  }

  void check_count(ExprPtr& count, const char* keyword) {
    check_expr(count);
    const Type type = count->type;
    if (type.is_error()) return;
    if (type.base == BaseType::relation) {
      diagnostics_.error(count->range,
                         std::string("'") + keyword + "' takes a count, not a relation" +
                             (dialect_ == Dialect::isl_plus ? " (use while (relation) to loop on a condition)" : ""));
      return;
    }
    if (type.is_array() || type.base != BaseType::float_) {
      diagnostics_.error(count->range,
                         std::string("the count of '") + keyword + "' must be a float, not " + type.to_string());
      return;
    }
    // A varying count cannot reach here in isl: isl's only varying float is FB[i], refused outside
    // relations by check_index.
  }

  void check_repeat(Repeat& statement) {
    check_count(statement.count, "repeat");
    ScopeGuard scope(*this);
    check_statement(statement.body);
  }

  void check_while(While& statement) {
    if (dialect_ == Dialect::isl) {
      diagnostics_.error(statement.range, std::string("while loops are not part of isl") + isl_plus_hint);
    }
    check_condition(statement.condition, "while");
    bool varying = statement.condition->type.is_varying();
    if (varying) {
      ++varying_if_depth_;  // a varying loop masks pixels like a varying if
      assigned_in_varying_if_.emplace_back();
    }
    {
      ScopeGuard scope(*this);
      check_statement(statement.body);
    }
    if (varying) {
      assigned_in_varying_if_.pop_back();
      --varying_if_depth_;
    }
  }

  void check_return(Return& statement) {
    if (!current_function_) return;
    if (!statement.value) {
      diagnostics_.error(statement.range, "return needs a value (spec XI: 'return value;')");
      return;
    }
    check_expr(statement.value);
    if (statement.value->type.is_error()) return;
    const Type result = current_function_->result;
    if (!coerce(statement.value, result, "the return value of '" + current_function_->name + "'")) return;
    if (result.is_varying() && dialect_ == Dialect::isl) check_isl_fb_value(*statement.value, true, AssignOp::assign);
  }

  void check_call_statement(CallStmt& statement) {
    check_expr(statement.call);
    if (statement.call->kind != NodeKind::Call || statement.call->type.is_error()) return;
    const auto& call = static_cast<const Call&>(*statement.call);
    if (call.builtin && (call.builtin->flags & call_statement)) return;
    diagnostics_.error(statement.range,
                       "the result of '" + call.callee + "' is unused; assign it (FB = " + call.callee + "(...);)");
  }

  // ---- assignments ----
  enum class TargetKind { framebuffer, framebuffer_channels, varying_variable, value, invalid };
  struct Target {
    TargetKind kind = TargetKind::invalid;
    Type type = Type::error();
    const Symbol* root = nullptr;
  };

  // Finds the variable an lvalue expression assigns into, types the lvalue, and checks its form.
  Target check_target(ExprPtr& target, AssignOp op) {
    Target result;
    if (target->kind == NodeKind::ChannelMask) {
      auto& mask = static_cast<ChannelMask&>(*target);
      if (mask.base->kind == NodeKind::VariableRef) {
        auto& ref = static_cast<VariableRef&>(*mask.base);
        ref.symbol = lookup(ref.name);
        set_type(ref, ref.symbol ? ref.symbol->type : Type::error());
      } else {
        mark_checked_subtree(*mask.base);
      }
      if (!is_fb(*mask.base, fb_symbol_)) {
        diagnostics_.error(target->range, "channel masks (." + mask.channels + ") apply only to FB");
        set_type(mask, Type::error());
        return result;
      }
      static constexpr std::string_view order = "rgba";
      std::size_t next = 0;
      bool valid = !mask.channels.empty();
      unsigned bits = 0;
      for (char c : mask.channels) {
        std::size_t at = order.find(c, next);
        if (at == std::string_view::npos) {
          valid = false;
          break;
        }
        bits |= 1u << at;
        next = at + 1;
      }
      if (!valid) {
        diagnostics_.error(target->range, "invalid channel mask '." + mask.channels +
                                              "': use the letters r, g, b, a in that order, each at most once");
        set_type(mask, Type::error());
        return result;
      }
      mask.mask = bits;
      set_type(mask, Type::of(DataClass::varying, BaseType::color));
      result.kind = bits == 15 ? TargetKind::framebuffer : TargetKind::framebuffer_channels;
      result.type = mask.type;
      result.root = fb_symbol_;
      return result;
    }
    // Find the root variable under the indexes.
    std::vector<Index*> indexes;
    Expr* cursor = target.get();
    while (cursor->kind == NodeKind::Index) {
      indexes.push_back(static_cast<Index*>(cursor));
      cursor = static_cast<Index*>(cursor)->base.get();
    }
    if (cursor->kind != NodeKind::VariableRef) {
      diagnostics_.error(target->range, "cannot assign to this expression (assign to a variable, an element, or FB)");
      mark_checked_subtree(*target);
      return result;
    }
    auto& ref = static_cast<VariableRef&>(*cursor);
    const Symbol* symbol = lookup(ref.name);
    if (!symbol) {
      diagnostics_.error(ref.range, "use of undeclared identifier '" + ref.name + "'");
      mark_checked_subtree(*target);
      return result;
    }
    ref.symbol = symbol;
    set_type(ref, symbol->type);
    if (symbol->kind == Symbol::Kind::function) {
      diagnostics_.error(ref.range, "cannot assign to '" + ref.name + "': it is a function");
      mark_checked_subtree(*target);
      return result;
    }
    if (symbol == light_vector_symbol_ &&
        !(current_function_ && current_function_->shader && is_light_shader(*current_function_->shader))) {
      diagnostics_.error(ref.range, "lightVector can only be changed inside a light shader");
      mark_checked_subtree(*target);
      return result;
    }
    if (symbol->read_only) {
      diagnostics_.error(ref.range, "cannot assign to '" + ref.name + "': it is predefined and read-only");
      mark_checked_subtree(*target);
      return result;
    }
    result.root = symbol;
    const Type root = symbol->type;
    if (root.is_varying()) {
      if (!indexes.empty()) {
        diagnostics_.error(target->range, symbol == fb_symbol_
                                              ? "assign FB channels with a channel mask (FB.r = value), not FB[i]"
                                              : "varying colors cannot be set by element");
        mark_checked_subtree(*target);
        return result;
      }
      result.kind = symbol == fb_symbol_ ? TargetKind::framebuffer : TargetKind::varying_variable;
      result.type = root;
      return result;
    }
    // Type the index chain like an rvalue, then check what the spec lets one set by element.
    for (std::size_t i = indexes.size(); i-- > 0;) {  // the index nearest the variable first
      Index* step = indexes[i];
      check_expr(step->index);
      if (step->index->type.is_error()) {
        mark_checked_subtree(*target);
        return result;
      }
      if (!require_uniform_index(step->index, "an index of an assignment target")) {
        mark_checked_subtree(*target);
        return result;
      }
    }
    Type element = root;
    for (std::size_t depth = 0; depth < indexes.size(); ++depth) {
      Index& index = *indexes[indexes.size() - 1 - depth];
      if (element.is_array()) {
        element = element.element();
      } else if (element.base == BaseType::matrix) {
        element = Type::of(element.data_class, BaseType::color);
      } else if (element.base == BaseType::color) {
        element = Type::of(element.data_class, BaseType::float_);
      } else {
        diagnostics_.error(index.range, "cannot index " + element.to_string());
        mark_checked_subtree(*target);
        return result;
      }
      bool by_element = !(root.is_array() && depth == 0);
      if (root.data_class == DataClass::parameter && by_element) {
        diagnostics_.error(index.range, std::string("parameter ") + base_type_name(root.base) +
                                            " values cannot be set by element (spec VI.B, VI.C)");
        mark_checked_subtree(*target);
        return result;
      }
      set_type(index, element);
    }
    if (element.is_array()) {
      diagnostics_.error(target->range, "cannot assign a whole array; assign its elements");
      return result;
    }
    if (element.base == BaseType::string && op != AssignOp::assign) {
      diagnostics_.error(target->range, "strings can only be assigned with '='");
      return result;
    }
    if (element.base == BaseType::matrix && op == AssignOp::divide) {
      diagnostics_.error(target->range, "matrices cannot be divided ('/=' is not defined for matrices, spec V.C)");
      return result;
    }
    result.kind = TargetKind::value;
    result.type = element;
    return result;
  }

  void note_assignment(const Symbol* symbol, SourceRange at) {
    if (!symbol || symbol == fb_symbol_) return;
    if (varying_if_depth_ > declared_depth_[symbol]) {
      assigned_in_varying_if_.back().emplace_back(symbol, at);
    } else {
      undefined_after_.erase(symbol);
    }
  }

  void note_read(const Symbol& symbol, SourceRange at) {
    auto found = undefined_after_.find(&symbol);
    if (found == undefined_after_.end()) return;
    diagnostics_.warning(at, "'" + symbol.name +
                                 "' is read after a varying 'if' that assigns it; its value here is undefined "
                                 "(spec X: use it only inside the if)");
    diagnostics_.note(found->second, "assigned here, inside the varying 'if'");
    undefined_after_.erase(found);
  }

  // isl's forms of "FB op= value" (spec VII.A and the older forms of the figures).
  void check_isl_fb_value(const Expr& value, bool all_channels, AssignOp op) {
    if (value.type.is_error()) return;
    if (value.kind == NodeKind::Call) {
      const auto& call = static_cast<const Call&>(value);
      bool geometry = call.builtin && (call.builtin->flags & geometry_pass);
      if (!all_channels) {
        diagnostics_.error(value.range,
                           "the result of '" + call.callee +
                               "' can only be assigned to all of FB (spec VII.A: FB.r = f() is not allowed)");
      } else if (op != AssignOp::assign && !geometry) {
        diagnostics_.error(value.range, "'" + call.callee + "' can only be assigned with 'FB = " + call.callee +
                                            "(...)'; save FB in a variable first to combine (spec VII.A)");
      }
      return;
    }
    if (!is_isl_varying_operand(value)) {
      diagnostics_.error(value.range,
                         std::string("in isl the value assigned into FB must be FB, a varying variable, a varying "
                                     "function call, or a uniform or parameter value") +
                             isl_plus_hint);
    }
  }

  void check_assign(Assign& assign) {
    std::vector<Target> targets;
    for (ExprPtr& target : assign.targets) targets.push_back(check_target(target, assign.op));
    check_expr(assign.value);
    if (targets.size() > 1) {
      for (std::size_t i = 0; i < targets.size(); ++i) {
        if (targets[i].kind != TargetKind::value && targets[i].kind != TargetKind::invalid) {
          diagnostics_.error(assign.targets[i]->range,
                             "a chained assignment (a = b = value) can only set uniform and parameter values");
          return;
        }
      }
    }
    // Chained targets all receive the one value: it must suit each of them (checked against the first
    // that is valid; the checker converts it once, to that target's type).
    const Target* first = nullptr;
    for (const Target& target : targets) {
      if (target.kind != TargetKind::invalid) {
        first = &target;
        break;
      }
    }
    for (const Target& target : targets) note_assignment(target.root, assign.range);
    if (!first || assign.value->type.is_error()) return;
    const char* op = assign_op_spelling(assign.op);
    switch (first->kind) {
      case TargetKind::framebuffer:
      case TargetKind::framebuffer_channels: {
        if (assign.op == AssignOp::divide && dialect_ == Dialect::isl) {
          diagnostics_.error(assign.range, std::string("'FB /= value'") + isl_plus_hint +
                                               "; isl assigns into FB with =, +=, -= and *=");
          return;
        }
        if (!coerce(assign.value, first->type, std::string("the value assigned with '") + op + "' into FB")) return;
        if (dialect_ == Dialect::isl) {
          check_isl_fb_value(*assign.value, first->kind == TargetKind::framebuffer, assign.op);
        }
        return;
      }
      case TargetKind::varying_variable: {
        if (dialect_ == Dialect::isl) {
          if (assign.op != AssignOp::assign || !is_fb(*assign.value, fb_symbol_)) {
            diagnostics_.error(assign.range, "in isl a varying variable can only be assigned FB ('" +
                                                 first->root->name + " = FB', spec VII.A)" + isl_plus_hint);
          }
          return;
        }
        coerce(assign.value, first->type,
               std::string("the value assigned with '") + op + "' into '" + first->root->name + "'");
        return;
      }
      case TargetKind::value: {
        if (assign.value->type.is_varying()) {
          diagnostics_.error(assign.value->range, "cannot assign a varying value to " + first->type.to_string() + " '" +
                                                      first->root->name + "'");
          return;
        }
        coerce(assign.value, first->type,
               std::string("the value assigned with '") + op + "' into '" + first->root->name + "'");
        for (const Target& other : targets) {
          if (&other == first || other.kind != TargetKind::value) continue;
          if (!converts(assign.value->type, other.type)) {
            diagnostics_.error(assign.range, "the chained value (" + assign.value->type.to_string() +
                                                 ") cannot be assigned to " + other.type.to_string());
          }
        }
        return;
      }
      case TargetKind::invalid: return;
    }
  }

  // ---- declarations ----
  // The initial value of a declaration: an expression, or a list for arrays, colors and matrices.
  void check_initializer(ExprPtr& init, const Type& expected, const std::string& what) {
    if (init->kind != NodeKind::Aggregate) {
      if (expected.is_array()) {
        check_expr(init);
        if (!init->type.is_error())
          diagnostics_.error(init->range,
                             what + " must be a {…} list of " + std::to_string(expected.array_size) + " elements");
        return;
      }
      check_expr(init);
      coerce(init, expected, what);
      return;
    }
    auto& list = static_cast<Aggregate&>(*init);
    list.checked = true;
    if (expected.is_error()) {
      mark_checked_subtree(list);
      return;
    }
    if (expected.is_array()) {
      if (list.parenthesised) {
        diagnostics_.error(list.range, what + ": an array is initialised with {…}, not (…)");
        mark_checked_subtree(list);
        return;
      }
      if (expected.array_size != 0 && static_cast<int>(list.elements.size()) != expected.array_size) {
        diagnostics_.error(list.range, what + " has " + std::to_string(list.elements.size()) +
                                           " elements, but the array has " + std::to_string(expected.array_size));
      }
      for (std::size_t i = 0; i < list.elements.size(); ++i) {
        check_initializer(list.elements[i], expected.element(), "element " + std::to_string(i + 1) + " of " + what);
      }
      list.type = expected;
      if (list.type.array_size == 0) list.type.array_size = static_cast<int>(list.elements.size());
      return;
    }
    std::size_t needed = expected.base == BaseType::color ? 4 : expected.base == BaseType::matrix ? 16 : 0;
    if (needed == 0) {
      diagnostics_.error(list.range, what +
                                         ": a list initialises an array, a color (4 values) or a matrix (16 values), "
                                         "not a " +
                                         std::string(base_type_name(expected.base)));
      mark_checked_subtree(list);
      return;
    }
    if (expected.is_varying()) {
      diagnostics_.error(list.range, what + ": a varying value cannot be initialised with a list");
      mark_checked_subtree(list);
      return;
    }
    if (list.elements.size() != needed) {
      diagnostics_.error(list.range, what + ": a " + base_type_name(expected.base) + " list needs " +
                                         std::to_string(needed) + " values, not " +
                                         std::to_string(list.elements.size()));
      mark_checked_subtree(list);
      return;
    }
    DataClass data_class = DataClass::uniform;
    for (std::size_t i = 0; i < list.elements.size(); ++i) {
      check_initializer(list.elements[i], Type::of(expected.data_class, BaseType::float_),
                        "value " + std::to_string(i + 1) + " of " + what);
      data_class = join(data_class, list.elements[i]->type.data_class);
    }
    list.type = Type::of(data_class, expected.base);
    if (!(list.type == expected)) {
      ExprPtr& self = init;
      coerce(self, expected, what);
    }
  }

  void check_declaration(VarDecl& declaration, bool global) {
    Type type = declaration.declared;
    const std::string what = "the initial value of '" + declaration.name + "'";
    if (declaration.table_form) {
      // table name = { {r,g,b,a}, ... } is a uniform color array; a table of plain numbers a float array.
      auto* list = declaration.initializer && declaration.initializer->kind == NodeKind::Aggregate
                       ? static_cast<Aggregate*>(declaration.initializer.get())
                       : nullptr;
      bool colors = list && !list->elements.empty() && list->elements.front()->kind == NodeKind::Aggregate;
      int size = list ? static_cast<int>(list->elements.size()) : 0;
      if (size == 0) {
        diagnostics_.error(declaration.range, "table '" + declaration.name + "' has no entries");
        size = 1;
      }
      type = Type{DataClass::uniform, colors ? BaseType::color : BaseType::float_, size};
      if (list && !list->elements.empty()) {
        check_initializer(declaration.initializer, type, "table '" + declaration.name + "'");
      } else if (declaration.initializer) {
        check_expr_or_mark(declaration.initializer);
      }
    } else {
      bool valid_type = !type.is_error();
      if (type.base == BaseType::string && type.data_class != DataClass::uniform) {
        diagnostics_.error(declaration.range,
                           "strings are always uniform (spec III), not " + class_text(type.data_class));
        valid_type = false;
      } else if (type.is_varying() && type.is_array()) {
        diagnostics_.error(declaration.range, "there are no varying arrays");
        valid_type = false;
      } else if (type.is_varying() && type.base == BaseType::matrix) {
        diagnostics_.error(declaration.range, "there are no varying matrices");
        valid_type = false;
      } else if (type.is_varying() && type.base == BaseType::float_ && dialect_ == Dialect::isl) {
        diagnostics_.error(declaration.range, std::string("varying float variables") + isl_plus_hint +
                                                  "; isl's only varying type is varying color");
        valid_type = false;
      }
      if (type.array_size == 0) {
        auto* list = declaration.initializer && declaration.initializer->kind == NodeKind::Aggregate
                         ? static_cast<Aggregate*>(declaration.initializer.get())
                         : nullptr;
        if (!list) {
          diagnostics_.error(declaration.name_range,
                             "array '" + declaration.name + "' needs a size or a {…} list of initial values");
          valid_type = false;
        } else {
          type.array_size = static_cast<int>(std::max<std::size_t>(1, list->elements.size()));
        }
      }
      if (!valid_type) type = Type::error();
      if (declaration.initializer) {
        if (type.is_error()) {
          check_expr_or_mark(declaration.initializer);
        } else if (type.is_varying() && dialect_ == Dialect::isl &&
                   declaration.initializer->kind != NodeKind::Aggregate) {
          check_expr(declaration.initializer);
          if (!declaration.initializer->type.is_error() && !is_fb(*declaration.initializer, fb_symbol_)) {
            diagnostics_.error(declaration.initializer->range,
                               "in isl a varying variable can only be initialised with FB (varying color a = FB;)" +
                                   std::string(isl_plus_hint));
          }
        } else {
          check_initializer(declaration.initializer, type, what);
        }
      }
    }
    Symbol& symbol = new_symbol(Symbol::Kind::variable, declaration.name, type, declaration.name_range);
    symbol.declaration = &declaration;
    symbol.global = global;
    declaration.symbol = &symbol;
    declare(symbol, declaration.name_range);
  }

  void check_expr_or_mark(ExprPtr& expr) {
    if (expr->kind == NodeKind::Aggregate) {
      mark_checked_subtree(*expr);
    } else {
      check_expr(expr);
    }
  }

  // ---- functions ----
  void check_function(FunctionDef& function) {
    if (function.shader) {
      if (shader_) {
        diagnostics_.error(function.name_range, "only one shader can be defined per file (spec II.A); '" +
                                                    shader_->name + "' is already defined");
        diagnostics_.note(shader_->name_range, "first shader defined here");
      } else {
        shader_ = &function;
        program_.shader = &function;
      }
    } else {
      const Type& result = function.result;
      if (result.is_varying() && result.base != BaseType::color) {
        diagnostics_.error(function.range, std::string("a function can return varying color, not varying ") +
                                               base_type_name(result.base));
      }
      if (result.base == BaseType::string && result.data_class != DataClass::uniform) {
        diagnostics_.error(function.range, "strings are always uniform (spec III)");
      }
    }
    if (is_builtin_name(function.name)) {
      diagnostics_.error(function.name_range, "'" + function.name + "' is a built-in function and cannot be redefined");
    }
    Symbol& symbol = new_symbol(Symbol::Kind::function, function.name, function.result, function.name_range);
    symbol.function = &function;
    symbol.global = true;
    declare(symbol, function.name_range);

    current_function_ = &function;
    ScopeGuard scope(*this);
    for (auto& parameter : function.parameters) {
      Type type = parameter->declared;
      if (type.is_varying()) {
        diagnostics_.error(parameter->range,
                           "formal parameter '" + parameter->name +
                               "' cannot be varying (spec XI: formal parameters are uniform or parameter)");
        type = Type::error();
      } else if (type.base == BaseType::string && type.data_class != DataClass::uniform) {
        diagnostics_.error(parameter->range, "strings are always uniform (spec III)");
        type = Type::error();
      }
      if (type.is_array() && type.array_size == 0) {
        auto* list = parameter->initializer && parameter->initializer->kind == NodeKind::Aggregate
                         ? static_cast<Aggregate*>(parameter->initializer.get())
                         : nullptr;
        type.array_size = list ? static_cast<int>(std::max<std::size_t>(1, list->elements.size())) : 1;
      }
      if (!parameter->initializer) {
        diagnostics_.error(parameter->name_range, "formal parameter '" + parameter->name +
                                                      "' needs a default value (spec XI: initial values are required)");
      } else if (type.is_error()) {
        check_expr_or_mark(parameter->initializer);
      } else {
        check_initializer(parameter->initializer, type, "the default value of '" + parameter->name + "'");
      }
      Symbol& formal = new_symbol(Symbol::Kind::formal_parameter, parameter->name, type, parameter->name_range);
      formal.declaration = parameter.get();
      parameter->symbol = &formal;
      declare(formal, parameter->name_range);
    }
    if (function.body) {
      auto& statements = function.body->statements;
      bool returns = false;
      for (std::size_t i = 0; i < statements.size(); ++i) {
        if (statements[i]->kind == NodeKind::Return) {
          if (i + 1 != statements.size()) {
            diagnostics_.error(statements[i]->range, "return can only be the last statement of a function (spec XI)");
          }
          returns = true;
        } else {
          report_nested_returns(*statements[i]);
        }
        check_statement(statements[i]);
      }
      if (!returns && !function.result.is_varying() && !function.result.is_error()) {
        diagnostics_.error(function.name_range,
                           "function '" + function.name + "' returning " + function.result.to_string() +
                               " must end with 'return value;' (only varying color functions may omit it)");
      }
    }
    current_function_ = nullptr;
    undefined_after_.clear();
  }

  void report_nested_returns(const Stmt& statement) {
    switch (statement.kind) {
      case NodeKind::Return:
        diagnostics_.error(statement.range, "return can only be the last statement of a function (spec XI)");
        return;
      case NodeKind::Block:
        for (const StmtPtr& inner : static_cast<const Block&>(statement).statements) report_nested_returns(*inner);
        return;
      case NodeKind::If: {
        const auto& branch = static_cast<const If&>(statement);
        if (branch.then_branch) report_nested_returns(*branch.then_branch);
        if (branch.else_branch) report_nested_returns(*branch.else_branch);
        return;
      }
      case NodeKind::Repeat:
        if (static_cast<const Repeat&>(statement).body)
          report_nested_returns(*static_cast<const Repeat&>(statement).body);
        return;
      case NodeKind::While:
        if (static_cast<const While&>(statement).body)
          report_nested_returns(*static_cast<const While&>(statement).body);
        return;
      default: return;
    }
  }

  TypedProgram& program_;
  const Dialect dialect_;
  Diagnostics& diagnostics_;
  std::vector<std::unordered_map<std::string, const Symbol*>> scopes_;
  const Symbol* fb_symbol_ = nullptr;
  const Symbol* light_vector_symbol_ = nullptr;
  const FunctionDef* shader_ = nullptr;
  const FunctionDef* current_function_ = nullptr;
  // Varying-if bookkeeping for the "undefined after a varying if" warning (spec X).
  int varying_if_depth_ = 0;
  std::unordered_map<const Symbol*, int> declared_depth_;
  std::vector<std::vector<std::pair<const Symbol*, SourceRange>>> assigned_in_varying_if_;
  std::unordered_map<const Symbol*, SourceRange> undefined_after_;
};

}  // namespace

TypedProgram check(std::unique_ptr<ast::Program> program, Dialect dialect, Diagnostics& diagnostics) {
  MPSHADE_ASSERT(program != nullptr, "check needs a program");
  TypedProgram typed;
  typed.ast = std::move(program);
  typed.dialect = dialect;
  Checker(typed, diagnostics).run();
  return typed;
}

}  // namespace mpshade::lang
