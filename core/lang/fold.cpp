// Uniform folding by abstract execution of the uniform part of the shader (see fold.h).
#include "core/lang/fold.h"

#include <cmath>
#include <numbers>

#include "core/lang/builtins.h"
#include "core/support/internal_error.h"

namespace mpshade::lang {

namespace {

using namespace ast;
using MaybeValue = std::optional<Value>;

class Folder {
 public:
  Folder(const TypedProgram& program, const UniformInputs& inputs, Diagnostics& diagnostics, FoldResult& result)
      : program_(program), inputs_(inputs), diagnostics_(diagnostics), result_(result) {}

  void run() {
    frames_.emplace_back();  // globals
    for (const auto& item : program_.ast->items) {
      if (item->kind == NodeKind::VarDecl) execute(static_cast<const VarDecl&>(*item));
    }
    const FunctionDef* shader = program_.shader;
    if (!shader || !shader->body) return;
    frames_.emplace_back();
    for (const auto& parameter : shader->parameters) {
      MaybeValue value;
      auto given = inputs_.shader_arguments.find(parameter->name);
      if (given != inputs_.shader_arguments.end()) {
        value = given->second;
        if (parameter->initializer) evaluate(*parameter->initializer);  // still annotate the default
      } else if (parameter->initializer) {
        value = evaluate(*parameter->initializer);
      }
      bind(parameter->symbol,
           parameter->symbol && parameter->symbol->type.data_class == DataClass::uniform ? value : std::nullopt);
    }
    execute(*shader->body);
    frames_.pop_back();
  }

 private:
  // ---------------------------------------------------------------- environment
  void bind(const Symbol* symbol, MaybeValue value) {
    if (symbol) frames_.back()[symbol] = std::move(value);
  }
  MaybeValue* slot(const Symbol* symbol) {
    auto local = frames_.back().find(symbol);
    if (local != frames_.back().end()) return &local->second;
    auto global = frames_.front().find(symbol);
    if (global != frames_.front().end()) return &global->second;
    return nullptr;
  }

  bool spend() {
    if (steps_ >= inputs_.step_budget) {
      if (result_.complete) {
        diagnostics_.warning(current_range_, "uniform folding stopped after " + std::to_string(inputs_.step_budget) +
                                                 " steps; the remaining uniform values are left to run time");
      }
      result_.complete = false;
      return false;
    }
    ++steps_;
    return true;
  }

  void record(const Expr& expr, const Value& value) {
    if (result_.varies.count(&expr)) return;
    auto [found, inserted] = result_.values.emplace(&expr, value);
    if (!inserted && !found->second.same_as(value)) {
      result_.values.erase(found);
      result_.varies.insert(&expr);
    }
  }

  // ---------------------------------------------------------------- expressions
  MaybeValue evaluate(const Expr& expr) {
    if (!spend()) return std::nullopt;
    MaybeValue value = compute(expr);
    if (value && expr.type.data_class == DataClass::uniform && !expr.type.is_error()) record(expr, *value);
    if (expr.type.data_class != DataClass::uniform) return std::nullopt;  // parameters stay symbolic
    return value;
  }

  MaybeValue predefined(const std::string& name) {
    if (name == "pi") return Value::of_float(std::numbers::pi);
    auto number = [](const std::optional<double>& x) -> MaybeValue {
      if (!x) return std::nullopt;
      return Value::of_float(*x);
    };
    if (name == "numambientlights") return number(inputs_.numambientlights);
    if (name == "numdirectlights") return number(inputs_.numdirectlights);
    if (name == "frame") return number(inputs_.frame);
    if (name == "time") return number(inputs_.time);
    if (name == "objectmatrix" && inputs_.objectmatrix) {
      Value matrix = Value::identity_matrix();
      matrix.numbers = *inputs_.objectmatrix;
      return matrix;
    }
    return std::nullopt;
  }

