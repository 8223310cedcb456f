// The embedded C++ form: operator overloading builds ast nodes (no source ranges: they come from C++).
#include "core/lang/embedded/shader_builder.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/lang/source_printer.h"
#include "core/support/internal_error.h"

namespace mpshade::lang::embedded {

using namespace ast;

namespace {

// The shortest spelling that reads back to exactly `number` (%.17g always does; shorter when it can).
std::string spelling_of(double number) {
  MPSHADE_ASSERT(std::isfinite(number) && number >= 0, "embedded literal must be finite and non-negative here");
  char text[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, number);
    if (std::strtod(text, nullptr) == number) break;
  }
  std::string spelled = text;
  // ISL has no "1e+20" sign-less forms problem: "DeSD" allows a sign, so %g output parses as is.
  // Whole numbers below 1e15 read better in full: 20, not the equally short "2e+01".
  if (spelled.find('e') != std::string::npos && number < 1e15 && number == std::floor(number)) {
    std::snprintf(text, sizeof text, "%.0f", number);
    spelled = text;
  }
  return spelled;
}

ExprPtr literal(double number) {
  if (number < 0 || (number == 0 && std::signbit(number))) {
    // ISL has no negative literals: -x is negation of x.
    return std::make_unique<Unary>(SourceRange{}, UnaryOp::negate, literal(-number));
  }
  return std::make_unique<FloatLiteral>(SourceRange{}, number, spelling_of(number));
}

Expression binary(BinaryOp op, const Expression& left, const Expression& right) {
  return Expression(std::make_unique<Binary>(SourceRange{}, op, left.tree(), right.tree()));
}

}  // namespace

Expression::Expression(double number) : tree_(literal(number)) {}
Expression::Expression(int number) : tree_(literal(number)) {}
Expression::Expression(ExprPtr tree) : tree_(std::move(tree)) { MPSHADE_ASSERT(tree_ != nullptr, "null expression"); }

ExprPtr Expression::tree() const { return clone(*tree_); }

Expression Expression::operator[](const Expression& index) const {
  return Expression(std::make_unique<Index>(SourceRange{}, tree(), index.tree()));
}

Expression operator-(const Expression& operand) {
  return Expression(std::make_unique<Unary>(SourceRange{}, UnaryOp::negate, operand.tree()));
}
Expression operator!(const Expression& operand) {
  return Expression(std::make_unique<Unary>(SourceRange{}, UnaryOp::logical_not, operand.tree()));
}
Expression operator+(const Expression& l, const Expression& r) { return binary(BinaryOp::add, l, r); }
Expression operator-(const Expression& l, const Expression& r) { return binary(BinaryOp::subtract, l, r); }
Expression operator*(const Expression& l, const Expression& r) { return binary(BinaryOp::multiply, l, r); }
Expression operator/(const Expression& l, const Expression& r) { return binary(BinaryOp::divide, l, r); }
Expression operator==(const Expression& l, const Expression& r) { return binary(BinaryOp::equal, l, r); }
Expression operator!=(const Expression& l, const Expression& r) { return binary(BinaryOp::not_equal, l, r); }
Expression operator<(const Expression& l, const Expression& r) { return binary(BinaryOp::less, l, r); }
Expression operator<=(const Expression& l, const Expression& r) { return binary(BinaryOp::less_equal, l, r); }
Expression operator>(const Expression& l, const Expression& r) { return binary(BinaryOp::greater, l, r); }
Expression operator>=(const Expression& l, const Expression& r) { return binary(BinaryOp::greater_equal, l, r); }
Expression operator&&(const Expression& l, const Expression& r) { return binary(BinaryOp::logical_and, l, r); }
Expression operator||(const Expression& l, const Expression& r) { return binary(BinaryOp::logical_or, l, r); }

Expression string_literal(std::string text) {
  return Expression(std::make_unique<StringLiteral>(SourceRange{}, std::move(text)));
}
Expression variable(std::string name) {
  return Expression(std::make_unique<VariableRef>(SourceRange{}, std::move(name)));
}
Expression call(std::string name, const std::vector<Expression>& arguments) {
  std::vector<ExprPtr> trees;
  trees.reserve(arguments.size());
  for (const Expression& argument : arguments) trees.push_back(argument.tree());
  return Expression(std::make_unique<Call>(SourceRange{}, std::move(name), SourceRange{}, std::move(trees)));
}
Expression color(const Expression& r, const Expression& g, const Expression& b, const Expression& a) {
  return call("color", {r, g, b, a});
}
Expression texture(std::string name) { return call("texture", {string_literal(std::move(name))}); }
Expression texture(std::string name, const Expression& xform) {
  return call("texture", {string_literal(std::move(name)), xform});
}
Expression diffuse() { return call("diffuse"); }
Expression specular(const Expression& exponent) { return call("specular", {exponent}); }

// ---------------------------------------------------------------- ShaderBuilder

ShaderBuilder::ShaderBuilder(ShaderKind kind, std::string name) {
  shader_ = std::make_unique<FunctionDef>(SourceRange{}, std::move(name), SourceRange{});
  shader_->shader = kind;
  shader_->result = Type::of(DataClass::varying, BaseType::color);
  shader_->body = std::make_unique<Block>(SourceRange{});
}

