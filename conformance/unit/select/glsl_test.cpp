// Target glsl: a shader is one pass, and the generated fragment program computes on GL what the IR means —
// each operation rounded as binary32 (GLSL `precise`), isl's clamps where isl puts them, control flow per pixel.
#include "core/select/glsl.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/ramp_scene.h"
#include "core/gl/pass_executor.h"
#include "core/ir/shader_builder.h"
#include "core/pass/pass_text.h"

namespace mpshade::select {
namespace {

pass::SourceOrigin line(int n) { return {"test.isl", n}; }

SelectionResult compile(const ir::Shader& shader, Precision precision = Precision::fp32) {
  return glsl_target().select(shader, {precision, CostModel::passes});
}

// The ramp texture is s itself in every channel.
using testing_scenes::ramp_scene;

std::vector<gl::Rgba> run_on_gl(const scene::Scene& scene, const pass::PassProgram& program) {
  gl::PassExecutor executor(scene, scene::builtin_texture);
  return executor.run({pass::ObjectProgram{0, &program, {}}}, {}).pixels;
}

TEST(Glsl, AShaderWithBranchesAndVariablesIsOnePass) {
  // Built as the lowering builds it for glsl: asked whether to redraw `v`, the target says no (a register).
  ir::ShaderBuilder b(false, {}, [](const ir::Expressions& expressions, ir::NodeId root) {
    return glsl_target().draws_in_one_pass(expressions, root);
  });
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.save_framebuffer("v", line(2));
  b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(3));
  b.assign_framebuffer(b.multiply(b.diffuse(), b.variable("v")), line(4));
  b.begin_else();
  b.assign_framebuffer(b.add(b.framebuffer(), b.texture("checker")), line(6));
  b.end_if();
  SelectionResult r = compile(b.finish());
  ASSERT_EQ(r.program.passes.size(), 1u) << pass::format_pass_program(r.program);
  const auto& shader = std::get<pass::ShaderPass>(r.program.passes[0]);
  EXPECT_EQ(shader.program.registers, 1);
  EXPECT_EQ(shader.program.body.size(), 3u);  // FB = ramp, v = FB, the if
  EXPECT_EQ(shader.origin.line, 1);           // reported at the shader's first statement
  EXPECT_EQ(r.program.texture_variable_count, 0);
  EXPECT_EQ(r.program.stencil_bits_used, 0u);
}

TEST(Glsl, TheTargetNeverRedrawsAVariable) {
  // A register is never dearer than drawing the value again, so the lowering's one-pass question says no.
  ir::ShaderBuilder b(false);
  ir::NodeId texture = b.texture("noise");
  ir::Shader shader = b.finish();
  EXPECT_FALSE(glsl_target().draws_in_one_pass(shader.expressions, texture));
  EXPECT_TRUE(glsl_target().capabilities().whole_shader_in_one_pass);
}

TEST(Glsl, EveryOperationRoundsAsBinary32OnGl) {
  // isl+: FB = ramp; FB += 1e8; FB -= 1e8. In binary32 the step at 1e8 is 8, so s + 1e8 rounds to 1e8 for every
  // s < 4 and the result is 0 at every pixel. A compiler allowed to reassociate (GLSL without `precise`: Mesa
  // folds the two constants) gives s instead.
  testing::gl_context();
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.constant({1e8, 1e8, 1e8, 1e8})), line(2));
  b.assign_framebuffer(b.subtract(b.framebuffer(), b.constant({1e8, 1e8, 1e8, 1e8})), line(3));
  std::vector<gl::Rgba> pixels = run_on_gl(ramp_scene(), compile(b.finish()).program);
  for (int x = 0; x < 16; ++x) EXPECT_EQ(pixels[static_cast<size_t>(x)].r, 0.0f) << "column " << x;
}

