// Pass selection for gl12: the seed paper's examples, allocation of texture variables and stencil bits,
// isl clamping, errors; and compiled programs run on the simulator against the shader's meaning.
#include "core/select/gl12.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/ramp_scene.h"
#include "core/gl/gbuffer.h"
#include "core/gl/pass_executor.h"
#include "core/ir/shader_builder.h"
#include "core/pass/pass_text.h"
#include "refrender/lighting.h"
#include "refrender/pass_simulator.h"

namespace mpshade::select {
namespace {

pass::SourceOrigin line(int n) { return {"test.isl", n}; }

int count_kind(const pass::PassProgram& program, size_t kind) {
  int n = 0;
  for (const pass::Pass& p : program.passes) n += p.index() == kind ? 1 : 0;
  return n;
}
constexpr size_t copy_kind = 1, copytex_kind = 2;  // pass::Pass alternatives (GeomPass is 0)

SelectionResult compile(const ir::Shader& shader, Precision precision = Precision::fp32) {
  return select_gl12(shader, {precision, CostModel::passes});
}

TEST(Gl12, TextureTimesConstantIsOnePass) {
  // FB = texture("noise"); FB *= color(.5, .5, .5, 1);  — the seed paper's example of one pass.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("noise"), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({0.5, 0.5, 0.5, 1})), line(2));
  SelectionResult r = compile(b.finish());
  ASSERT_EQ(r.program.passes.size(), 1u) << pass::format_pass_program(r.program);
  const auto& geom = std::get<pass::GeomPass>(r.program.passes[0]);
  const auto& lookup = std::get<pass::TextureLookup>(geom.source);
  EXPECT_EQ(lookup.modulate, (pass::Colour{0.5, 0.5, 0.5, 1}));
  EXPECT_FALSE(geom.state.blend.enabled);
}

TEST(Gl12, ComposedStatementsKeepTheirOwnSourceLines) {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("noise"), line(7));
  b.assign_framebuffer(b.add(b.framebuffer(), b.diffuse()), line(8));
  SelectionResult r = compile(b.finish());
  ASSERT_EQ(r.program.passes.size(), 2u);
  EXPECT_EQ(std::get<pass::GeomPass>(r.program.passes[0]).origin.line, 7);
  EXPECT_EQ(std::get<pass::GeomPass>(r.program.passes[1]).origin.line, 8);
}

TEST(Gl12, OnePassVariableIsRedrawnNotStored) {
  // FB = texture("a"); v = FB; FB = diffuse(); FB *= v;  → draw diffuse, draw the texture modulating.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("bricks"), line(1));
  b.save_framebuffer("v", line(2));
  b.assign_framebuffer(b.diffuse(), line(3));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.variable("v")), line(4));
  SelectionResult r = compile(b.finish());
  EXPECT_EQ(r.program.passes.size(), 2u) << pass::format_pass_program(r.program);
  EXPECT_EQ(r.program.texture_variable_count, 0);
  EXPECT_EQ(count_kind(r.program, copytex_kind), 0);
}

TEST(Gl12, FramebufferTimesTextureTimesConstantIsOneModulatedBlend) {
  // FB = diffuse(); FB *= texture("silk"); FB *= .15;  — (FB · t) · c = FB · (t · c): the paper's celtic ending.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.diffuse(), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("silk")), line(2));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({0.15, 0.15, 0.15, 0.15})), line(3));
  SelectionResult r = compile(b.finish());
  ASSERT_EQ(r.program.passes.size(), 2u) << pass::format_pass_program(r.program);
  const auto& blend = std::get<pass::GeomPass>(r.program.passes[1]);
  const auto& lookup = std::get<pass::TextureLookup>(blend.source);
  EXPECT_EQ(lookup.texture, "silk");
  EXPECT_EQ(lookup.modulate, (pass::Colour{0.15, 0.15, 0.15, 0.15}));
  EXPECT_EQ(blend.state.blend.source, pass::BlendFactor::destination_colour);
  EXPECT_EQ(blend.state.blend.destination, pass::BlendFactor::zero);
}