  MaybeValue compute(const Expr& expr) {
    switch (expr.kind) {
      case NodeKind::FloatLiteral: return Value::of_float(static_cast<const FloatLiteral&>(expr).value);
      case NodeKind::StringLiteral: return Value::of_string(static_cast<const StringLiteral&>(expr).value);
      case NodeKind::VariableRef: {
        const auto& ref = static_cast<const VariableRef&>(expr);
        if (!ref.symbol || ref.symbol->type.data_class != DataClass::uniform) return std::nullopt;
        if (ref.symbol->kind == Symbol::Kind::predefined) return predefined(ref.name);
        MaybeValue* value = slot(ref.symbol);
        return value ? *value : std::nullopt;
      }
      case NodeKind::Unary: {
        const auto& unary = static_cast<const Unary&>(expr);
        MaybeValue operand = evaluate(*unary.operand);
        if (!operand) return std::nullopt;
        return unary_value(unary.op, *operand);
      }
      case NodeKind::Binary: return binary(static_cast<const Binary&>(expr));
      case NodeKind::Index: return index(static_cast<const Index&>(expr));
      case NodeKind::Call: return call(static_cast<const Call&>(expr));
      case NodeKind::Aggregate: {
        const auto& list = static_cast<const Aggregate&>(expr);
        std::vector<Value> elements;
        bool known = true;
        for (const ExprPtr& element : list.elements) {
          MaybeValue value = evaluate(*element);
          if (!value) known = false;
          if (value) elements.push_back(*value);
        }
        if (!known) return std::nullopt;
        Value value;
        value.base = list.type.base;
        if (list.type.is_array()) {
          value.is_array = true;
          value.elements = std::move(elements);
        } else {
          for (std::size_t i = 0; i < elements.size() && i < 16; ++i) value.numbers[i] = elements[i].numbers[0];
        }
        return value;
      }
      case NodeKind::Convert: {
        const auto& convert = static_cast<const Convert&>(expr);
        MaybeValue operand = evaluate(*convert.operand);
        if (!operand || convert.type.data_class != DataClass::uniform) return std::nullopt;
        return convert_value(*operand, convert.type.base);
      }
      case NodeKind::ChannelMask:
      case NodeKind::ErrorExpr: return std::nullopt;
      default: MPSHADE_UNREACHABLE(std::string("fold of ") + node_kind_name(expr.kind));
    }
  }

  MaybeValue binary(const Binary& binary) {
    MaybeValue left = evaluate(*binary.left);
    if (binary.op == BinaryOp::logical_and && left && !left->truth()) {
      evaluate(*binary.right);  // still annotate
      return Value::of_relation(false);
    }
    MaybeValue right = evaluate(*binary.right);
    if (!left || !right) return std::nullopt;
    bool divided_by_zero = false;
    Value result = binary_value(binary.op, *left, *right, &divided_by_zero);
    if (divided_by_zero && warned_.insert(&binary).second) {
      diagnostics_.warning(binary.range, "division by zero in a uniform expression (the result is infinite or NaN)");
    }
    return result;
  }

  // Warns once per expression about a problem of value arithmetic (the spec: behaviour undefined).
  void warn_once(const Expr& at, const std::string& problem) {
    if (warned_.insert(&at).second) diagnostics_.warning(at.range, problem);
  }

  MaybeValue index(const Index& index) {
    // um[i][j] is element floor(4i + j) of um (spec V.A), not channel floor(j) of row floor(i).
    if (index.base->kind == NodeKind::Index) {
      const auto& inner = static_cast<const Index&>(*index.base);
      if (!inner.base->type.is_array() && inner.base->type.base == BaseType::matrix &&
          inner.base->type.data_class == DataClass::uniform && index.type.data_class == DataClass::uniform) {
        MaybeValue matrix = evaluate(*inner.base);
        MaybeValue row = evaluate(*inner.index);
        MaybeValue column = evaluate(*index.index);
        if (!matrix || !row || !column) return std::nullopt;
        auto element = matrix_element_value(*matrix, row->scalar(), column->scalar());
        if (auto* problem = std::get_if<std::string>(&element)) {
          warn_once(index, *problem);
          return std::nullopt;
        }
        return std::get<Value>(element);
      }
    }
    MaybeValue base = evaluate(*index.base);
    MaybeValue at = evaluate(*index.index);
    if (index.base->type.is_varying() && at) {
      // FB[channel] in a varying relation: the compiler must know the channel.
      double channel = std::floor(at->scalar());
      if (!(channel >= 0 && channel <= 3) && warned_.insert(index.index.get()).second) {
        diagnostics_.error(index.index->range,
                           "framebuffer channel index " + at->to_string() + " is not 0 (red) to 3 (alpha)");
      }
      return std::nullopt;
    }
    if (!base || !at) return std::nullopt;
    if (!base->is_array && base->base != BaseType::color && base->base != BaseType::matrix) return std::nullopt;
    auto element = index_value(*base, at->scalar());
    if (auto* problem = std::get_if<std::string>(&element)) {
      warn_once(*index.index, *problem);
      return std::nullopt;
    }
    return std::get<Value>(element);
  }