TEST(Glsl, IslClampsEveryVaryingResultButNotAUniformConstant) {
  // isl: FB = ramp; FB *= 2; FB -= .5 means clamp(clamp(2·s) − .5) (every varying result is clamped where it is
  // produced, spec I.B): 0.5 for s ≥ .5. Clamping only the end would give 2·s − .5, up to 1; clamping the
  // constant 2 to 1 would give s − .5.
  testing::gl_context();
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({2, 2, 2, 2})), line(2));
  b.assign_framebuffer(b.subtract(b.framebuffer(), b.constant({0.5, 0.5, 0.5, 0.5})), line(3));
  std::vector<gl::Rgba> pixels = run_on_gl(ramp_scene(), compile(b.finish()).program);
  for (int x = 0; x < 16; ++x) {
    const double s = (x + 0.5) / 16;
    const double expected = std::clamp(std::min(2 * s, 1.0) - 0.5, 0.0, 1.0);
    EXPECT_NEAR(pixels[static_cast<size_t>(x)].r, expected, 1e-6) << "column " << x;
  }
}

TEST(Glsl, AVaryingIfChoosesPerPixel) {
  // FB = ramp; if (FB[0] > .5) FB = 1 else FB = 0: columns 8…15 (s > .5) are white, the others black.
  testing::gl_context();
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(2));
  b.assign_framebuffer(b.constant({1, 1, 1, 1}), line(3));
  b.begin_else();
  b.assign_framebuffer(b.constant({0, 0, 0, 1}), line(5));
  b.end_if();
  std::vector<gl::Rgba> pixels = run_on_gl(ramp_scene(), compile(b.finish()).program);
  for (int x = 0; x < 16; ++x) {
    bool bright = (x + 0.5) / 16 > 0.5;
    EXPECT_EQ(pixels[static_cast<size_t>(x)].r, bright ? 1.0f : 0.0f) << "column " << x;
  }
}

TEST(Glsl, OverAndMaskedComputeTheirFormulas) {
  // FB = ramp, (s, s, s, 1) (the ramp is grey); FB = masked(FB, (.25, 0, 0, .5), red and alpha): (.25, s, s, .5);
  // FB = over(FB, c) = c·(1 − FB.a) + FB·FB.a with c = (1, 0, .5, 1): r = .5 + .125 = .625, g = .5·s,
  // b = .25 + .5·s, a = .5 + .25 = .75.
  testing::gl_context();
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.masked(b.framebuffer(), b.constant({0.25, 0, 0, 0.5}), 0x9), line(2));
  b.assign_framebuffer(b.over(b.framebuffer(), b.constant({1, 0, 0.5, 1})), line(3));
  std::vector<gl::Rgba> pixels = run_on_gl(ramp_scene(), compile(b.finish()).program);
  for (int x = 0; x < 16; ++x) {
    const double s = (x + 0.5) / 16;
    const gl::Rgba& p = pixels[static_cast<size_t>(x)];
    EXPECT_NEAR(p.r, 0.625, 1e-6) << "column " << x;
    EXPECT_NEAR(p.g, 0.5 * s, 1e-6) << "column " << x;
    EXPECT_NEAR(p.b, 0.25 + 0.5 * s, 1e-6) << "column " << x;
    EXPECT_NEAR(p.a, 0.75, 1e-6) << "column " << x;
  }
}

TEST(Glsl, NestingBeyondTheLimitIsAnErrorNamingTheLine) {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  for (int depth = 0; depth <= glsl_max_varying_nesting; ++depth)
    b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(10 + depth));
  b.assign_framebuffer(b.constant({1, 1, 1, 1}), line(200));
  for (int depth = 0; depth <= glsl_max_varying_nesting; ++depth) b.end_if();
  try {
    compile(b.finish());
    FAIL() << "nesting " << glsl_max_varying_nesting + 1 << " deep was accepted";
  } catch (const SelectionError& error) {
    EXPECT_EQ(error.origin().line, 10 + glsl_max_varying_nesting);
    EXPECT_NE(std::string(error.what()).find("at most 64"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace mpshade::select
