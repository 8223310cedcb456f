// The checker's typed tree: data classes, the conversions it makes explicit (with the isl clamp),
// name resolution, and the dialect boundary, on small programs whose answers follow from the spec.
#include <gtest/gtest.h>

#include "conformance/unit/lang/test_support.h"
#include "core/lang/ast_printer.h"
#include "core/lang/builtins.h"

namespace mpshade::lang {
namespace {

const ast::Block& shader_body(const FrontEndResult& result) { return *result.program->shader->body; }

const ast::Expr& assigned_value(const FrontEndResult& result, std::size_t statement) {
  const auto& assign = static_cast<const ast::Assign&>(*shader_body(result).statements.at(statement));
  return *assign.value;
}

TEST(Checker, ParameterColorIntoFBIsConvertedAndClampedInIsl) {
  // Spec VII.A: "pc: convert parameter color to varying, clamping the resulting color to [0,1]".
  FrontEndResult result = testing::run("surface s(parameter color c = 1) { FB = c; }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  const ast::Expr& value = assigned_value(result, 0);
  ASSERT_EQ(value.kind, ast::NodeKind::Convert);
  EXPECT_TRUE(static_cast<const ast::Convert&>(value).clamps);
  EXPECT_EQ(value.type, Type::of(DataClass::varying, BaseType::color));
  EXPECT_EQ(static_cast<const ast::Convert&>(value).operand->type, Type::of(DataClass::parameter, BaseType::color));
}

TEST(Checker, IslPlusDoesNotClamp) {
  FrontEndResult result = testing::run("surface s(parameter color c = 1) { FB = c; }", "test.islp");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  EXPECT_EQ(result.dialect, Dialect::isl_plus);
  EXPECT_FALSE(static_cast<const ast::Convert&>(assigned_value(result, 0)).clamps);
}

TEST(Checker, DataClassOfAnOperationIsTheLaterOne) {
  FrontEndResult result =
      testing::run("surface s(parameter float p = 1) { uniform float u = 2; parameter float q = u * p; FB = q; }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  const auto& declaration = static_cast<const ast::VarDecl&>(*shader_body(result).statements.at(1));
  EXPECT_EQ(declaration.initializer->type, Type::of(DataClass::parameter, BaseType::float_));
  const auto& product = static_cast<const ast::Binary&>(*declaration.initializer);
  EXPECT_EQ(product.left->type, Type::of(DataClass::uniform, BaseType::float_));  // no class conversion node
}

TEST(Checker, FloatConvertsToColorAndMatrix) {
  // Spec V.B "uf: color(uf,uf,uf,uf)", V.C "uf: matrix(uf,0,0,0, ...)".
  FrontEndResult result =
      testing::run("surface s() { uniform color c = color(1, 0, 0, 1) * 2; uniform matrix m = 3; FB = c; }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  const auto& color = static_cast<const ast::VarDecl&>(*shader_body(result).statements.at(0));
  const auto& product = static_cast<const ast::Binary&>(*color.initializer);
  EXPECT_EQ(product.right->kind, ast::NodeKind::Convert);
  EXPECT_EQ(product.right->type, Type::of(DataClass::uniform, BaseType::color));
  const auto& matrix = static_cast<const ast::VarDecl&>(*shader_body(result).statements.at(1));
  EXPECT_EQ(matrix.initializer->type, Type::of(DataClass::uniform, BaseType::matrix));
}

TEST(Checker, IndexTypes) {
  // uc[i] is a float, um[i] a color (row), um[i][j] a float, uca[i] a color.
  FrontEndResult result = testing::run(
      "surface s() { uniform color c = 1; uniform matrix m = 1; uniform color ca[2] = {1, 2};"
      " uniform float a = c[1]; uniform color r = m[2]; uniform float e = m[1][2]; uniform color k = ca[1];"
      " FB = a; }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  auto init = [&](std::size_t i) {
    return static_cast<const ast::VarDecl&>(*shader_body(result).statements.at(i)).initializer->type;
  };
  EXPECT_EQ(init(3), Type::of(DataClass::uniform, BaseType::float_));
  EXPECT_EQ(init(4), Type::of(DataClass::uniform, BaseType::color));
  EXPECT_EQ(init(5), Type::of(DataClass::uniform, BaseType::float_));
  EXPECT_EQ(init(6), Type::of(DataClass::uniform, BaseType::color));
}

TEST(Checker, StaticScopingAllowsRedefinitionInANestedBlock) {
  // Spec IX's "legal" example.
  FrontEndResult result =
      testing::run("surface s() { uniform float x = 1; { uniform color x = 2; FB = x; } FB *= x; }");
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

TEST(Checker, BuiltinOverloadIsResolvedFromTheTable) {
  FrontEndResult result = testing::run("surface s() { FB = texture(\"t\", scale(2, 2, 2)); FB *= specular(1, 30); }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  const auto& texture = static_cast<const ast::Call&>(assigned_value(result, 0));
  ASSERT_NE(texture.builtin, nullptr);
  EXPECT_EQ(texture.builtin->function, BuiltinFunction::texture);
  EXPECT_EQ(texture.builtin->parameters.size(), 2u);
  const auto& specular = static_cast<const ast::Call&>(assigned_value(result, 1));
  ASSERT_NE(specular.builtin, nullptr);
  EXPECT_EQ(std::string(specular.builtin->parameters[0].name), "lightnum");
}

TEST(Checker, UserFunctionsResolveAndTypeTheirCalls) {
  FrontEndResult result = testing::run(
      "uniform float half(uniform float x = 0) { return x / 2; }\n"
      "varying color tinted(uniform color c = 1) { FB = diffuse(); FB *= c; }\n"
      "surface s() { FB = tinted(half(3)); }");
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  const auto& call = static_cast<const ast::Call&>(assigned_value(result, 0));
  ASSERT_NE(call.function, nullptr);
  EXPECT_EQ(call.function->name, "tinted");
  EXPECT_EQ(call.type, Type::of(DataClass::varying, BaseType::color));
}

TEST(Checker, IslPlusAcceptsGeneralVaryingExpressions) {
  FrontEndResult result = testing::run(
      "surface s(parameter float k = 2) {\n"
      "  varying color n = normalize(texture(\"bump\") * 2 - 1);\n"
      "  varying float d = dot(n, lightVector);\n"
      "  FB = mix(color(0, 0, 0, 1), texture(\"albedo\"), smoothstep(0, 1, d)) / k;\n"
      "  FB += texture(\"ramp\", FB * 0.5) * noise(FB * 8);\n"
      "  varying float steps = 0;\n"
      "  while (FB[0] > 0.1 && steps < 8) { FB *= 0.5; steps += 1; }\n"
      "  repeat (d * 4) FB += 0.01;\n"
      "}\n",
      "plus.islp");
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

TEST(Checker, EveryExpressionNodeIsChecked) {
  FrontEndResult result = parse_and_check("corpus/shaders/paper/leaves.isl", {});
  ASSERT_TRUE(result.ok());
  std::string dump = dump_ast(*result.program->ast);
  // Every expression line of the dump carries its type after " : ".
  std::istringstream lines(dump);
  for (std::string line; std::getline(lines, line);) {
    for (const char* kind : {"FloatLiteral", "VariableRef", "Binary", "Call", "Convert", "Index", "Unary"}) {
      if (line.find(std::string(kind) + " ") != std::string::npos) {
        EXPECT_NE(line.find(" : "), std::string::npos) << line;
      }
    }
  }
}

TEST(Checker, ThreeIndependentErrorsAreAllReported) {
  FrontEndResult result = parse_and_check("conformance/unit/lang/diagnostics/three_errors.isl", {});
  EXPECT_EQ(result.diagnostics->error_count(), 3u) << result.diagnostics->render_all();
}

TEST(Checker, ErrorLimitStopsTheFlood) {
  std::string text = "surface s() {\n";
  for (int i = 0; i < 500; ++i) text += "  FB = undefined" + std::to_string(i) + ";\n";
  text += "}\n";
  FrontEndResult result = testing::run(text);
  EXPECT_EQ(result.diagnostics->all().size(), 50u);
  EXPECT_NE(result.diagnostics->render_all().find("fatal error: too many errors"), std::string::npos);
}

TEST(Checker, PredefinedVariables) {
  std::vector<std::string> names;
  for (const PredefinedVariable& variable : predefined_variables()) names.emplace_back(variable.name);
  EXPECT_EQ(names, (std::vector<std::string>{"FB", "shadermatrix", "lightVector", "pi", "numambientlights",
                                             "numdirectlights", "frame", "time", "objectmatrix"}));
}

}  // namespace
}  // namespace mpshade::lang