  MaybeValue call(const Call& call) {
    std::vector<MaybeValue> arguments;
    for (const ExprPtr& argument : call.arguments) arguments.push_back(evaluate(*argument));
    if (call.function) return call_user_function(*call.function, arguments);
    if (!call.builtin || call.type.data_class != DataClass::uniform) return std::nullopt;
    std::vector<Value> known;
    for (const MaybeValue& argument : arguments) {
      if (!argument) return std::nullopt;
      known.push_back(*argument);
    }
    return evaluate_builtin(*call.builtin, known);
  }

  MaybeValue call_user_function(const FunctionDef& function, const std::vector<MaybeValue>& arguments) {
    if (!function.body || frames_.size() > 200) return std::nullopt;
    frames_.emplace_back();
    for (std::size_t i = 0; i < function.parameters.size() && i < arguments.size(); ++i) {
      bind(function.parameters[i]->symbol, arguments[i]);
    }
    MaybeValue returned;
    for (const StmtPtr& statement : function.body->statements) {
      if (statement->kind == NodeKind::Return) {
        const auto& value = static_cast<const Return&>(*statement).value;
        if (value) returned = evaluate(*value);
      } else {
        execute(*statement);
      }
    }
    frames_.pop_back();
    if (function.result.data_class != DataClass::uniform) return std::nullopt;
    return returned;
  }

  // ---------------------------------------------------------------- statements
  // Forgets what is known of every uniform variable a statement may assign (its effect is unknown:
  // a parameter or varying condition, an unknown repeat count).
  void forget_assigned(const Stmt& statement) {
    switch (statement.kind) {
      case NodeKind::Assign:
        for (const ExprPtr& target : static_cast<const Assign&>(statement).targets) {
          const Expr* root = target.get();
          while (root->kind == NodeKind::Index) root = static_cast<const Index*>(root)->base.get();
          if (root->kind == NodeKind::VariableRef) {
            if (MaybeValue* value = slot(static_cast<const VariableRef*>(root)->symbol)) value->reset();
          }
        }
        return;
      case NodeKind::Block:
        for (const StmtPtr& inner : static_cast<const Block&>(statement).statements) forget_assigned(*inner);
        return;
      case NodeKind::If: {
        const auto& branch = static_cast<const If&>(statement);
        if (branch.then_branch) forget_assigned(*branch.then_branch);
        if (branch.else_branch) forget_assigned(*branch.else_branch);
        return;
      }
      case NodeKind::Repeat:
        if (static_cast<const Repeat&>(statement).body) forget_assigned(*static_cast<const Repeat&>(statement).body);
        return;
      case NodeKind::While:
        if (static_cast<const While&>(statement).body) forget_assigned(*static_cast<const While&>(statement).body);
        return;
      default: return;
    }
  }