TEST(Gl12, TheModulatedBlendIsFoundInEveryOperandOrder) {
  // FB = diffuse(); FB = texture("silk") * FB; FB = 0.15 * FB;  — the same product as the test above written
  // the other way round: written once in the table, the rule is expanded to every commuted pattern (ir::commutes),
  // so this is two passes too, not three (diffuse, texture blend, constant blend).
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.diffuse(), line(1));
  b.assign_framebuffer(b.multiply(b.texture("silk"), b.framebuffer()), line(2));
  b.assign_framebuffer(b.multiply(b.constant({0.15, 0.15, 0.15, 0.15}), b.framebuffer()), line(3));
  SelectionResult r = compile(b.finish());
  ASSERT_EQ(r.program.passes.size(), 2u) << pass::format_pass_program(r.program);
  const auto& blend = std::get<pass::GeomPass>(r.program.passes[1]);
  const auto& lookup = std::get<pass::TextureLookup>(blend.source);
  EXPECT_EQ(lookup.texture, "silk");
  EXPECT_EQ(lookup.modulate, (pass::Colour{0.15, 0.15, 0.15, 0.15}));
  EXPECT_EQ(blend.state.blend.source, pass::BlendFactor::destination_colour);
}

TEST(Gl12, TheTableDecidesWhatOnePassDraws) {
  // Texture · constant is one GL_MODULATE pass in the table, so the lowering's one-pass question (asked of the
  // table) says yes; texture + constant and texture · texture need the framebuffer, so no.
  ir::ShaderBuilder b(false);
  const ir::NodeId modulated = b.multiply(b.constant({0.5, 0.5, 0.5, 1}), b.texture("noise"));
  const ir::NodeId sum = b.add(b.texture("noise"), b.constant({0.5, 0.5, 0.5, 1}));
  const ir::NodeId product = b.multiply(b.texture("noise"), b.texture("bricks"));
  const ir::NodeId lit = b.diffuse();
  b.assign_framebuffer(lit, line(1));
  const ir::Shader shader = b.finish();
  EXPECT_TRUE(gl12_draws_in_one_pass(shader.expressions, modulated));
  EXPECT_FALSE(gl12_draws_in_one_pass(shader.expressions, sum));
  EXPECT_FALSE(gl12_draws_in_one_pass(shader.expressions, product));
  EXPECT_TRUE(gl12_draws_in_one_pass(shader.expressions, lit));
}

TEST(Gl12, AVariableHoldingTextureTimesConstantIsRedrawn) {
  // FB = texture("checker"); FB *= 0.5; v = FB; FB = diffuse(); FB *= v; FB += v;  — v is one GL_MODULATE pass,
  // so each use redraws it: diffuse, v blended dst·src, v blended src + dst (the isl+ add needs no clamp) = 3
  // passes and no texture variable. Asking only "is it a leaf" saved v: 5 passes (the modulated texture, save,
  // diffuse, two restores blended) and one variable.
  ir::ShaderBuilder b(false, {}, gl12_draws_in_one_pass);
  b.assign_framebuffer(b.texture("checker"), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({0.5, 0.5, 0.5, 0.5})), line(2));
  b.save_framebuffer("v", line(3));
  b.assign_framebuffer(b.diffuse(), line(4));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.variable("v")), line(5));
  b.assign_framebuffer(b.add(b.framebuffer(), b.variable("v")), line(6));
  SelectionResult r = compile(b.finish());
  EXPECT_EQ(r.program.passes.size(), 3u) << pass::format_pass_program(r.program);
  EXPECT_EQ(r.program.texture_variable_count, 0);
}

TEST(Gl12, AddingZeroAndMultiplyingByOneAreNoPasses) {
  // x + 0, 0 + x, x − 0, x · 1 and 1 · x are x for every float: no pass, and no isl clamp (an isl value is in
  // [0, 1] already). A hidden parameter that is 0 now is kept: it may change without a recompile.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("noise"), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.constant({0, 0, 0, 0})), line(2));
  b.assign_framebuffer(b.add(b.constant({0, 0, 0, 0}), b.framebuffer()), line(3));
  b.assign_framebuffer(b.subtract(b.framebuffer(), b.constant({0, 0, 0, 0})), line(4));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({1, 1, 1, 1})), line(5));
  b.assign_framebuffer(b.multiply(b.constant({1, 1, 1, 1}), b.framebuffer()), line(6));
  SelectionResult folded = compile(b.finish(), Precision::fp16);
  EXPECT_EQ(folded.program.passes.size(), 1u) << pass::format_pass_program(folded.program);

  ir::ShaderBuilder kept(true);
  kept.assign_framebuffer(kept.texture("noise"), line(1));
  kept.assign_framebuffer(kept.add(kept.framebuffer(), kept.constant({0, 0, 0, 0.5})), line(2));  // not all 0
  kept.assign_framebuffer(kept.add(kept.framebuffer(), kept.parameter(kept.add_hidden_parameter())), line(3));
  SelectionResult unfolded = compile(kept.finish(), Precision::fp16);
  EXPECT_EQ(unfolded.program.passes.size(), 5u)  // texture, then two adds each with its clamp
      << pass::format_pass_program(unfolded.program);
}

