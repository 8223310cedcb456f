// Lowering of the typed AST to the IR (core/ir/lower_ast.h), checked through gl12 selection: pass counts
// and structure derived by hand for small shaders, hidden parameters, and the errors a user gets.
#include "core/ir/lower_ast.h"

#include <gtest/gtest.h>

#include <functional>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/compile_source.h"
#include "conformance/unit/select/ramp_scene.h"
#include "core/gl/gbuffer.h"
#include "core/gl/pass_executor.h"
#include "core/lang/frontend.h"
#include "core/pass/pass_text.h"
#include "core/scene/texture.h"
#include "core/select/gl12.h"
#include "refrender/pass_simulator.h"

namespace mpshade::ir {
namespace {

using testing::Compiled;
using testing::program_of;

Compiled compile(const std::string& source, Precision precision = Precision::fp32, const LoweringInputs& inputs = {},
                 const std::string& name = "test.isl") {
  return testing::compile_source(source, {precision, select::CostModel::passes}, inputs, name);
}

int count_kind(const pass::PassProgram& program, std::size_t kind) {
  int n = 0;
  for (const pass::Pass& p : program.passes) n += p.index() == kind ? 1 : 0;
  return n;
}
constexpr std::size_t geom_kind = 0, copy_kind = 1, copytex_kind = 2;

TEST(LowerAst, TextureTimesHalfIsOnePass) {
  // The seed paper's example: the constant rides on the texture pass (GL_MODULATE). A float converts to a
  // colour by replication, so alpha is halved too (spec V.B).
  Compiled c = compile("surface s() { FB = texture(\"noise\"); FB *= .5; }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 1u) << pass::format_pass_program(p);
  const auto& geom = std::get<pass::GeomPass>(p.passes[0]);
  EXPECT_EQ(std::get<pass::TextureLookup>(geom.source).modulate, (pass::Colour{0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(geom.origin.line, 1);
}

TEST(LowerAst, OnePassVariableIsRedrawnNotStored) {
  // v = FB with FB one texture pass: v is drawn again where it is used (2 passes, no texture variable).
  Compiled c =
      compile("surface s() {\n varying color v;\n FB = texture(\"noise\");\n v = FB;\n FB = diffuse();\n FB *= v;\n}");
  const pass::PassProgram& p = program_of(c);
  EXPECT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  EXPECT_EQ(p.texture_variable_count, 0);
  EXPECT_EQ(count_kind(p, copytex_kind), 0);
  const auto& second = std::get<pass::GeomPass>(p.passes[1]);
  EXPECT_TRUE(std::holds_alternative<pass::TextureLookup>(second.source));
  EXPECT_EQ(second.origin.line, 6);
}

TEST(LowerAst, TwoPassVariableIsSavedAndRestored) {
  // v = FB after two passes must be saved: diffuse, ×texture, save, specular, +restore = 5 passes at rgba8
  // (the clamp after the add is free there).
  Compiled c = compile(
      "surface s() { varying color v; FB = diffuse(); FB *= texture(\"noise\"); v = FB; FB = specular(10); FB += v; }",
      Precision::rgba8);
  const pass::PassProgram& p = program_of(c);
  EXPECT_EQ(p.passes.size(), 5u) << pass::format_pass_program(p);
  EXPECT_EQ(count_kind(p, copytex_kind), 1);
  EXPECT_EQ(p.texture_variable_count, 1);
}

TEST(LowerAst, RepeatUnrollsAndIslClampsEachAdd) {
  // diffuse, then three "+ specular" passes; in isl each add is clamped: free at rgba8, one copy at fp32.
  const char* source = "surface s() { FB = diffuse(); repeat (3) FB += specular(10); }";
  const pass::PassProgram& at_rgba8 = program_of(compile(source, Precision::rgba8));
  EXPECT_EQ(at_rgba8.passes.size(), 4u) << pass::format_pass_program(at_rgba8);
  EXPECT_EQ(count_kind(at_rgba8, geom_kind), 4);
  Compiled fp32 = compile(source, Precision::fp32);
  const pass::PassProgram& at_fp32 = program_of(fp32);
  EXPECT_EQ(count_kind(at_fp32, geom_kind), 4) << pass::format_pass_program(at_fp32);
  EXPECT_EQ(count_kind(at_fp32, copy_kind), 3);
}

TEST(LowerAst, RepeatCountComesFromUniformArithmetic) {
  Compiled c = compile(
      "uniform float twice(uniform float x = 0) { return 2 * x; }\n"
      "surface s(uniform float n = 1.5) { FB = texture(\"noise\"); repeat (twice(n)) FB *= texture(\"noise\"); }",
      Precision::rgba8);
  EXPECT_EQ(program_of(c).passes.size(), 4u) << pass::format_pass_program(program_of(c));  // 1 + floor(3)
}

TEST(LowerAst, UniformIfTakesOneBranch) {
  Compiled c = compile(
      "surface s(uniform float k = 2) { if (k > 1) FB = diffuse(); else { FB = specular(3); FB += ambient(); } }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 1u) << pass::format_pass_program(p);
  EXPECT_EQ(std::get<pass::Lighting>(std::get<pass::GeomPass>(p.passes[0]).source).term, pass::LightingTerm::diffuse);
  EXPECT_EQ(p.stencil_bits_used, 0u);
}

TEST(LowerAst, VaryingIfUsesOneStencilBitPerLevel) {
  Compiled c = compile(
      "surface s() {\n"
      "  FB = texture(\"noise\");\n"
      "  if (FB[0] > .5) {\n"
      "    FB = 1;\n"
      "    if (FB[1] < .25) FB = 0;\n"
      "  } else {\n"
      "    FB = .5;\n"
      "  }\n"
      "}\n");
  const pass::PassProgram& p = program_of(c);
  EXPECT_EQ(p.stencil_bits_used, 0x83u) << pass::format_pass_program(p);  // two levels + the coverage bit
  // texture; clear + relation; FB = 1; clear + relation; FB = 0; FB = .5 (under the complement bit)
  EXPECT_EQ(p.passes.size(), 8u) << pass::format_pass_program(p);
  const auto& relation = std::get<pass::CopyPass>(p.passes[2]);
  const auto& shift = std::get<pass::ColourMatrix>(relation.operation);
  EXPECT_DOUBLE_EQ(shift.bias[3], 0.0);  // 0.5 − 0.5
  EXPECT_EQ(relation.state.alpha_test.comparison, pass::Comparison::greater);
  EXPECT_EQ(relation.origin.line, 3);
  // The else branch runs where bit 0x01 is clear.
  const auto& otherwise = std::get<pass::GeomPass>(p.passes[7]);
  EXPECT_EQ(otherwise.origin.line, 7);
  EXPECT_EQ(otherwise.state.stencil.read_mask & 0x01u, 0x01u);
  EXPECT_EQ(otherwise.state.stencil.reference & 0x01u, 0u);
}

TEST(LowerAst, ValueBeforeFramebufferChannelSwapsTheComparison) {
  Compiled c = compile("surface s() { FB = texture(\"noise\"); if (.25 < FB[2]) FB = 0; }", Precision::fp32, {},
                       "swap.islp");  // isl+: isl allows only FB[ch] op value
  const auto& relation = std::get<pass::CopyPass>(program_of(c).passes[2]);
  EXPECT_EQ(relation.state.alpha_test.comparison, pass::Comparison::greater);
  EXPECT_DOUBLE_EQ(std::get<pass::ColourMatrix>(relation.operation).bias[3], 0.25);
}

TEST(LowerAst, ParameterColourIsAHiddenParameterRecomputedOnTheHost) {
  Compiled c = compile("surface s(parameter float p = .25) { FB = diffuse(); FB *= p; }");
  ASSERT_TRUE(c.lowered) << c.errors;
  ASSERT_EQ(c.lowered->hidden_parameters.size(), 1u);
  EXPECT_EQ(c.lowered->hidden_parameter_values()[0], (pass::Colour{0.25, 0.25, 0.25, 0.25}));
  // isl clamps the parameter → varying conversion to [0, 1].
  EXPECT_EQ(c.lowered->hidden_parameter_values({{"p", lang::Value::of_float(2)}})[0], (pass::Colour{1, 1, 1, 1}));
  const pass::PassProgram& p = program_of(c);
  bool drawn = false;
  for (const pass::Pass& pass : p.passes)
    if (const auto* geom = std::get_if<pass::GeomPass>(&pass))
      if (const auto* constant = std::get_if<pass::ConstantColour>(&geom->source))
        drawn = drawn || constant->parameter_slot == 0;
  EXPECT_TRUE(drawn) << pass::format_pass_program(p);
}

TEST(LowerAst, ParametersThatShapeThePassListAreListed) {
  Compiled c = compile(
      "surface s(parameter float p = 1; parameter float e = 8) {\n"
      "  FB = specular(e);\n"
      "  if (p > .5) FB *= texture(\"noise\", scale(p, p, p));\n"
      "}\n");
  ASSERT_TRUE(c.lowered) << c.errors;
  EXPECT_EQ(c.lowered->fixed_parameter_uses,
            (std::vector<std::string>{"test.isl:2: parameter specular exponent", "test.isl:3: parameter condition",
                                      "test.isl:3: parameter matrix"}));
  Compiled constant_only = compile("surface s(parameter float p = 1) { FB = diffuse(); FB *= p; }");
  ASSERT_TRUE(constant_only.lowered) << constant_only.errors;
  EXPECT_TRUE(constant_only.lowered->fixed_parameter_uses.empty());  // a hidden parameter covers it
}

TEST(LowerAst, ParameterRelationValueIsAHiddenParameter) {
  Compiled c = compile("surface s(parameter float t = .3) { FB = texture(\"noise\"); if (FB[0] > t * 2) FB = 0; }");
  ASSERT_TRUE(c.lowered) << c.errors;
  ASSERT_EQ(c.lowered->hidden_parameters.size(), 1u);
  // The hidden parameter is the relation's value, t · 2, whatever the target; gl12's relation pass shifts by
  // ½ − it (its bias ½ minus the parameter).
  EXPECT_DOUBLE_EQ(c.lowered->hidden_parameter_values()[0][3], 0.6);
  EXPECT_DOUBLE_EQ(c.lowered->hidden_parameter_values({{"t", lang::Value::of_float(.1)}})[0][3], 0.2);
  const auto& relation = std::get<pass::ColourMatrix>(std::get<pass::CopyPass>(program_of(c).passes[2]).operation);
  EXPECT_EQ(relation.bias_parameter_slot, 0);
  EXPECT_EQ(relation.bias, (pass::Colour{0, 0, 0, 0.5}));
}

TEST(LowerAst, ChannelMaskWritesOnlyItsChannels) {
  Compiled c = compile("surface s() { FB = diffuse(); FB.rgb = color(1, 0, 0, 1); }");
  const pass::PassProgram& p = program_of(c);
  const auto& last = std::get<pass::GeomPass>(p.passes.back());
  EXPECT_EQ(last.state.mask, (pass::ChannelMask{true, true, true, false})) << pass::format_pass_program(p);
}

TEST(LowerAst, TableBecomesAPerChannelLookupTable) {
  Compiled c = compile(
      "table t = { {0, .2, 0, 1}, {1, .4, .5, 1}, {0, 0, 1, 0} };\n"
      "surface s() { FB = texture(\"noise\"); FB = lookup(FB, t); }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.lookup_tables.size(), 1u);
  EXPECT_EQ(p.lookup_tables[0].size, 3);
  EXPECT_EQ(p.lookup_tables[0].entries[1], (std::vector<double>{0.2, 0.4, 0}));
  EXPECT_EQ(p.lookup_tables[0].entries[3], (std::vector<double>{1, 1, 0}));
  EXPECT_EQ(p.passes.size(), 2u);  // the texture, then one lookup copy
  EXPECT_TRUE(std::holds_alternative<pass::ChannelLookup>(std::get<pass::CopyPass>(p.passes[1]).operation));
}

TEST(LowerAst, UniformMatrixArithmeticReachesTheTextureMatrix) {
  Compiled c = compile("surface s() { uniform matrix m = scale(2, 2, 2); m[3][0] = .5; FB = texture(\"noise\", m); }");
  const auto& lookup = std::get<pass::TextureLookup>(std::get<pass::GeomPass>(program_of(c).passes[0]).source);
  EXPECT_DOUBLE_EQ(lookup.coordinate_matrix[0][0], 2);
  EXPECT_DOUBLE_EQ(lookup.coordinate_matrix[3][0], 0.5);
}

TEST(LowerAst, FrameComesFromTheInputs) {
  LoweringInputs inputs;
  inputs.uniforms.frame = 3;
  Compiled c = compile("surface s() { FB = diffuse(); FB *= frame / 4; }", Precision::fp32, inputs);
  ASSERT_TRUE(c.lowered) << c.errors;
  std::string ir = format_shader(c.lowered->shader);
  EXPECT_NE(ir.find("0.75"), std::string::npos) << ir;
}

TEST(LowerAst, HugeRepeatIsAnErrorNamingTheLine) {
  Compiled c = compile("surface s() {\n FB = diffuse();\n repeat (1e9) FB *= .5;\n}");
  EXPECT_FALSE(c.lowered);
  EXPECT_NE(c.errors.find("test.isl:3:"), std::string::npos) << c.errors;
  EXPECT_NE(c.errors.find("more than 200000 statements"), std::string::npos) << c.errors;
}

TEST(LowerAst, IslPlusMathThatJumpsIsAClearError) {
  // floor() jumps: a lookup table would blur the jump, so gl12 refuses it and says what to do instead.
  Compiled c =
      compile("surface s() {\n  FB = texture(\"noise\");\n  FB = floor(FB * 4);\n}", Precision::fp32, {}, "m.islp");
  EXPECT_FALSE(c.lowered);
  EXPECT_NE(c.errors.find("m.islp:3:8: error: floor() of a varying value is not lowered by mpshade: it jumps"),
            std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("if (FB[0] > k)"), std::string::npos) << c.errors;
}

TEST(LowerAst, TooDeepVaryingNestingNamesTheLineAndTheLimit) {
  std::string source = "surface s() {\nFB = texture(\"noise\");\n";
  for (int i = 0; i < 8; ++i) source += "if (FB[0] > .5) {\n";
  source += "FB = 0;\n";
  for (int i = 0; i < 8; ++i) source += "}\n";
  source += "}\n";
  Compiled c = compile(source);
  EXPECT_FALSE(c.selection);
  EXPECT_NE(c.errors.find("test.isl:10:"), std::string::npos) << c.errors;  // the eighth if
  EXPECT_NE(c.errors.find("gl12 has 7"), std::string::npos) << c.errors;
}

TEST(LowerAst, UniformAssignedUnderAVaryingConditionIsAnError) {
  Compiled c = compile(
      "surface s() {\n uniform float k = 1;\n FB = texture(\"noise\");\n if (FB[0] > .5) {\n  k = 2;\n }\n FB *= "
      "k;\n}");
  EXPECT_FALSE(c.lowered);
  EXPECT_NE(c.errors.find("test.isl:5:3: error: 'k' is assigned under a varying condition"), std::string::npos)
      << c.errors;
  // A uniform declared inside the branch is the same at every pixel that runs it: allowed.
  Compiled local =
      compile("surface s() { FB = texture(\"noise\"); if (FB[0] > .5) { uniform float k = 1; k = k * 2; FB *= k; } }");
  EXPECT_TRUE(local.lowered) << local.errors;
}

TEST(LowerAst, IslPlusUniformArgumentsOfAVaryingCallAreOneConstant) {
  // isl+ types color(.1, .1, .1, 1) here as varying (its arguments are converted); it reads no pixel, so it is
  // one constant: draw the texture, then a max blend with the constant.
  Compiled c =
      compile("surface s() { FB = max(texture(\"noise\"), color(.1, .1, .1, 1)); }", Precision::fp32, {}, "c.islp");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  const auto& second = std::get<pass::GeomPass>(p.passes[1]);
  EXPECT_EQ(std::get<pass::ConstantColour>(second.source).value, (pass::Colour{0.1, 0.1, 0.1, 1}));
  EXPECT_EQ(second.state.blend.equation, pass::BlendEquation::max);
}

TEST(LowerAst, VaryingWhileIsALoopWithAQuery) {
  Compiled c =
      compile("surface s() { FB = texture(\"noise\"); while (FB[0] > .1) FB *= .5; }", Precision::fp32, {}, "w.islp");
  const pass::PassProgram& p = program_of(c);
  EXPECT_EQ(count_kind(p, 3), 1) << pass::format_pass_program(p);  // one QueryPass closes the loop
}

// ---- a lowered shader run on both oracles against what it means ----

// Runs `c` on a 16 × 4 quad, where texture("ramp") is s = (x + 0.5)/16 in r, g and b, on the exact simulator
// and on GL, and compares the bottom row with expected(s) (1e-12 and 1e-6).
void expect_means(const Compiled& c, const ParameterValues& values,
                  const std::function<std::array<double, 4>(double s)>& expected, const std::string& what) {
  testing::gl_context();
  const pass::PassProgram& program = program_of(c);
  ASSERT_TRUE(c.lowered);
  const scene::Scene scene = select::testing_scenes::ramp_scene();
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  gl::GBuffer g = gl::rasterize_gbuffer(scene, all, 0);
  gl::PassExecutor executor(scene, scene::builtin_texture);
  pass::ObjectProgram object{0, &program, c.lowered->hidden_parameter_values(values)};
  reference::SimulatedImage simulated = reference::simulate_passes(scene, {g}, {object}, scene::builtin_texture, {});
  gl::FrameResult frame = executor.run({object}, {});
  for (int x = 0; x < 16; ++x) {
    std::array<double, 4> meant = expected((x + 0.5) / 16);
    const auto& exact = simulated.pixels[static_cast<std::size_t>(x)];
    const gl::Rgba& driver = frame.pixels[static_cast<std::size_t>(x)];
    std::array<double, 4> on_gl{driver.r, driver.g, driver.b, driver.a};
    for (std::size_t ch = 0; ch < 4; ++ch) {
      EXPECT_NEAR(exact[ch], meant[ch], 1e-12) << "simulator, " << what << ", column " << x << ", channel " << ch;
      EXPECT_NEAR(on_gl[ch], meant[ch], 1e-6) << "GL, " << what << ", column " << x << ", channel " << ch;
    }
  }
}

TEST(LowerAst, LoweredShaderMeansWhatItSaysOnTheSimulatorAndOnGl) {
  // r = s/2 + .25 (alpha .5), then where r > t sets green to 1, elsewhere blue to 1; t is a parameter, so
  // the relation's bias is a hidden parameter the host recomputes for t = .5 and t = .6.
  Compiled c = compile(
      "surface s(parameter float t = .5) {\n"
      "  FB = texture(\"ramp\");\n"
      "  FB *= .5;\n"
      "  FB += color(.25, 0, 0, 0);\n"
      "  if (FB[0] > t) FB.g = 1; else FB.b = 1;\n"
      "}\n");
  for (double t : {0.5, 0.6}) {
    expect_means(
        c, {{"t", lang::Value::of_float(t)}},
        [t](double s) {
          double r = s / 2 + 0.25;
          bool above = r > t;
          return std::array<double, 4>{r, above ? 1 : s / 2, above ? s / 2 : 1, 0.5};
        },
        "t = " + std::to_string(t));
  }
}

TEST(LowerAst, CompoundVaryingRelationIsOneStencilBitAndOnePassPerRelation) {
  // (a && b) || c: a clear and three relation passes on bit 0x01; then the two branches, one pass each.
  Compiled c = compile(
      "surface s() {\n"
      "  FB = texture(\"ramp\");\n"
      "  if ((FB[0] > .25 && FB[0] < .75) || FB[0] > .9) FB = color(1, 0, 0, 1); else FB *= .5;\n"
      "}\n",
      Precision::fp32, {}, "c.islp");
  const pass::PassProgram& p = program_of(c);
  EXPECT_EQ(p.passes.size(), 7u) << pass::format_pass_program(p);
  EXPECT_EQ(p.stencil_bits_used, 0x81u);
  EXPECT_EQ(count_kind(p, copy_kind), 3);
  expect_means(
      c, {},
      [](double s) {
        bool inside = (s > 0.25 && s < 0.75) || s > 0.9;
        return inside ? std::array<double, 4>{1, 0, 0, 1} : std::array<double, 4>{s / 2, s / 2, s / 2, 0.5};
      },
      "(a && b) || c");
}

TEST(LowerAst, CompoundRelationEndsAVaryingLoop) {
  // (r, 1 − r, b, 1) halves while r > .2 and g > .3: the relation passes run again at every iteration.
  Compiled c = compile(
      "surface s() {\n"
      "  FB = texture(\"ramp\");\n"
      "  FB = transform(matrix(1,-1,0,0, 0,0,0,0, 0,0,1,0, 0,1,0,1));\n"
      "  while (FB[0] > .2 && FB[1] > .3) FB *= .5;\n"
      "}\n",
      Precision::fp32, {}, "w.islp");
  expect_means(
      c, {},
      [](double s) {
        std::array<double, 4> v{s, 1 - s, s, 1};
        while (v[0] > 0.2 && v[1] > 0.3)
          for (double& x : v) x *= 0.5;
        return v;
      },
      "while (a && b)");
}

TEST(LowerAst, CompoundRelationOnTheRightIsAnErrorSayingHowToWriteIt) {
  Compiled c = compile(
      "surface s() {\n  FB = texture(\"ramp\");\n  if (FB[0] > .25 && (FB[0] < .5 || FB[1] > .75)) FB = 0;\n}\n",
      Precision::fp32, {}, "r.islp");
  EXPECT_NE(c.errors.find("r.islp:3:23: error: mpshade combines varying relations left to right into one stencil bit"),
            std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("(b || c) && a"), std::string::npos) << c.errors;
}

// ---- isl+ varying floats: a colour with the value in every channel ----

TEST(LowerAst, VaryingFloatChannelIsOneColourMatrixCopy) {
  // c[0] of a varying colour: draw the texture, then one colour-matrix copy whose red row is all ones, so every
  // channel holds red (a float converts to a colour by replication, lang::convert_value).
  Compiled c = compile("surface s() { FB = texture(\"ramp\")[0]; }", Precision::fp32, {}, "f.islp");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  const auto& copy = std::get<pass::CopyPass>(p.passes[1]);
  scene::Matrix4 replicate_red{};
  replicate_red[0] = {1, 1, 1, 1};
  EXPECT_EQ(std::get<pass::ColourMatrix>(copy.operation).matrix, replicate_red);
}

TEST(LowerAst, VaryingFloatArithmeticMeansWhatItSays) {
  // r = g/2 = s/2; FB = ramp · r + r: rgb s·s/2 + s/2, alpha 1·s/2 + s/2 = s.
  Compiled c = compile(
      "surface s() {\n"
      "  varying float r = texture(\"ramp\")[1] * .5;\n"
      "  FB = texture(\"ramp\") * r + r;\n"
      "}\n",
      Precision::fp32, {}, "f.islp");
  expect_means(
      c, {},
      [](double s) {
        double rgb = s * s / 2 + s / 2;
        return std::array<double, 4>{rgb, rgb, rgb, s};
      },
      "float arithmetic");
}

TEST(LowerAst, VaryingFloatOperatorAssignmentIsVEqualsVOpE) {
  // acc = 0; three times acc += s/4; acc -= 1/8; acc *= 2; acc /= 4 (× ¼): ((3s/4 − 1/8)·2)/4 in every channel.
  Compiled c = compile(
      "surface s() {\n"
      "  varying float acc = 0;\n"
      "  repeat (3) acc += texture(\"ramp\")[0] * .25;\n"
      "  acc -= .125;\n"
      "  acc *= 2;\n"
      "  acc /= 4;\n"
      "  FB = acc;\n"
      "}\n",
      Precision::fp32, {}, "f.islp");
  expect_means(
      c, {},
      [](double s) {
        double v = (0.75 * s - 0.125) * 2 / 4;
        return std::array<double, 4>{v, v, v, v};
      },
      "acc op= e");
}

TEST(LowerAst, RelationOfAVaryingFloatComputesItIntoFbAndPutsFbBackInEachBranch) {
  // r = 2s: where r > 1.25 (s > 5/8) FB = 1, elsewhere FB = ramp / 2. The pixel centres s = (x + ½)/16 are
  // 1/32 away from 5/8. FB is kept, r drawn into FB for the relation pass, and each branch restores FB first.
  Compiled c = compile(
      "surface s() {\n"
      "  FB = texture(\"ramp\");\n"
      "  varying float r = FB[0] * 2;\n"
      "  if (r > 1.25) FB = 1; else FB *= .5;\n"
      "}\n",
      Precision::fp32, {}, "f.islp");
  expect_means(
      c, {},
      [](double s) {
        return s > 0.625 ? std::array<double, 4>{1, 1, 1, 1} : std::array<double, 4>{s / 2, s / 2, s / 2, 0.5};
      },
      "r > 1.25");
  // Both sides varying: 3g − ½ > 2r holds where s > ½ ((e − f)/2 + ½ compared with ½). Without an else in the
  // source the else branch still restores FB.
  Compiled both = compile(
      "surface s() {\n"
      "  FB = texture(\"ramp\");\n"
      "  varying float r = FB[0];\n"
      "  if (FB[1] * 3 - .5 > r * 2) FB.g = 0;\n"
      "}\n",
      Precision::fp32, {}, "f.islp");
  expect_means(
      both, {},
      [](double s) {
        return std::array<double, 4>{s, s > 0.5 ? 0 : s, s, 1};
      },
      "3g - 1/2 > 2r");
}

TEST(LowerAst, DotSumsTheProductsOfRgbIntoEveryChannel) {
  // dot(a, b) = a.r·b.r + a.g·b.g + a.b·b.b (alpha ignored): a multiply blend and one colour-matrix copy whose
  // first three rows are ones: s·(¼ + ½ + ⅛) = 7s/8 in every channel. 2 passes: the constant rides on the
  // texture pass (GL_MODULATE), then the copy.
  Compiled c =
      compile("surface s() { FB = dot(texture(\"ramp\"), color(.25, .5, .125, 4)); }", Precision::fp32, {}, "d.islp");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  scene::Matrix4 sum{};
  for (int i = 0; i < 3; ++i) sum[i] = {1, 1, 1, 1};
  EXPECT_EQ(std::get<pass::ColourMatrix>(std::get<pass::CopyPass>(p.passes[1]).operation).matrix, sum);
  expect_means(
      c, {},
      [](double s) {
        return std::array<double, 4>{7 * s / 8, 7 * s / 8, 7 * s / 8, 7 * s / 8};
      },
      "dot");
}

TEST(LowerAst, VaryingFloatRefusalsNameWhatIsSupported) {
  // A loop's relation is evaluated again after each iteration, so it must read FB itself.
  Compiled loop = compile("surface s() {\n  varying float r = texture(\"ramp\")[0];\n  while (r > .5) FB *= .5;\n}\n",
                          Precision::fp32, {}, "f.islp");
  EXPECT_NE(loop.errors.find("f.islp:3:10: error: mpshade lowers a varying condition as FB[channel] op value"),
            std::string::npos)
      << loop.errors;
  EXPECT_NE(loop.errors.find("in an if with one relation"), std::string::npos) << loop.errors;
  Compiled compound =
      compile("surface s() {\n  varying float r = texture(\"ramp\")[0];\n  if (FB[0] > .5 && r > .5) FB = 0;\n}\n",
              Precision::fp32, {}, "f.islp");
  EXPECT_NE(compound.errors.find("f.islp:3:21: error: mpshade lowers a varying condition as FB[channel] op value"),
            std::string::npos)
      << compound.errors;
  Compiled noise = compile("surface s() {\n  FB = noise(texture(\"ramp\"));\n}\n", Precision::fp32, {}, "f.islp");
  EXPECT_NE(noise.errors.find("f.islp:2:8: error: noise() of a varying value is not lowered by mpshade yet"),
            std::string::npos)
      << noise.errors;
  EXPECT_NE(noise.errors.find("mpshade lowers dot, length and normalize"), std::string::npos) << noise.errors;
}

}  // namespace
}  // namespace mpshade::ir