ShaderBuilder::ShaderBuilder() = default;

std::unique_ptr<FunctionDef>& ShaderBuilder::current_function() { return open_function_ ? open_function_ : shader_; }

Block& ShaderBuilder::current_block() {
  if (!open_.empty()) return *open_.back().block;
  std::unique_ptr<FunctionDef>& function = current_function();
  MPSHADE_ASSERT(function != nullptr, "statement outside every function");
  return *function->body;
}

void ShaderBuilder::add(StmtPtr statement) { current_block().statements.push_back(std::move(statement)); }

Expression ShaderBuilder::parameter(DataClass data_class, BaseType base, std::string name, const Expression& value) {
  MPSHADE_ASSERT(shader_ != nullptr, "parameter() needs a shader");
  auto declaration = std::make_unique<VarDecl>(SourceRange{}, Type::of(data_class, base), name, SourceRange{});
  declaration->initializer = value.tree();
  shader_->parameters.push_back(std::move(declaration));
  return variable(std::move(name));
}

Expression ShaderBuilder::declare(DataClass data_class, BaseType base, std::string name,
                                  std::optional<Expression> initial) {
  auto declaration = std::make_unique<VarDecl>(SourceRange{}, Type::of(data_class, base), name, SourceRange{});
  if (initial) declaration->initializer = initial->tree();
  bool at_file_scope = open_.empty() && !open_function_ && !shader_;
  if (at_file_scope) {
    globals_.push_back(std::move(declaration));
  } else {
    add(std::move(declaration));
  }
  return variable(std::move(name));
}

Expression ShaderBuilder::declare_array(DataClass data_class, BaseType base, std::string name,
                                        const std::vector<Expression>& elements) {
  Type type = Type::of(data_class, base);
  type.array_size = static_cast<int>(elements.size());
  auto declaration = std::make_unique<VarDecl>(SourceRange{}, type, name, SourceRange{});
  std::vector<ExprPtr> trees;
  trees.reserve(elements.size());
  for (const Expression& element : elements) trees.push_back(element.tree());
  declaration->initializer = std::make_unique<Aggregate>(SourceRange{}, std::move(trees), false);
  bool at_file_scope = open_.empty() && !open_function_ && !shader_;
  if (at_file_scope) {
    globals_.push_back(std::move(declaration));
  } else {
    add(std::move(declaration));
  }
  return variable(std::move(name));
}

Expression ShaderBuilder::fb() const { return variable("FB"); }

Expression ShaderBuilder::fb_channels(std::string channels) const {
  return Expression(std::make_unique<ChannelMask>(SourceRange{}, fb().tree(), std::move(channels)));
}

void ShaderBuilder::assign(const Expression& target, const Expression& value) {
  assign(target, AssignOp::assign, value);
}

void ShaderBuilder::assign(const Expression& target, AssignOp op, const Expression& value) {
  std::vector<ExprPtr> targets;
  targets.push_back(target.tree());
  add(std::make_unique<Assign>(SourceRange{}, op, std::move(targets), value.tree()));
}

void ShaderBuilder::call_statement(const Expression& call) {
  add(std::make_unique<CallStmt>(SourceRange{}, call.tree()));
}

void ShaderBuilder::begin_if(const Expression& condition) {
  auto block = std::make_unique<Block>(SourceRange{});
  Block* inner = block.get();
  auto statement = std::make_unique<If>(SourceRange{}, condition.tree(), std::move(block), nullptr);
  If* raw = statement.get();
  add(std::move(statement));
  open_.push_back(Open{raw, inner});
}

void ShaderBuilder::begin_else() {
  MPSHADE_ASSERT(!open_.empty() && open_.back().statement->kind == NodeKind::If, "begin_else without begin_if");
  auto& statement = static_cast<If&>(*open_.back().statement);
  MPSHADE_ASSERT(statement.else_branch == nullptr, "two begin_else for one if");
  auto block = std::make_unique<Block>(SourceRange{});
  open_.back().block = block.get();
  statement.else_branch = std::move(block);
}

void ShaderBuilder::end_if() {
  MPSHADE_ASSERT(!open_.empty() && open_.back().statement->kind == NodeKind::If, "end_if without begin_if");
  open_.pop_back();
}

void ShaderBuilder::begin_repeat(const Expression& count) {
  auto block = std::make_unique<Block>(SourceRange{});
  Block* inner = block.get();
  auto statement = std::make_unique<Repeat>(SourceRange{}, count.tree(), std::move(block));
  Repeat* raw = statement.get();
  add(std::move(statement));
  open_.push_back(Open{raw, inner});
}

void ShaderBuilder::end_repeat() {
  MPSHADE_ASSERT(!open_.empty() && open_.back().statement->kind == NodeKind::Repeat, "end_repeat without begin_repeat");
  open_.pop_back();
}

