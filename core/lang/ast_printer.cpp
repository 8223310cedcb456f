// The indented tree dump, dispatched over every node kind of ast_nodes.def.
#include "core/lang/ast_printer.h"

#include <cstdio>

#include "core/lang/ast_visitor.h"
#include "core/lang/builtins.h"

namespace mpshade::lang {

namespace {

using namespace ast;

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte >= 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", byte);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

class Printer : public ConstVisitor<Printer> {
 public:
  std::string out;

  void child(const Node* node, const char* role = nullptr) {
    ++depth_;
    if (role) line(std::string("(") + role + ")");
    if (node) {
      if (role) ++depth_;
      dispatch(*node);
      if (role) --depth_;
    } else {
      line("<none>");
    }
    --depth_;
  }

  void visit(const FloatLiteral& e) { expr(e, e.spelling); }
  void visit(const StringLiteral& e) { expr(e, quoted(e.value)); }
  void visit(const VariableRef& e) { expr(e, "'" + e.name + "'"); }
  void visit(const ChannelMask& e) {
    expr(e, "." + e.channels);
    child(e.base.get());
  }
  void visit(const Unary& e) {
    expr(e, std::string("'") + unary_op_spelling(e.op) + "'");
    child(e.operand.get());
  }
  void visit(const Binary& e) {
    expr(e, std::string("'") + binary_op_spelling(e.op) + "'");
    child(e.left.get());
    child(e.right.get());
  }
  void visit(const Index& e) {
    expr(e, "");
    child(e.base.get());
    child(e.index.get());
  }
  void visit(const Call& e) {
    std::string attributes = "'" + e.callee + "'";
    if (e.builtin) attributes += " builtin";
    if (e.function) attributes += " user";
    if (!e.older_form.empty()) attributes += " older-form=" + quoted(e.older_form);
    expr(e, attributes);
    for (const ExprPtr& argument : e.arguments) child(argument.get());
  }
  void visit(const Aggregate& e) {
    expr(e, e.parenthesised ? "parenthesised" : "braced");
    for (const ExprPtr& element : e.elements) child(element.get());
  }
  void visit(const Convert& e) {
    expr(e, e.clamps ? "clamp[0,1]" : "");
    child(e.operand.get());
  }
  void visit(const ErrorExpr& e) { expr(e, ""); }

  void visit(const Block& s) {
    node(s, "");
    for (const StmtPtr& statement : s.statements) child(statement.get());
  }
  void visit(const Assign& s) {
    node(s, std::string("op='") + assign_op_spelling(s.op) + "'");
    for (const ExprPtr& target : s.targets) child(target.get(), "target");
    child(s.value.get(), "value");
  }
  void visit(const If& s) {
    node(s, "");
    child(s.condition.get(), "condition");
    child(s.then_branch.get(), "then");
    if (s.else_branch) child(s.else_branch.get(), "else");
  }
  void visit(const Repeat& s) {
    node(s, "");
    child(s.count.get(), "count");
    child(s.body.get(), "body");
  }
  void visit(const While& s) {
    node(s, "");
    child(s.condition.get(), "condition");
    child(s.body.get(), "body");
  }
  void visit(const Return& s) {
    node(s, "");
    child(s.value.get());
  }
  void visit(const CallStmt& s) {
    node(s, "");
    child(s.call.get());
  }
  void visit(const VarDecl& d) {
    std::string attributes = "'" + d.name + "' " + (d.symbol ? d.symbol->type.to_string() : d.declared.to_string());
    if (d.table_form) attributes += " table";
    if (d.shares_declaration) attributes += " shared-declaration";
    node(d, attributes);
    if (d.initializer) child(d.initializer.get(), "initializer");
  }
  void visit(const FunctionDef& f) {
    std::string attributes = f.shader ? std::string(shader_kind_name(*f.shader)) : f.result.to_string();
    node(f, attributes + " '" + f.name + "'");
    for (const auto& parameter : f.parameters) child(parameter.get(), "parameter");
    child(f.body.get(), "body");
  }
  void visit(const Program& p) {
    node(p, "");
    for (const auto& item : p.items) child(item.get());
  }

 private:
  void line(const std::string& text) { out += std::string(static_cast<std::size_t>(depth_) * 2, ' ') + text + "\n"; }
  void node(const Node& n, const std::string& attributes) {
    std::string text = node_kind_name(n.kind);
    if (n.range.valid()) text += " " + std::to_string(n.range.begin.line) + ":" + std::to_string(n.range.begin.column);
    if (!attributes.empty()) text += " " + attributes;
    line(text);
  }
  void expr(const Expr& e, const std::string& attributes) {
    std::string text = attributes;
    if (e.checked) text += (text.empty() ? ": " : " : ") + e.type.to_string();
    node(e, text);
  }
  int depth_ = 0;
};

}  // namespace

std::string dump_ast(const ast::Node& root) {
  Printer printer;
  printer.dispatch(root);
  return printer.out;
}

}  // namespace mpshade::lang
