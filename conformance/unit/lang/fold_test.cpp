// Uniform folding: values computed by hand from the spec's definitions, loop unrolling, parameters
// left symbolic, the tree left unfolded.
#include <gtest/gtest.h>

#include <cmath>

#include "conformance/unit/lang/test_support.h"

namespace mpshade::lang {
namespace {

// The folded value of the initialiser of local variable `name` in the shader.
const Value* folded_initializer(const FrontEndResult& result, const std::string& name) {
  for (const auto& statement : result.program->shader->body->statements) {
    if (statement->kind != ast::NodeKind::VarDecl) continue;
    const auto& declaration = static_cast<const ast::VarDecl&>(*statement);
    if (declaration.name == name && declaration.initializer) return result.folded->value_of(*declaration.initializer);
  }
  return nullptr;
}

FrontEndResult fold(const std::string& body, const FrontEndOptions& options = {}) {
  FrontEndResult result = testing::run(
      "surface s(uniform float k = 3; parameter float p = 2) {\n" + body + "\nFB = 1; }", "test.isl", options);
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
  return result;
}

TEST(Fold, ArithmeticAndDefaults) {
  FrontEndResult result = fold("uniform float a = (k + 1) * 2 / 4 - -1;");
  const Value* a = folded_initializer(result, "a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->scalar(), 3.0);  // (3 + 1) * 2 / 4 + 1
}

TEST(Fold, ShaderArgumentsOverrideDefaults) {
  FrontEndOptions options;
  options.uniforms.shader_arguments["k"] = Value::of_float(5);
  FrontEndResult result = fold("uniform float a = k * 2;", options);
  EXPECT_EQ(folded_initializer(result, "a")->scalar(), 10.0);
}

TEST(Fold, MatrixProductIsRowTimesColumn) {
  // Spec V.C: result[i][k] = sum_j um0[i][j] * um1[j][k]. translate puts x, y, z in the last row, so
  // scale(2,2,2) * translate(1,2,3) scales first and translates after: last row (1, 2, 3, 1).
  FrontEndResult result = fold("uniform matrix m = scale(2, 2, 2) * translate(1, 2, 3);");
  const Value* m = folded_initializer(result, "m");
  ASSERT_NE(m, nullptr);
  std::array<double, 16> expected = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1};
  EXPECT_EQ(m->numbers, expected);
}

TEST(Fold, MatrixElementIsFloorOfFourIPlusJ) {
  // Spec V.A: um[uf0][uf1] is element floor(4*uf0 + uf1), so m[0.5][1] is element 3.
  FrontEndResult result = fold(
      "uniform matrix m = matrix(0,1,2,3, 4,5,6,7, 8,9,10,11, 12,13,14,15);"
      "uniform float e = m[0.5][1]; uniform float f = m[2][3]; uniform color r = m[1];");
  EXPECT_EQ(folded_initializer(result, "e")->scalar(), 3);
  EXPECT_EQ(folded_initializer(result, "f")->scalar(), 11);
  EXPECT_EQ(folded_initializer(result, "r")->numbers[0], 4);
}

TEST(Fold, ElementAssignment) {
  FrontEndResult result = fold(
      "uniform matrix m = 1; m[3][0] = m[3][1] = 5; m[2] = color(7, 7, 7, 7); uniform matrix n = m;"
      "uniform color c = 0; c[2] += 4; uniform color d = c;");
  const Value* n = folded_initializer(result, "n");
  ASSERT_NE(n, nullptr);
  std::array<double, 16> expected = {1, 0, 0, 0, 0, 1, 0, 0, 7, 7, 7, 7, 5, 5, 0, 1};
  EXPECT_EQ(n->numbers, expected);
  EXPECT_EQ(folded_initializer(result, "d")->numbers, (std::array<double, 16>{0, 0, 4, 0}));
}

TEST(Fold, RepeatUnrollsAndMarksVaryingExpressions) {
  // Figure 2: x starts at 1/2 and halves three times: 1/16 after the loop.
  FrontEndResult result = fold("uniform float x = 1/2; repeat (3.7) { x = x * .5; } uniform float after = x;");
  EXPECT_EQ(folded_initializer(result, "after")->scalar(), 0.0625);  // repeat(3.7) runs floor(3.7) = 3 times
  const auto& loop = static_cast<const ast::Repeat&>(*result.program->shader->body->statements.at(1));
  const auto& body = static_cast<const ast::Block&>(*loop.body);
  const auto& assign = static_cast<const ast::Assign&>(*body.statements.at(0));
  EXPECT_EQ(result.folded->value_of(*assign.value), nullptr);  // 0.25, 0.125, 0.0625: not one value
  EXPECT_TRUE(result.folded->varies.count(assign.value.get()));
}

TEST(Fold, UniformIfTakesOneBranch) {
  FrontEndResult result = fold("uniform float x = 1; if (k > 2) x = 10; else x = 20; uniform float y = x;");
  EXPECT_EQ(folded_initializer(result, "y")->scalar(), 10);
}

TEST(Fold, ParameterExpressionsStaySymbolic) {
  FrontEndResult result = fold("parameter float q = p * (k + 1);");
  EXPECT_EQ(folded_initializer(result, "q"), nullptr);
  const auto& declaration = static_cast<const ast::VarDecl&>(*result.program->shader->body->statements.at(0));
  const auto& product = static_cast<const ast::Binary&>(*declaration.initializer);
  EXPECT_EQ(product.kind, ast::NodeKind::Binary);               // the tree is not rewritten
  ASSERT_NE(result.folded->value_of(*product.right), nullptr);  // its uniform part is folded
  EXPECT_EQ(result.folded->value_of(*product.right)->scalar(), 4);
}

TEST(Fold, UniformAssignedUnderAParameterConditionBecomesUnknown) {
  FrontEndResult result = fold("uniform float x = 1; if (p > 1) x = 2; uniform float y = x;");
  EXPECT_EQ(folded_initializer(result, "y"), nullptr);
}

TEST(Fold, UserFunctionsAreEvaluated) {
  FrontEndResult result = testing::run(
      "uniform float cube(uniform float x = 0) { uniform float y = x * x; return y * x; }\n"
      "surface s() { uniform float c = cube(3) + cube(2); FB = 1; }");
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(folded_initializer(result, "c")->scalar(), 35);
}

TEST(Fold, SceneInputsFoldWhenGiven) {
  FrontEndOptions options;
  FrontEndResult unknown = fold("uniform float f = frame * 2;", options);
  EXPECT_EQ(folded_initializer(unknown, "f"), nullptr);
  options.uniforms.frame = 21;
  FrontEndResult known = fold("uniform float f = frame * 2;", options);
  EXPECT_EQ(folded_initializer(known, "f")->scalar(), 42);
  FrontEndResult pi = fold("uniform float h = pi / 2;", options);
  EXPECT_DOUBLE_EQ(folded_initializer(pi, "h")->scalar(), std::acos(0.0));
}

TEST(Fold, RelationsAndStrings) {
  FrontEndResult result = fold(
      "uniform string a = \"x\"; uniform float r = 0; if (a == \"x\" && color(1,2,3,4) != 1) r = 1; uniform float s = "
      "r;");
  EXPECT_EQ(folded_initializer(result, "s")->scalar(), 1);
}

TEST(Fold, StepBudgetStopsRunawayLoops) {
  FrontEndOptions options;
  options.uniforms.step_budget = 1000;
  FrontEndResult result = fold("uniform float x = 0; repeat (600) { x += 1; x += 1; }", options);
  EXPECT_FALSE(result.folded->complete);
  EXPECT_EQ(testing::messages(result),
            std::vector<std::string>{
                "uniform folding stopped after 1000 steps; the remaining uniform values are left to run time"});
}

}  // namespace
}  // namespace mpshade::lang
