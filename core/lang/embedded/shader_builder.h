// The embedded C++ form of ISL (after McCool, Qin and Popa, "Shader Metaprogramming"): C++ operators
// and functions build the same syntax tree the parser builds, and print_isl() turns it back into ISL
// source. The corpus generator writes shaders with it:
//
//   embedded::ShaderBuilder shader(ast::ShaderKind::surface, "speckle");
//   auto scale = shader.parameter(DataClass::uniform, BaseType::float_, "s", 0.5);
//   shader.assign(shader.fb(), embedded::texture("noise"));
//   shader.assign(shader.fb(), ast::AssignOp::multiply, embedded::color(1, 1, 1, 1) * scale);
//   std::string isl = shader.source();
//
// Nothing here type-checks: the tree goes through lang::check like parsed source, so generated
// shaders obey exactly the rules hand-written ones do.
#pragma once

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/lang/ast.h"

namespace mpshade::lang::embedded {

// An expression under construction. Copies share the (immutable) tree; it is cloned into each
// statement that uses it, so one Expression can appear in many places.
class Expression {
 public:
  Expression(double number);  // NOLINT(google-explicit-constructor): 0.5 * x must read as ISL does
  Expression(int number);     // NOLINT(google-explicit-constructor)
  explicit Expression(ast::ExprPtr tree);

  // A fresh copy of the tree, for a new parent.
  ast::ExprPtr tree() const;

  // c[i], m[i][j], FB[channel], a[i].
  Expression operator[](const Expression& index) const;

 private:
  std::shared_ptr<const ast::Expr> tree_;
};

Expression operator-(const Expression& operand);
Expression operator!(const Expression& operand);
Expression operator+(const Expression& left, const Expression& right);
Expression operator-(const Expression& left, const Expression& right);
Expression operator*(const Expression& left, const Expression& right);
Expression operator/(const Expression& left, const Expression& right);
Expression operator==(const Expression& left, const Expression& right);
Expression operator!=(const Expression& left, const Expression& right);
Expression operator<(const Expression& left, const Expression& right);
Expression operator<=(const Expression& left, const Expression& right);
Expression operator>(const Expression& left, const Expression& right);
Expression operator>=(const Expression& left, const Expression& right);
Expression operator&&(const Expression& left, const Expression& right);
Expression operator||(const Expression& left, const Expression& right);

Expression string_literal(std::string text);
Expression variable(std::string name);
// Any function, built-in or user-defined: call("smoothstep", {a, b, x}).
Expression call(std::string name, const std::vector<Expression>& arguments = {});
// The common built-ins, for readability.
Expression color(const Expression& r, const Expression& g, const Expression& b, const Expression& a);
Expression texture(std::string name);
Expression texture(std::string name, const Expression& xform);
Expression diffuse();
Expression specular(const Expression& exponent);

// Builds one file: globals, functions, and (usually) one shader, statement by statement.
class ShaderBuilder {
 public:
  ShaderBuilder(ast::ShaderKind kind, std::string name);
  // A file without a shader (a header of functions and globals).
  ShaderBuilder();

  // A formal parameter of the shader (spec XI: a default value is required).
  Expression parameter(DataClass data_class, BaseType base, std::string name, const Expression& default_value);
  // A local variable of the current block (or a global, outside every function), with an optional
  // initial value. Returns a reference to it.
  Expression declare(DataClass data_class, BaseType base, std::string name,
                     std::optional<Expression> initial = std::nullopt);
  Expression declare_array(DataClass data_class, BaseType base, std::string name,
                           const std::vector<Expression>& elements);

  Expression fb() const;                               // FB
  Expression fb_channels(std::string channels) const;  // FB.rgb

  void assign(const Expression& target, const Expression& value);
  void assign(const Expression& target, ast::AssignOp op, const Expression& value);
  void call_statement(const Expression& call);

  void begin_if(const Expression& condition);
  void begin_else();
  void end_if();
  void begin_repeat(const Expression& count);
  void end_repeat();
  void begin_while(const Expression& condition);  // isl+
  void end_while();
  void return_value(const Expression& value);

  // A user function: statements added until end_function go into its body.
  void begin_function(DataClass data_class, BaseType result, std::string name);
  Expression function_parameter(DataClass data_class, BaseType base, std::string name, const Expression& default_value);
  void end_function();

  // The finished syntax tree (unchecked). The builder can keep building afterwards.
  std::unique_ptr<ast::Program> build() const;
  // The finished shader as ISL source text.
  std::string source() const;

 private:
  ast::Block& current_block();
  void add(ast::StmtPtr statement);
  std::unique_ptr<ast::FunctionDef>& current_function();

  std::vector<std::unique_ptr<ast::VarDecl>> globals_;
  std::vector<std::unique_ptr<ast::FunctionDef>> functions_;  // in order; the shader last
  std::unique_ptr<ast::FunctionDef> shader_;
  std::unique_ptr<ast::FunctionDef> open_function_;
  // Open if / repeat / while statements, innermost last, with the block being filled.
  struct Open {
    ast::Stmt* statement;
    ast::Block* block;
  };
  std::vector<Open> open_;
};

}  // namespace mpshade::lang::embedded
