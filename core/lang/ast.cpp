// Names of node kinds and operators, and the deep copy of expressions.
#include "core/lang/ast.h"

#include "core/lang/ast_visitor.h"
#include "core/support/internal_error.h"

namespace mpshade::lang::ast {

const char* node_kind_name(NodeKind kind) {
  static constexpr const char* names[] = {
#define MPSHADE_AST_EXPR(Name) #Name,
#define MPSHADE_AST_STMT(Name) #Name,
#define MPSHADE_AST_DECL(Name) #Name,
#define MPSHADE_AST_TOP(Name) #Name,
#include "core/lang/ast_nodes.def"
  };
  return names[static_cast<int>(kind)];
}

const char* shader_kind_name(ShaderKind kind) {
  switch (kind) {
    case ShaderKind::surface: return "surface";
    case ShaderKind::atmosphere: return "atmosphere";
    case ShaderKind::ambientlight: return "ambientlight";
    case ShaderKind::distantlight: return "distantlight";
    case ShaderKind::pointlight: return "pointlight";
  }
  return "?";
}

bool is_light_shader(ShaderKind kind) {
  return kind == ShaderKind::ambientlight || kind == ShaderKind::distantlight || kind == ShaderKind::pointlight;
}

const char* unary_op_spelling(UnaryOp op) { return op == UnaryOp::negate ? "-" : "!"; }

const char* binary_op_spelling(BinaryOp op) {
  switch (op) {
    case BinaryOp::add: return "+";
    case BinaryOp::subtract: return "-";
    case BinaryOp::multiply: return "*";
    case BinaryOp::divide: return "/";
    case BinaryOp::equal: return "==";
    case BinaryOp::not_equal: return "!=";
    case BinaryOp::less: return "<";
    case BinaryOp::less_equal: return "<=";
    case BinaryOp::greater: return ">";
    case BinaryOp::greater_equal: return ">=";
    case BinaryOp::logical_and: return "&&";
    case BinaryOp::logical_or: return "||";
  }
  return "?";
}

bool is_comparison(BinaryOp op) { return op >= BinaryOp::equal && op <= BinaryOp::greater_equal; }
bool is_logical(BinaryOp op) { return op == BinaryOp::logical_and || op == BinaryOp::logical_or; }

int binary_op_precedence(BinaryOp op) {
  switch (op) {
    case BinaryOp::logical_or: return 1;
    case BinaryOp::logical_and: return 2;
    case BinaryOp::equal:
    case BinaryOp::not_equal: return 3;
    case BinaryOp::less:
    case BinaryOp::less_equal:
    case BinaryOp::greater:
    case BinaryOp::greater_equal: return 4;
    case BinaryOp::add:
    case BinaryOp::subtract: return 5;
    case BinaryOp::multiply:
    case BinaryOp::divide: return 6;
  }
  return 0;
}

const char* assign_op_spelling(AssignOp op) {
  switch (op) {
    case AssignOp::assign: return "=";
    case AssignOp::add: return "+=";
    case AssignOp::subtract: return "-=";
    case AssignOp::multiply: return "*=";
    case AssignOp::divide: return "/=";
  }
  return "?";
}

namespace {

class ExprCloner : public ConstVisitor<ExprCloner, ExprPtr> {
 public:
  template <typename T>
  ExprPtr finish(const Expr& from, std::unique_ptr<T> to) {
    to->type = from.type;
    to->checked = from.checked;
    return to;
  }
  ExprPtr copy(const ExprPtr& expr) { return expr ? dispatch(*expr) : nullptr; }

  ExprPtr visit(const FloatLiteral& e) {
    return finish(e, std::make_unique<FloatLiteral>(e.range, e.value, e.spelling));
  }
  ExprPtr visit(const StringLiteral& e) { return finish(e, std::make_unique<StringLiteral>(e.range, e.value)); }
  ExprPtr visit(const VariableRef& e) {
    auto out = std::make_unique<VariableRef>(e.range, e.name);
    out->symbol = e.symbol;
    return finish(e, std::move(out));
  }
  ExprPtr visit(const ChannelMask& e) {
    auto out = std::make_unique<ChannelMask>(e.range, copy(e.base), e.channels);
    out->mask = e.mask;
    return finish(e, std::move(out));
  }
  ExprPtr visit(const Unary& e) { return finish(e, std::make_unique<Unary>(e.range, e.op, copy(e.operand))); }
  ExprPtr visit(const Binary& e) {
    return finish(e, std::make_unique<Binary>(e.range, e.op, copy(e.left), copy(e.right)));
  }
  ExprPtr visit(const Index& e) { return finish(e, std::make_unique<Index>(e.range, copy(e.base), copy(e.index))); }
  ExprPtr visit(const Call& e) {
    std::vector<ExprPtr> arguments;
    for (const ExprPtr& argument : e.arguments) arguments.push_back(copy(argument));
    auto out = std::make_unique<Call>(e.range, e.callee, e.callee_range, std::move(arguments));
    out->builtin = e.builtin;
    out->function = e.function;
    out->older_form = e.older_form;
    return finish(e, std::move(out));
  }
  ExprPtr visit(const Aggregate& e) {
    std::vector<ExprPtr> elements;
    for (const ExprPtr& element : e.elements) elements.push_back(copy(element));
    return finish(e, std::make_unique<Aggregate>(e.range, std::move(elements), e.parenthesised));
  }
  ExprPtr visit(const Convert& e) { return finish(e, std::make_unique<Convert>(e.range, copy(e.operand), e.clamps)); }
  ExprPtr visit(const ErrorExpr& e) { return finish(e, std::make_unique<ErrorExpr>(e.range)); }
  ExprPtr visit(const Node& node) {
    MPSHADE_UNREACHABLE(std::string("clone of a non-expression ") + node_kind_name(node.kind));
  }
};

}  // namespace

ExprPtr clone(const Expr& expr) { return ExprCloner().dispatch(expr); }

}  // namespace mpshade::lang::ast
