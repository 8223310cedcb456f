// ISL source from a syntax tree, with the fewest parentheses that keep the tree's shape.
#include "core/lang/source_printer.h"

#include <cstdio>

#include "core/lang/ast_visitor.h"

namespace mpshade::lang {

namespace {

using namespace ast;

std::string string_literal(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (byte < 0x20 || byte == 0x7f) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\%03o", byte);
          out += escape;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string type_text(const Type& type) {
  return std::string(data_class_name(type.data_class)) + " " + base_type_name(type.base);
}

class SourcePrinter : public ConstVisitor<SourcePrinter, std::string> {
 public:
  // Expressions return their text; `context` is the precedence the surrounding operator needs.
  std::string expression(const Expr& e, int context = 0) {
    std::string text = dispatch(e);
    int own = precedence(e);
    return own < context ? "(" + text + ")" : text;
  }

  static int precedence(const Expr& e) {
    if (e.kind == NodeKind::Binary) return binary_op_precedence(static_cast<const Binary&>(e).op);
    if (e.kind == NodeKind::Unary) return 7;
    if (e.kind == NodeKind::Convert) return precedence(*static_cast<const Convert&>(e).operand);
    if (e.kind == NodeKind::FloatLiteral && static_cast<const FloatLiteral&>(e).spelling.starts_with("-")) return 7;
    return 8;
  }

  std::string visit(const FloatLiteral& e) { return e.spelling; }
  std::string visit(const StringLiteral& e) { return string_literal(e.value); }
  std::string visit(const VariableRef& e) { return e.name; }
  std::string visit(const ChannelMask& e) { return expression(*e.base, 8) + "." + e.channels; }
  std::string visit(const Unary& e) { return std::string(unary_op_spelling(e.op)) + expression(*e.operand, 7); }
  std::string visit(const Binary& e) {
    int own = binary_op_precedence(e.op);
    // Left-associative: the right operand needs parentheses at equal precedence.
    return expression(*e.left, own) + " " + binary_op_spelling(e.op) + " " + expression(*e.right, own + 1);
  }
  std::string visit(const Index& e) { return expression(*e.base, 8) + "[" + expression(*e.index) + "]"; }
  std::string visit(const Call& e) {
    if (e.older_form == "bare name") return e.callee;
    std::string out = e.callee + "(";
    if (e.older_form == "FB argument") out += "FB, ";
    for (std::size_t i = 0; i < e.arguments.size(); ++i) out += (i ? ", " : "") + expression(*e.arguments[i]);
    return out + ")";
  }
  std::string visit(const Aggregate& e) {
    std::string out = e.parenthesised ? "(" : "{";
    for (std::size_t i = 0; i < e.elements.size(); ++i) out += (i ? ", " : "") + expression(*e.elements[i]);
    return out + (e.parenthesised ? ")" : "}");
  }
  std::string visit(const Convert& e) { return dispatch(*e.operand); }
  std::string visit(const ErrorExpr&) { return "<error>"; }

  // Statements append to `out`.
  std::string visit(const Block& s) {
    line("{");
    ++indent_;
    for (const StmtPtr& statement : s.statements) dispatch(*statement);
    --indent_;
    line("}");
    return {};
  }
  std::string visit(const Assign& s) {
    std::string text;
    for (const ExprPtr& target : s.targets) text += expression(*target) + " " + assign_op_spelling(s.op) + " ";
    line(text + expression(*s.value) + ";");
    return {};
  }
  std::string visit(const If& s) {
    line("if (" + expression(*s.condition) + ")");
    body(s.then_branch.get());
    if (s.else_branch) {
      line("else");
      body(s.else_branch.get());
    }
    return {};
  }
  std::string visit(const Repeat& s) {
    line("repeat (" + expression(*s.count) + ")");
    body(s.body.get());
    return {};
  }
  std::string visit(const While& s) {
    line("while (" + expression(*s.condition) + ")");
    body(s.body.get());
    return {};
  }
  std::string visit(const Return& s) {
    line(s.value ? "return " + expression(*s.value) + ";" : "return;");
    return {};
  }
  std::string visit(const CallStmt& s) {
    line(expression(*s.call) + ";");
    return {};
  }
  std::string visit(const VarDecl& d) {
    line(declaration(d) + ";");
    return {};
  }
  std::string visit(const FunctionDef& f) {
    std::string head = f.shader ? shader_kind_name(*f.shader) : type_text(f.result);
    head += " " + f.name + "(";
    for (std::size_t i = 0; i < f.parameters.size(); ++i) head += (i ? "; " : "") + declaration(*f.parameters[i]);
    line(head + ")");
    dispatch(*f.body);
    return {};
  }
  std::string visit(const Program& p) {
    for (const auto& item : p.items) dispatch(*item);
    return {};
  }

  std::string out;

 private:
  std::string declaration(const VarDecl& d) {
    std::string text;
    if (d.table_form) {
      text = "table " + d.name;
    } else {
      text = type_text(d.declared) + " " + d.name;
      if (d.declared.is_array())
        text += d.declared.array_size > 0 ? "[" + std::to_string(d.declared.array_size) + "]" : "[]";
    }
    if (d.initializer) text += " = " + expression(*d.initializer);
    return text;
  }
  void body(const Stmt* statement) {
    if (!statement) {
      line("  ;");
      return;
    }
    if (statement->kind == NodeKind::Block) {
      dispatch(*statement);
      return;
    }
    ++indent_;
    dispatch(*statement);
    --indent_;
  }
  void line(const std::string& text) { out += std::string(static_cast<std::size_t>(indent_) * 2, ' ') + text + "\n"; }
  int indent_ = 0;
};

}  // namespace

std::string print_isl(const ast::Program& program) {
  SourcePrinter printer;
  printer.dispatch(program);
  return printer.out;
}

std::string print_isl_expression(const ast::Expr& expr) { return SourcePrinter().expression(expr); }

}  // namespace mpshade::lang