ir::Shader celtic_like(bool clamp) {
  // FB = diffuse(); FB *= color(.5,.2,0,1); a = FB; FB = specular(30); FB += a;  (the paper's celtic start)
  ir::ShaderBuilder b(clamp);
  b.assign_framebuffer(b.diffuse(), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({0.5, 0.2, 0, 1})), line(2));
  b.save_framebuffer("a", line(3));
  b.assign_framebuffer(b.specular(30), line(4));
  b.assign_framebuffer(b.add(b.framebuffer(), b.variable("a")), line(5));
  return b.finish();
}

TEST(Gl12, SavedVariableCostsOneCopyAndOneRestore) {
  SelectionResult r = compile(celtic_like(false));
  // diffuse, ×constant, save a, specular, + restore(a): 5 passes, one texture variable.
  EXPECT_EQ(r.program.passes.size(), 5u) << pass::format_pass_program(r.program);
  EXPECT_EQ(r.program.texture_variable_count, 1);
  EXPECT_EQ(count_kind(r.program, copytex_kind), 1);
  const auto& last = std::get<pass::GeomPass>(r.program.passes[4]);
  EXPECT_TRUE(std::holds_alternative<pass::RestoreVariable>(last.source));
  EXPECT_EQ(last.state.blend.source, pass::BlendFactor::one);
  EXPECT_EQ(last.state.blend.destination, pass::BlendFactor::one);
  EXPECT_EQ(last.origin.line, 5);
}

TEST(Gl12, IslClampsAfterAddsExceptAtRgba8) {
  SelectionResult float_result = compile(celtic_like(true), Precision::fp16);
  EXPECT_EQ(float_result.program.passes.size(), 6u);  // + one clamping copy
  EXPECT_EQ(count_kind(float_result.program, copy_kind), 1);
  EXPECT_TRUE(float_result.program.clamp_fragment_colours);
  SelectionResult rgba8_result = compile(celtic_like(true), Precision::rgba8);
  EXPECT_EQ(rgba8_result.program.passes.size(), 5u);  // the format clamps for free
}

TEST(Gl12, FramebufferTimesItselfSavesATemporary) {
  // FB = texture; FB += diffuse; FB = FB * FB: the product needs the value twice, so one copy is saved.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("noise"), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.diffuse()), line(2));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.framebuffer()), line(3));
  SelectionResult r = compile(b.finish());
  // texture, +diffuse (pending tree drawn first), save, restore·FB blend: 4 passes.
  EXPECT_EQ(r.program.passes.size(), 4u) << pass::format_pass_program(r.program);
  EXPECT_EQ(count_kind(r.program, copytex_kind), 1);
}

TEST(Gl12, DisjointLiveRangesShareATextureVariable) {
  ir::ShaderBuilder b(false);
  for (int round = 0; round < 3; ++round) {
    std::string name = "v" + std::to_string(round);
    // Each round reads the previous round's result, so every save is live (an unread save costs nothing).
    b.assign_framebuffer(round == 0 ? b.diffuse() : b.multiply(b.framebuffer(), b.diffuse()), line(10 * round + 1));
    b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("noise")), line(10 * round + 2));
    b.save_framebuffer(name, line(10 * round + 3));
    b.assign_framebuffer(b.specular(10), line(10 * round + 4));
    b.assign_framebuffer(b.add(b.framebuffer(), b.variable(name)), line(10 * round + 5));
  }
  SelectionResult r = compile(b.finish());
  EXPECT_EQ(count_kind(r.program, copytex_kind), 3) << pass::format_pass_program(r.program);
  EXPECT_EQ(r.program.texture_variable_count, 1);
}