void ShaderBuilder::begin_while(const Expression& condition) {
  auto block = std::make_unique<Block>(SourceRange{});
  Block* inner = block.get();
  auto statement = std::make_unique<While>(SourceRange{}, condition.tree(), std::move(block));
  While* raw = statement.get();
  add(std::move(statement));
  open_.push_back(Open{raw, inner});
}

void ShaderBuilder::end_while() {
  MPSHADE_ASSERT(!open_.empty() && open_.back().statement->kind == NodeKind::While, "end_while without begin_while");
  open_.pop_back();
}

void ShaderBuilder::return_value(const Expression& value) {
  add(std::make_unique<Return>(SourceRange{}, value.tree()));
}

void ShaderBuilder::begin_function(DataClass data_class, BaseType result, std::string name) {
  MPSHADE_ASSERT(!open_function_ && open_.empty(), "functions cannot nest");
  open_function_ = std::make_unique<FunctionDef>(SourceRange{}, std::move(name), SourceRange{});
  open_function_->result = Type::of(data_class, result);
  open_function_->body = std::make_unique<Block>(SourceRange{});
}

Expression ShaderBuilder::function_parameter(DataClass data_class, BaseType base, std::string name,
                                             const Expression& default_value) {
  MPSHADE_ASSERT(open_function_ != nullptr, "function_parameter outside begin_function");
  auto declaration = std::make_unique<VarDecl>(SourceRange{}, Type::of(data_class, base), name, SourceRange{});
  declaration->initializer = default_value.tree();
  open_function_->parameters.push_back(std::move(declaration));
  return variable(std::move(name));
}

void ShaderBuilder::end_function() {
  MPSHADE_ASSERT(open_function_ != nullptr && open_.empty(), "end_function without begin_function");
  functions_.push_back(std::move(open_function_));
}

namespace {

std::unique_ptr<Stmt> clone_statement(const Stmt& statement);

std::unique_ptr<Block> clone_block(const Block& block) {
  auto copy = std::make_unique<Block>(block.range);
  for (const StmtPtr& inner : block.statements) copy->statements.push_back(clone_statement(*inner));
  return copy;
}

std::unique_ptr<VarDecl> clone_declaration(const VarDecl& declaration) {
  auto copy =
      std::make_unique<VarDecl>(declaration.range, declaration.declared, declaration.name, declaration.name_range);
  if (declaration.initializer) copy->initializer = clone(*declaration.initializer);
  copy->table_form = declaration.table_form;
  return copy;
}

std::unique_ptr<Stmt> clone_statement(const Stmt& statement) {
  switch (statement.kind) {
    case NodeKind::Block: return clone_block(static_cast<const Block&>(statement));
    case NodeKind::VarDecl: return clone_declaration(static_cast<const VarDecl&>(statement));
    case NodeKind::Assign: {
      const auto& assign = static_cast<const Assign&>(statement);
      std::vector<ExprPtr> targets;
      for (const ExprPtr& target : assign.targets) targets.push_back(clone(*target));
      return std::make_unique<Assign>(assign.range, assign.op, std::move(targets), clone(*assign.value));
    }
    case NodeKind::If: {
      const auto& branch = static_cast<const If&>(statement);
      return std::make_unique<If>(branch.range, clone(*branch.condition), clone_statement(*branch.then_branch),
                                  branch.else_branch ? clone_statement(*branch.else_branch) : nullptr);
    }
    case NodeKind::Repeat: {
      const auto& loop = static_cast<const Repeat&>(statement);
      return std::make_unique<Repeat>(loop.range, clone(*loop.count), clone_statement(*loop.body));
    }
    case NodeKind::While: {
      const auto& loop = static_cast<const While&>(statement);
      return std::make_unique<While>(loop.range, clone(*loop.condition), clone_statement(*loop.body));
    }
    case NodeKind::Return: {
      const auto& ret = static_cast<const Return&>(statement);
      return std::make_unique<Return>(ret.range, ret.value ? clone(*ret.value) : nullptr);
    }
    case NodeKind::CallStmt:
      return std::make_unique<CallStmt>(statement.range, clone(*static_cast<const CallStmt&>(statement).call));
    default: MPSHADE_UNREACHABLE("clone of a non-statement");
  }
}

std::unique_ptr<FunctionDef> clone_function(const FunctionDef& function) {
  auto copy = std::make_unique<FunctionDef>(function.range, function.name, function.name_range);
  copy->shader = function.shader;
  copy->result = function.result;
  for (const auto& parameter : function.parameters) copy->parameters.push_back(clone_declaration(*parameter));
  copy->body = clone_block(*function.body);
  return copy;
}

}  // namespace

std::unique_ptr<Program> ShaderBuilder::build() const {
  MPSHADE_ASSERT(open_.empty() && !open_function_, "build() with an open if, loop or function");
  auto program = std::make_unique<Program>(SourceRange{});
  for (const auto& global : globals_) program->items.push_back(clone_declaration(*global));
  for (const auto& function : functions_) program->items.push_back(clone_function(*function));
  if (shader_) program->items.push_back(clone_function(*shader_));
  return program;
}

std::string ShaderBuilder::source() const { return print_isl(*build()); }

}  // namespace mpshade::lang::embedded