  void execute(const Stmt& statement) {
    if (!result_.complete) return;
    current_range_ = statement.range;
    switch (statement.kind) {
      case NodeKind::Block:
        for (const StmtPtr& inner : static_cast<const Block&>(statement).statements) execute(*inner);
        return;
      case NodeKind::VarDecl: {
        const auto& declaration = static_cast<const VarDecl&>(statement);
        MaybeValue value;
        if (declaration.initializer) value = evaluate(*declaration.initializer);
        bool uniform = declaration.symbol && declaration.symbol->type.data_class == DataClass::uniform;
        bind(declaration.symbol, uniform ? value : std::nullopt);
        return;
      }
      case NodeKind::Assign: return assign(static_cast<const Assign&>(statement));
      case NodeKind::If: {
        const auto& branch = static_cast<const If&>(statement);
        MaybeValue condition = evaluate(*branch.condition);
        if (condition && branch.condition->type.data_class == DataClass::uniform) {
          const Stmt* taken = condition->truth() ? branch.then_branch.get() : branch.else_branch.get();
          if (taken) execute(*taken);
          return;
        }
        // Parameter or varying condition: both branches run on some frame or pixel.
        if (branch.then_branch) execute(*branch.then_branch);
        if (branch.else_branch) execute(*branch.else_branch);
        forget_assigned(statement);
        return;
      }
      case NodeKind::Repeat: {
        const auto& loop = static_cast<const Repeat&>(statement);
        MaybeValue count = evaluate(*loop.count);
        if (!loop.body) return;
        if (count && loop.count->type.data_class == DataClass::uniform) {
          double times = std::max(0.0, std::floor(count->scalar()));
          if (times > static_cast<double>(inputs_.step_budget)) {
            diagnostics_.warning(loop.count->range, "repeat count " + count->to_string() + " is too large to unroll");
            result_.complete = false;
            return;
          }
          for (double i = 0; i < times && result_.complete; ++i) execute(*loop.body);
          return;
        }
        forget_assigned(*loop.body);
        execute(*loop.body);
        forget_assigned(*loop.body);
        return;
      }
      case NodeKind::While: {
        const auto& loop = static_cast<const While&>(statement);
        if (!loop.body) return;
        forget_assigned(*loop.body);
        evaluate(*loop.condition);
        execute(*loop.body);
        forget_assigned(*loop.body);
        return;
      }
      case NodeKind::Return: {
        const auto& value = static_cast<const Return&>(statement).value;
        if (value) evaluate(*value);
        return;
      }
      case NodeKind::CallStmt: evaluate(*static_cast<const CallStmt&>(statement).call); return;
      default: MPSHADE_UNREACHABLE(std::string("execute of ") + node_kind_name(statement.kind));
    }
  }

  void assign(const Assign& assign) {
    MaybeValue value = evaluate(*assign.value);
    for (const ExprPtr& target : assign.targets) {
      std::vector<const Index*> path;
      const Expr* root = target.get();
      while (root->kind == NodeKind::Index) {
        path.push_back(static_cast<const Index*>(root));
        root = static_cast<const Index*>(root)->base.get();
      }
      if (root->kind != NodeKind::VariableRef) continue;
      const Symbol* symbol = static_cast<const VariableRef*>(root)->symbol;
      if (!symbol || symbol->type.data_class != DataClass::uniform) {
        for (const Index* step : path) evaluate(*step->index);
        continue;
      }
      MaybeValue* stored = slot(symbol);
      if (!stored) continue;
      std::vector<MaybeValue> indexes;
      for (std::size_t i = path.size(); i-- > 0;) indexes.push_back(evaluate(*path[i]->index));  // outermost first
      if (value && indexes.empty() && assign.op == AssignOp::assign) {
        *stored = convert_value(*value, target->type.base);  // a whole assignment needs no previous value
        continue;
      }
      if (!value || !*stored) {
        stored->reset();
        continue;
      }
      std::vector<double> at;
      for (const MaybeValue& index : indexes) {
        if (index) at.push_back(index->scalar());
      }
      if (at.size() != indexes.size()) {
        stored->reset();
        continue;
      }
      std::string problem = store_value(**stored, at, assign.op, convert_value(*value, target->type.base));
      if (!problem.empty()) {
        warn_once(*target, problem);
        stored->reset();
      }
    }
  }

  const TypedProgram& program_;
  const UniformInputs& inputs_;
  Diagnostics& diagnostics_;
  FoldResult& result_;
  std::vector<std::unordered_map<const Symbol*, MaybeValue>> frames_;
  std::unordered_set<const Expr*> warned_;
  std::size_t steps_ = 0;
  SourceRange current_range_;
};

}  // namespace

FoldResult fold_uniforms(const TypedProgram& program, const UniformInputs& inputs, Diagnostics& diagnostics) {
  FoldResult result;
  Folder(program, inputs, diagnostics, result).run();
  return result;
}

}  // namespace mpshade::lang