TEST(Gl12, VaryingIfUsesOneStencilBitPerLevelAndBothBranches) {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(2));
  b.assign_framebuffer(b.constant({1, 1, 1, 1}), line(3));
  b.begin_if({1, pass::Comparison::less, 0.75, -1}, line(4));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({1, 0, 0, 1})), line(5));
  b.end_if();
  b.begin_else();
  b.assign_framebuffer(b.constant({0, 0, 0, 1}), line(7));
  b.end_if();
  SelectionResult r = compile(b.finish());
  EXPECT_EQ(r.program.stencil_bits_used, 0x83u);
  // The inner body runs where bits 0 and 1 are set (with the coverage bit); the else where bit 0 is clear.
  const auto& inner = std::get<pass::GeomPass>(r.program.passes[6]);
  EXPECT_EQ(inner.state.stencil.reference, 0x83u);
  EXPECT_EQ(inner.state.stencil.read_mask, 0x83u);
  const auto& otherwise = std::get<pass::GeomPass>(r.program.passes.back());
  EXPECT_EQ(otherwise.state.stencil.reference, 0x80u);
  EXPECT_EQ(otherwise.state.stencil.read_mask, 0x81u);
  EXPECT_EQ(otherwise.origin.line, 7);
}

TEST(Gl12, NestingBeyondTheStencilBitsIsAnErrorNamingTheLine) {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  for (int level = 0; level < 8; ++level) b.begin_if({0, pass::Comparison::greater, 0.1 * level, -1}, line(10 + level));
  b.assign_framebuffer(b.constant({1, 1, 1, 1}), line(30));
  for (int level = 0; level < 8; ++level) b.end_if();
  try {
    compile(b.finish());
    FAIL() << "eight nested varying ifs were accepted";
  } catch (const SelectionError& error) {
    EXPECT_EQ(error.origin().line, 17);  // the eighth level
    EXPECT_NE(std::string(error.what()).find("nested 8 deep"), std::string::npos) << error.what();
  }
}

// ---- compiled programs against what the shader means, on the exact simulator ----

scene::Scene sphere_scene() {
  scene::Scene scene;
  scene.width = 32;
  scene.height = 32;
  scene.camera = scene::default_camera_for(scene::GeometryKind::sphere);
  scene.objects.push_back({scene::GeometryKind::sphere, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}, {0.9, 0.9, 0.9}));
  return scene;
}

TEST(Gl12, CompiledCelticStartMeansDiffuseTimesColourPlusSpecular) {
  testing::gl_context();
  scene::Scene scene = sphere_scene();
  SelectionResult r = compile(celtic_like(false));
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  gl::GBuffer g = gl::rasterize_gbuffer(scene, all, 0);
  reference::SimulatedImage image =
      reference::simulate_passes(scene, {g}, {pass::ObjectProgram{0, &r.program, {}}}, scene::builtin_texture, {});
  int checked = 0;
  for (size_t p = 0; p < g.object_index.size(); ++p) {
    if (g.object_index[p] < 0) continue;
    scene::Vec3 n = scene::normalize({g.normal[p][0], g.normal[p][1], g.normal[p][2]});
    scene::Vec3 position{g.position[p][0], g.position[p][1], g.position[p][2]};
    double diffuse = reference::diffuse_light(scene.lights, position, n).r;
    double specular = reference::specular_light(scene.lights, scene.camera, position, n, 30).r;
    EXPECT_NEAR(image.pixels[p][0], diffuse * 0.5 + specular, 1e-12);
    EXPECT_NEAR(image.pixels[p][1], diffuse * 0.2 + specular, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(Gl12, CompiledVaryingIfOnTheRampRunsOnGlAsOnTheSimulator) {
  testing::gl_context();
  const scene::Scene scene = testing_scenes::ramp_scene();
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(2));
  b.assign_framebuffer(b.constant({1, 1, 1, 1}), line(3));
  b.begin_else();
  b.assign_framebuffer(b.constant({0, 0, 0, 1}), line(5));
  b.end_if();
  SelectionResult r = compile(b.finish());
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::FrameResult frame = executor.run({pass::ObjectProgram{0, &r.program, {}}}, {});
  for (int x = 0; x < 16; ++x) {
    bool bright = (x + 0.5) / 16 > 0.5;  // columns 8…15
    EXPECT_EQ(frame.pixels[static_cast<size_t>(x)].r, bright ? 1.0f : 0.0f) << "column " << x;
  }
}

}  // namespace
}  // namespace mpshade::select
