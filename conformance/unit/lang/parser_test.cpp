// The parser: tree shapes (precedence, associativity, the older forms), source ranges, and the
// nesting limit.
#include "core/lang/parser.h"

#include <gtest/gtest.h>

#include "conformance/unit/lang/test_support.h"
#include "core/lang/ast_printer.h"
#include "core/lang/lexer.h"
#include "core/lang/source_printer.h"

namespace mpshade::lang {
namespace {

struct Parsed {
  SourceManager sources;
  std::unique_ptr<Diagnostics> diagnostics;
  std::unique_ptr<ast::Program> program;
};

std::unique_ptr<Parsed> parse_text(const std::string& text) {
  auto result = std::make_unique<Parsed>();
  result->diagnostics = std::make_unique<Diagnostics>(result->sources);
  FileId file = result->sources.add_buffer("p.isl", text);
  std::vector<Token> tokens = lex(result->sources, file, *result->diagnostics);
  result->program = parse(tokens, {}, *result->diagnostics);
  return result;
}

// The ISL printer parenthesises exactly where the tree needs it, so it shows the parsed shape.
std::string reprinted_value(const std::string& expression) {
  auto parsed = parse_text("surface s() { x = " + expression + "; }");
  EXPECT_TRUE(parsed->diagnostics->all().empty()) << parsed->diagnostics->render_all();
  const auto& function = static_cast<const ast::FunctionDef&>(*parsed->program->items.at(0));
  const auto& assign = static_cast<const ast::Assign&>(*function.body->statements.at(0));
  const ast::Expr& value = *assign.value;
  if (value.kind != ast::NodeKind::Binary) return print_isl_expression(value);
  // Show the top operator's operands explicitly.
  const auto& binary = static_cast<const ast::Binary&>(value);
  return "[" + print_isl_expression(*binary.left) + "] " + ast::binary_op_spelling(binary.op) + " [" +
         print_isl_expression(*binary.right) + "]";
}

TEST(Parser, PrecedenceAndAssociativity) {
  EXPECT_EQ(reprinted_value("a + b * c"), "[a] + [b * c]");
  EXPECT_EQ(reprinted_value("a - b - c"), "[a - b] - [c]");
  EXPECT_EQ(reprinted_value("a / b / c"), "[a / b] / [c]");
  EXPECT_EQ(reprinted_value("a < b + 1"), "[a] < [b + 1]");
  EXPECT_EQ(reprinted_value("a < b && c > d || e == f"), "[a < b && c > d] || [e == f]");
  EXPECT_EQ(reprinted_value("a == b != c"), "[a == b] != [c]");
  EXPECT_EQ(reprinted_value("-a * b"), "[-a] * [b]");
  EXPECT_EQ(reprinted_value("a - (b - c)"), "[a] - [b - c]");
  EXPECT_EQ(reprinted_value("!(a < b)"), "!(a < b)");
  EXPECT_EQ(reprinted_value("m[1][2]"), "m[1][2]");
  EXPECT_EQ(reprinted_value("f(a, b)[0]"), "f(a, b)[0]");
}

TEST(Parser, RangesCoverTheWholeConstruct) {
  auto parsed = parse_text("surface s()\n{\n  FB = texture(\"t\",\n               m);\n}\n");
  const auto& function = static_cast<const ast::FunctionDef&>(*parsed->program->items.at(0));
  const auto& assign = static_cast<const ast::Assign&>(*function.body->statements.at(0));
  EXPECT_EQ(assign.range.begin.line, 3u);
  EXPECT_EQ(assign.range.begin.column, 3u);
  EXPECT_EQ(assign.value->range.begin.column, 8u);
  EXPECT_EQ(assign.value->range.end.line, 4u);
  EXPECT_EQ(assign.value->range.end.column, 18u);  // just after ')'
  EXPECT_EQ(function.range.end.line, 5u);
}

TEST(Parser, OlderFormsParse) {
  auto parsed = parse_text(
      "table t = { {0,.2,0,1}, {0,.4,0,1} };\n"
      "uniform matrix It = (0,0,0,0, 0,0,0,0, 1,1,1,0, 0,0,0,1);\n"
      "distantlight d(uniform string map = \"leaves\", uniform float s = 1) {\n"
      "  varying color a, b, c;\n"
      "  uniform matrix m;\n"
      "  m[0][3] = m[1][3] = m[2][3] = 0.;\n"
      "  FB = diffuse;\n"
      "}\n");
  EXPECT_TRUE(parsed->diagnostics->all().empty()) << parsed->diagnostics->render_all();
  ASSERT_EQ(parsed->program->items.size(), 3u);
  const auto& table = static_cast<const ast::VarDecl&>(*parsed->program->items[0]);
  EXPECT_TRUE(table.table_form);
  const auto& matrix = static_cast<const ast::VarDecl&>(*parsed->program->items[1]);
  EXPECT_TRUE(static_cast<const ast::Aggregate&>(*matrix.initializer).parenthesised);
  const auto& light = static_cast<const ast::FunctionDef&>(*parsed->program->items[2]);
  EXPECT_EQ(light.parameters.size(), 2u);
  const auto& body = light.body->statements;
  ASSERT_EQ(body.size(), 6u);  // a, b, c, m, the chained assignment, FB = diffuse
  EXPECT_FALSE(static_cast<const ast::VarDecl&>(*body[0]).shares_declaration);
  EXPECT_TRUE(static_cast<const ast::VarDecl&>(*body[2]).shares_declaration);
  EXPECT_EQ(static_cast<const ast::Assign&>(*body[4]).targets.size(), 3u);
}

TEST(Parser, DumpShowsKindsPositionsAndAttributes) {
  auto parsed = parse_text("surface s() { FB.rgb *= 2; }");
  std::string dump = dump_ast(*parsed->program);
  EXPECT_NE(dump.find("FunctionDef 1:1 surface 's'"), std::string::npos) << dump;
  EXPECT_NE(dump.find("Assign 1:15 op='*='"), std::string::npos) << dump;
  EXPECT_NE(dump.find("ChannelMask 1:15 .rgb"), std::string::npos) << dump;
  EXPECT_NE(dump.find("FloatLiteral 1:25 2"), std::string::npos) << dump;
}

TEST(Parser, NestingTooDeepIsOneDiagnostic) {
  for (const std::string& open : {std::string("("), std::string("-"), std::string("{")}) {
    std::string text = "surface s() { FB = ";
    if (open == "{") text = "surface s() ";
    for (int i = 0; i < 10000; ++i) text += open;
    text += "1";
    auto parsed = parse_text(text);
    ASSERT_EQ(parsed->diagnostics->error_count(), 1u) << open << "\n" << parsed->diagnostics->render_all();
    EXPECT_EQ(parsed->diagnostics->all()[0].message.rfind("nesting too deep", 0), 0u)
        << parsed->diagnostics->all()[0].message;
  }
}

TEST(Parser, LongOperatorChainIsRefusedNotRecursed) {
  std::string text = "surface s() { FB = 1";
  for (int i = 0; i < 100000; ++i) text += " + 1";
  text += "; }";
  auto parsed = parse_text(text);
  ASSERT_EQ(parsed->diagnostics->error_count(), 1u);
  EXPECT_EQ(parsed->diagnostics->all()[0].message, "nesting too deep (more than 1000 operators in one chain)");
}

TEST(Parser, LongIndexChainIsRefused) {
  std::string text = "surface s() { FB = a";
  for (int i = 0; i < 1001; ++i) text += "[0]";
  text += "; }";
  auto parsed = parse_text(text);
  ASSERT_EQ(parsed->diagnostics->error_count(), 1u);
  EXPECT_EQ(parsed->diagnostics->all()[0].message, "nesting too deep (more than 1000 indexes in one chain)");
}

TEST(Parser, StatementsUnderTheLimitParse) {
  std::string text = "surface s() { uniform float x = 0; ";
  for (int i = 0; i < 100; ++i) text += "if (x < 1) { ";
  text += "FB = 1;";
  for (int i = 0; i < 100; ++i) text += " }";
  text += " }";
  FrontEndResult result = testing::run(text);
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

}  // namespace
}  // namespace mpshade::lang
