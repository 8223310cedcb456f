// The ISL syntax tree. The parser builds it with every Type unset; the checker fills in types,
// resolves names and calls, and inserts Convert nodes for implicit conversions, so that the checked
// tree (the "typed AST") states every conversion the spec implies. Nothing folds values into it:
// folded uniform values live beside it (fold.h), so the fp64 reference can evaluate it unchanged.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/lang/source_manager.h"
#include "core/lang/types.h"

namespace mpshade::lang {

struct BuiltinSignature;

namespace ast {

enum class NodeKind : unsigned char {
#define MPSHADE_AST_EXPR(Name) Name,
#define MPSHADE_AST_STMT(Name) Name,
#define MPSHADE_AST_DECL(Name) Name,
#define MPSHADE_AST_TOP(Name) Name,
#include "core/lang/ast_nodes.def"
};

const char* node_kind_name(NodeKind kind);

struct Node {
  Node(NodeKind kind, SourceRange range) : kind(kind), range(range) {}
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const NodeKind kind;
  SourceRange range;
};

struct Expr : Node {
  using Node::Node;
  Type type = Type::error();  // set by the checker; error until then
  bool checked = false;       // whether the checker has typed this node
};
using ExprPtr = std::unique_ptr<Expr>;

struct Stmt : Node {
  using Node::Node;
};
using StmtPtr = std::unique_ptr<Stmt>;

struct VarDecl;
struct FunctionDef;

enum class ShaderKind : unsigned char { surface, atmosphere, ambientlight, distantlight, pointlight };
const char* shader_kind_name(ShaderKind kind);
bool is_light_shader(ShaderKind kind);

// What a name refers to, once the checker has resolved it.
struct Symbol {
  enum class Kind : unsigned char { variable, formal_parameter, predefined, function };
  Kind kind = Kind::variable;
  std::string name;
  Type type;                              // for functions: the result type
  SourceRange declared_at;                // invalid for predefined names
  const VarDecl* declaration = nullptr;   // variables and formal parameters
  const FunctionDef* function = nullptr;  // functions
  bool read_only = false;                 // pi, shadermatrix, ...; lightVector outside light shaders
  bool global = false;                    // declared at file scope (outside every function)
};

// ---- expressions ----

struct FloatLiteral : Expr {
  FloatLiteral(SourceRange range, double value, std::string spelling)
      : Expr(NodeKind::FloatLiteral, range), value(value), spelling(std::move(spelling)) {}
  double value;
  std::string spelling;  // as written: printers keep 0x1F as 0x1F
};

struct StringLiteral : Expr {
  StringLiteral(SourceRange range, std::string value) : Expr(NodeKind::StringLiteral, range), value(std::move(value)) {}
  std::string value;  // escapes decoded
};

struct VariableRef : Expr {
  VariableRef(SourceRange range, std::string name) : Expr(NodeKind::VariableRef, range), name(std::move(name)) {}
  std::string name;
  const Symbol* symbol = nullptr;  // set by the checker
};

// FB.C: the channels r, g, b, a in that order, each at most once (spec VII.A).
struct ChannelMask : Expr {
  ChannelMask(SourceRange range, ExprPtr base, std::string channels)
      : Expr(NodeKind::ChannelMask, range), base(std::move(base)), channels(std::move(channels)) {}
  ExprPtr base;
  std::string channels;  // "rgb"
  unsigned mask = 0;     // bit 0 red ... bit 3 alpha, set by the checker
};

enum class UnaryOp : unsigned char { negate, logical_not };
enum class BinaryOp : unsigned char {
  add,
  subtract,
  multiply,
  divide,
  equal,
  not_equal,
  less,
  less_equal,
  greater,
  greater_equal,
  logical_and,
  logical_or
};
const char* unary_op_spelling(UnaryOp op);
const char* binary_op_spelling(BinaryOp op);
bool is_comparison(BinaryOp op);
bool is_logical(BinaryOp op);
// Binding strength used by parser and printers: || 1, && 2, == != 3, < <= > >= 4, + - 5, * / 6.
int binary_op_precedence(BinaryOp op);

struct Unary : Expr {
  Unary(SourceRange range, UnaryOp op, ExprPtr operand)
      : Expr(NodeKind::Unary, range), op(op), operand(std::move(operand)) {}
  UnaryOp op;
  ExprPtr operand;
};

struct Binary : Expr {
  Binary(SourceRange range, BinaryOp op, ExprPtr left, ExprPtr right)
      : Expr(NodeKind::Binary, range), op(op), left(std::move(left)), right(std::move(right)) {}
  BinaryOp op;
  ExprPtr left;
  ExprPtr right;
};

// base[index]: a color channel, a matrix row, an array element, FB[channel].
struct Index : Expr {
  Index(SourceRange range, ExprPtr base, ExprPtr index)
      : Expr(NodeKind::Index, range), base(std::move(base)), index(std::move(index)) {}
  ExprPtr base;
  ExprPtr index;
};

struct Call : Expr {
  Call(SourceRange range, std::string callee, SourceRange callee_range, std::vector<ExprPtr> arguments)
      : Expr(NodeKind::Call, range),
        callee(std::move(callee)),
        callee_range(callee_range),
        arguments(std::move(arguments)) {}
  std::string callee;
  SourceRange callee_range;
  std::vector<ExprPtr> arguments;
  // Set by the checker: exactly one of them for a valid call.
  const BuiltinSignature* builtin = nullptr;
  const FunctionDef* function = nullptr;
  // The older form of the paper's figures this call was written in, if any: "bare name" (FB = diffuse),
  // "FB argument" (lookup(FB, t), transform(FB, m): the FB argument is dropped by the checker).
  std::string older_form;
};

struct Aggregate : Expr {
  Aggregate(SourceRange range, std::vector<ExprPtr> elements, bool parenthesised)
      : Expr(NodeKind::Aggregate, range), elements(std::move(elements)), parenthesised(parenthesised) {}
  std::vector<ExprPtr> elements;
  bool parenthesised;  // (a, b, ...) of the paper's bump shader, rather than {a, b, ...}
};

// An implicit conversion made explicit by the checker. `type` is the target; the operand keeps its own.
// clamps: the parameter -> varying conversion of isl clamps every channel to [0,1] (spec VII.A).
struct Convert : Expr {
  Convert(SourceRange range, ExprPtr operand, bool clamps)
      : Expr(NodeKind::Convert, range), operand(std::move(operand)), clamps(clamps) {}
  ExprPtr operand;
  bool clamps;
};

struct ErrorExpr : Expr {
  explicit ErrorExpr(SourceRange range) : Expr(NodeKind::ErrorExpr, range) {}
};

// ---- statements ----

struct Block : Stmt {
  explicit Block(SourceRange range) : Stmt(NodeKind::Block, range) {}
  std::vector<StmtPtr> statements;
};

enum class AssignOp : unsigned char { assign, add, subtract, multiply, divide };
const char* assign_op_spelling(AssignOp op);

struct Assign : Stmt {
  Assign(SourceRange range, AssignOp op, std::vector<ExprPtr> targets, ExprPtr value)
      : Stmt(NodeKind::Assign, range), op(op), targets(std::move(targets)), value(std::move(value)) {}
  AssignOp op;
  std::vector<ExprPtr> targets;  // more than one only in the older chained form a = b = value
  ExprPtr value;
};

struct If : Stmt {
  If(SourceRange range, ExprPtr condition, StmtPtr then_branch, StmtPtr else_branch)
      : Stmt(NodeKind::If, range),
        condition(std::move(condition)),
        then_branch(std::move(then_branch)),
        else_branch(std::move(else_branch)) {}
  ExprPtr condition;
  StmtPtr then_branch;
  StmtPtr else_branch;  // may be null
};

struct Repeat : Stmt {
  Repeat(SourceRange range, ExprPtr count, StmtPtr body)
      : Stmt(NodeKind::Repeat, range), count(std::move(count)), body(std::move(body)) {}
  ExprPtr count;
  StmtPtr body;
};

struct While : Stmt {
  While(SourceRange range, ExprPtr condition, StmtPtr body)
      : Stmt(NodeKind::While, range), condition(std::move(condition)), body(std::move(body)) {}
  ExprPtr condition;
  StmtPtr body;
};

struct Return : Stmt {
  Return(SourceRange range, ExprPtr value) : Stmt(NodeKind::Return, range), value(std::move(value)) {}
  ExprPtr value;
};

struct CallStmt : Stmt {
  CallStmt(SourceRange range, ExprPtr call) : Stmt(NodeKind::CallStmt, range), call(std::move(call)) {}
  ExprPtr call;
};

// A declaration of one name: a statement in a block, a global, or a formal parameter.
struct VarDecl : Stmt {
  VarDecl(SourceRange range, Type declared, std::string name, SourceRange name_range)
      : Stmt(NodeKind::VarDecl, range), declared(declared), name(std::move(name)), name_range(name_range) {}
  Type declared;  // array_size 0 means "[]": size taken from the initialiser by the checker
  std::string name;
  SourceRange name_range;
  ExprPtr initializer;              // may be null
  bool table_form = false;          // older form: table name = { {r,g,b,a}, ... };
  bool shares_declaration = false;  // older form: a later name of "varying color a, b, c;"
  const Symbol* symbol = nullptr;   // set by the checker
};

// ---- top level ----

struct FunctionDef : Node {
  FunctionDef(SourceRange range, std::string name, SourceRange name_range)
      : Node(NodeKind::FunctionDef, range), name(std::move(name)), name_range(name_range) {}
  std::optional<ShaderKind> shader;  // set for shaders; ordinary functions have a result type instead
  Type result;                       // varying color for shaders
  std::string name;
  SourceRange name_range;
  std::vector<std::unique_ptr<VarDecl>> parameters;
  std::unique_ptr<Block> body;
};

struct Program : Node {
  explicit Program(SourceRange range) : Node(NodeKind::Program, range) {}
  // Globals (VarDecl) and functions (FunctionDef) in source order.
  std::vector<std::unique_ptr<Node>> items;
};

// A deep copy of an expression tree, checker annotations included (the embedded API reuses values).
ExprPtr clone(const Expr& expr);

}  // namespace ast
}  // namespace mpshade::lang
