// Target glsl under --limits: the resource counts on hand-made programs, fit and no fit, the greedy partition's
// passes, the exhaustive search's optimum, the errors, and partitioned programs rendering as the one-pass
// program does on the pass simulator and on GL.
#include "core/select/glsl_partition.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gbuffer.h"
#include "core/gl/pass_executor.h"
#include "core/ir/shader_builder.h"
#include "core/pass/pass_text.h"
#include "core/select/glsl.h"
#include "core/select/target.h"
#include "refrender/pass_simulator.h"

namespace mpshade::select {
namespace {

using pass::FragmentNode;
using pass::FragmentOperation;

pass::SourceOrigin line(int n) { return {"test.isl", n}; }

// A hand-made fragment program, node by node.
struct ProgramBuilder {
  pass::FragmentProgram program;
  int push(FragmentNode node) {
    program.nodes.push_back(std::move(node));
    return static_cast<int>(program.nodes.size() - 1);
  }
  int source(pass::FragmentSource from) {
    FragmentNode node;
    node.source = std::move(from);
    return push(node);
  }
  int texture(const std::string& name) { return source(pass::TextureLookup{name}); }
  int constant(double value) { return source(pass::ConstantColour{{value, value, value, value}, -1}); }
  int operation(FragmentOperation operation, int a, int b = -1, int index = 0) {
    FragmentNode node;
    node.operation = operation;
    node.operands = {a, b};
    node.index = index;
    return push(node);
  }
  int framebuffer() { return operation(FragmentOperation::framebuffer, -1); }
  int reg(int r) { return operation(FragmentOperation::variable, -1, -1, r); }
  void assign(int node, int at) { program.body.emplace_back(pass::FragmentAssign{node, line(at)}); }
  void save(int r, int at) {
    program.body.emplace_back(pass::FragmentSave{r, line(at)});
    program.registers = std::max(program.registers, r + 1);
  }
};

TEST(GlslLimits, LimitsParseAndNameTheConfiguredTarget) {
  auto parsed = parse_program_limits("instructions=8,temporaries=4");
  ASSERT_TRUE(std::holds_alternative<ProgramLimits>(parsed));
  EXPECT_EQ(std::get<ProgramLimits>(parsed), (ProgramLimits{8, 0, 4}));
  EXPECT_EQ(program_limits_text({8, 0, 4}, ':'), "instructions=8:temporaries=4");
  for (const char* bad : {"", "foo=3", "textures=0", "textures=-1", "textures=2x", "textures", "textures=2,textures=3",
                          "instructions=8,"}) {
    auto problem = parse_program_limits(bad);
    EXPECT_TRUE(std::holds_alternative<std::string>(problem)) << bad;
  }
  EXPECT_NE(std::get<std::string>(parse_program_limits("foo=3")).find("unknown limit 'foo'"), std::string::npos);

  const Target* limited = find_target("glsl:instructions=8:textures=2");
  ASSERT_NE(limited, nullptr);
  EXPECT_EQ(limited->name(), "glsl:instructions=8:textures=2");
  EXPECT_FALSE(limited->capabilities().whole_shader_in_one_pass);
  EXPECT_EQ(find_target("glsl:textures=2:instructions=8"), find_target("glsl:instructions=8:textures=2"));
  EXPECT_EQ(find_target("gl12:instructions=8"), nullptr);  // gl12 takes no limits
  EXPECT_EQ(find_target("glsl:colours=3"), nullptr);
  EXPECT_EQ(target_options_text("glsl:instructions=8:textures=2"), " --target glsl --limits instructions=8,textures=2");
  EXPECT_EQ(target_options_text("gl12"), "");
}

TEST(GlslLimits, CountsOfAHandMadeProgram) {
  // FB = ramp + checker · 0.5: texture reads 1 each, the multiply and the add 1 each, the constant 0: 4
  // instructions; two images; Sethi–Ullman: the product needs 1 (constant operands need none), the sum of two
  // 1-register operands 2.
  ProgramBuilder b;
  const int sum = b.operation(FragmentOperation::add, b.texture("ramp"),
                              b.operation(FragmentOperation::multiply, b.texture("checker"), b.constant(0.5)));
  b.assign(sum, 1);
  EXPECT_EQ(measure_program(b.program, {}), (ProgramResources{4, 2, 2}));
}

TEST(GlslLimits, CountsOfFramebufferRegistersLightingAndTables) {
  // FB = FB · diffuse(lights 0 and 1); v = FB; FB = v + lookup(FB, table 0).
  // Instructions: the incoming FB read 1; diffuse 3 + 6 per light = 15, the multiply 1; the save's MOV 1; the
  // lookup 5 and the add 1: 24. Texture units: the framebuffer copy and table 0: 2. Temporaries: FB · diffuse
  // needs 2; at the last statement v is live (1) and v + lookup(FB) needs max(0, 1) = 1 more: 2.
  ProgramBuilder b;
  const int lit = b.source(pass::Lighting{pass::LightingTerm::diffuse, 0, {std::vector<int>{0, 1}, std::nullopt}});
  b.assign(b.operation(FragmentOperation::multiply, b.framebuffer(), lit), 1);
  b.save(0, 2);
  b.assign(b.operation(FragmentOperation::add, b.reg(0), b.operation(FragmentOperation::lookup, b.framebuffer())), 3);
  EXPECT_EQ(measure_program(b.program, {}), (ProgramResources{24, 2, 2}));

  // A term over every light costs what the scene has: specular 6 + 13 per light; one light when it is unknown.
  FragmentNode specular;
  specular.source = pass::Lighting{pass::LightingTerm::specular, 20, {}};
  EXPECT_EQ(node_instructions(specular, {}), 19);
  EXPECT_EQ(node_instructions(specular, {3}), 45);
  FragmentNode node;
  node.source = pass::EnvironmentLookup{"sky"};
  EXPECT_EQ(node_instructions(node, {}), 10);
  node.source = pass::TextureLookup{"ramp", scene::Matrix4::identity(), {0.5, 0.5, 0.5, 1}};
  EXPECT_EQ(node_instructions(node, {}), 2);  // TEX and the modulation's MUL
  node.source = pass::RestoreVariable{0};
  EXPECT_EQ(node_instructions(node, {}), 1);
  node.operation = FragmentOperation::clamp;  // a saturate modifier: free
  EXPECT_EQ(node_instructions(node, {}), 0);
}

TEST(GlslLimits, TemporariesCountTheDeepestBalancedTree) {
  // (t1 · t2) + (t3 · t4): each product needs 2 registers, their sum 3 (Sethi–Ullman).
  ProgramBuilder b;
  const int left = b.operation(FragmentOperation::multiply, b.texture("ramp"), b.texture("checker"));
  const int right = b.operation(FragmentOperation::multiply, b.texture("grid"), b.texture("noise"));
  b.assign(b.operation(FragmentOperation::add, left, right), 1);
  EXPECT_EQ(measure_program(b.program, {}).temporaries, 3);
  EXPECT_EQ(exceeded_limit(measure_program(b.program, {}), {0, 0, 2}), "temporaries=3 over the limit temporaries=2");
  EXPECT_EQ(exceeded_limit(measure_program(b.program, {}), {0, 0, 3}), "");
}

// isl+: FB = ramp + checker · grid.
ir::Shader three_textures() {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.add(b.texture("ramp"), b.multiply(b.texture("checker"), b.texture("grid"))), line(1));
  return b.finish();
}

// FB = ramp; FB = FB + checker · grid, as a fragment program (the IR's partial evaluation would fold the two
// statements into one).
pass::FragmentProgram framebuffer_then_product() {
  ProgramBuilder b;
  b.assign(b.texture("ramp"), 1);
  b.assign(b.operation(FragmentOperation::add, b.framebuffer(),
                       b.operation(FragmentOperation::multiply, b.texture("checker"), b.texture("grid"))),
           2);
  return b.program;
}

pass::PassProgram one_pass(const pass::FragmentProgram& program) {
  pass::PassProgram result;
  pass::ShaderPass shader{program, {}, line(1)};
  shader.state.depth = {true, pass::Comparison::equal, false};
  result.passes.emplace_back(std::move(shader));
  return result;
}

pass::PassProgram partitioned(const pass::FragmentProgram& program, const ProgramLimits& limits) {
  PartitionedProgram parts = partition_program(program, limits, {});
  pass::PassProgram result;
  result.passes = std::move(parts.passes);
  result.texture_variable_count = parts.texture_variables;
  result.stencil_bits_used = parts.stencil_bits_used;
  return result;
}

// S: a fragment program, C: a save to a texture, K: a stencil clear, R: a relation's fragment program (it writes
// no colour), Q: a loop's occlusion query.
std::string kinds(const pass::PassProgram& program) {
  std::string text;
  for (const pass::Pass& p : program.passes) {
    if (const auto* shader = std::get_if<pass::ShaderPass>(&p))
      text += shader->state.mask == pass::ChannelMask{false, false, false, false} ? "R" : "S";
    else
      text += std::holds_alternative<pass::CopyTexturePass>(p) ? "C"
              : std::holds_alternative<pass::ClearPass>(p)     ? "K"
              : std::holds_alternative<pass::QueryPass>(p)     ? "Q"
                                                               : "?";
  }
  return text;
}

TEST(GlslLimits, AProgramThatFitsStaysOnePass) {
  // Three texture units: textures=3 fits, and so does no limit at all.
  for (const ProgramLimits& limits : {ProgramLimits{}, ProgramLimits{0, 3, 0}}) {
    SelectionResult r = select_glsl(three_textures(), {}, limits);
    EXPECT_EQ(kinds(r.program), "S");
    EXPECT_EQ(r.program.texture_variable_count, 0);
  }
}

TEST(GlslLimits, ATreeOverTheTextureLimitIsCutWhereOneCutSuffices) {
  // textures=2: the sum reads three images. Bottom-up, the product fits (2 units) and the sum does not; cutting
  // the product (the costlier operand, 3 instructions against the ramp's 1) leaves ramp + variable: 2 units. The
  // product's pass, its save, the sum's pass.
  SelectionResult r = select_glsl(three_textures(), {}, {0, 2, 0});
  EXPECT_EQ(kinds(r.program), "SCS") << pass::format_pass_program(r.program);
  EXPECT_EQ(r.program.texture_variable_count, 1);
  EXPECT_NE(r.explanation.find("partitioned into 3 passes"), std::string::npos) << r.explanation;
  for (const pass::Pass& p : r.program.passes) {
    if (const auto* shader = std::get_if<pass::ShaderPass>(&p)) {
      EXPECT_EQ(exceeded_limit(measure_program(shader->program, {}), {0, 2, 0}), "");
    }
  }
}

TEST(GlslLimits, TheIncomingFramebufferIsSavedBeforeAPieceOverwritesIt) {
  // textures=2: FB = ramp fits; FB + checker · grid then needs the framebuffer copy and two images, so it starts
  // a pass and its product is cut. The product's pass overwrites the framebuffer the sum reads, so FB is saved
  // first: ramp's pass, save FB, product's pass, save it, the sum's pass.
  const pass::PassProgram r = partitioned(framebuffer_then_product(), {0, 2, 0});
  EXPECT_EQ(kinds(r), "SCSCS") << pass::format_pass_program(r);
  EXPECT_EQ(r.texture_variable_count, 2);
}

TEST(GlslLimits, TheExhaustiveSearchFindsTheOptimum) {
  // FB = ramp + checker · grid under textures=2: one pass cannot hold three images, and two passes cannot pass a
  // value within one statement without a save between them, so 3 (pass, save, pass) is the fewest; the greedy
  // finds the same.
  ProgramBuilder b;
  b.assign(b.operation(FragmentOperation::add, b.texture("ramp"),
                       b.operation(FragmentOperation::multiply, b.texture("checker"), b.texture("grid"))),
           1);
  EXPECT_EQ(optimal_pass_count(b.program, {0, 2, 0}, {}), 3);
  EXPECT_EQ(partition_program(b.program, {0, 2, 0}, {}).passes.size(), 3u);

  // (t1 + t2) + (t3 + t4) under instructions=3: a pass computes at most one sum of two reads (1 + 1 + 1), so
  // the three sums take three fragment programs, and the two whose values the last one reads need a save each:
  // 5 at the fewest.
  ProgramBuilder c;
  const int left = c.operation(FragmentOperation::add, c.texture("ramp"), c.texture("checker"));
  const int right = c.operation(FragmentOperation::add, c.texture("grid"), c.texture("noise"));
  c.assign(c.operation(FragmentOperation::add, left, right), 1);
  EXPECT_EQ(optimal_pass_count(c.program, {3, 0, 0}, {}), 5);
  EXPECT_EQ(partition_program(c.program, {3, 0, 0}, {}).passes.size(), 5u);
  // Six nodes could be cut: over a bound of 2 the search declines rather than answer slowly.
  EXPECT_EQ(optimal_pass_count(c.program, {3, 0, 0}, {}, 2), std::nullopt);
  // A node no budget lets one pass compute: no partition fits.
  EXPECT_EQ(optimal_pass_count(c.program, {2, 0, 0}, {}), std::nullopt);
}

TEST(GlslLimits, AVariableReadInALaterPassIsSavedToATexture) {
  // FB = ramp; v = FB; FB = checker · grid; FB = FB + v under instructions=3, textures=2. ramp and the save fit
  // one pass (2 instructions); the product (3) starts a second; the sum does not fit beside it (3 + 1 + 1), so it
  // is a third, which reads v: v is kept in a texture variable, copied once after the first pass (which then
  // ends at the save), and the sum's pass (FB read 1, v's restore 1, the add 1; two units) fits.
  ProgramBuilder b;
  b.assign(b.texture("ramp"), 1);
  b.save(0, 2);
  b.assign(b.operation(FragmentOperation::multiply, b.texture("checker"), b.texture("grid")), 3);
  b.assign(b.operation(FragmentOperation::add, b.framebuffer(), b.reg(0)), 4);
  PartitionedProgram parts = partition_program(b.program, {3, 2, 0}, {});
  pass::PassProgram r;
  r.passes = parts.passes;
  EXPECT_EQ(kinds(r), "SCSS") << pass::format_pass_program(r) << parts.description;
  EXPECT_EQ(parts.saved_registers, std::vector<int>{0});
  EXPECT_EQ(parts.cuts, 0);
}

// isl+: FB = diffuse (every light) at line 7, and selection options for a scene of two direct lights.
ir::Shader diffuse_shader() {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.diffuse(), line(7));
  return b.finish();
}
SelectionOptions two_lights() {
  SelectionOptions options;
  options.direct_light_count = 2;
  return options;
}

TEST(GlslLimits, ANodeThatAloneExceedsALimitIsAnErrorNamingItsLine) {
  // diffuse over every light of a 2-light scene (3 + 6·2 = 15 instructions) is split into its lights (9 each):
  // at instructions=12 the second light's term, the restored first, their sum and alpha 1 (9 + 1 + 1 + 1) fit
  // one pass; a single light's 9 cannot fit 8.
  const ir::Shader shader = diffuse_shader();
  SelectionResult split = select_glsl(shader, two_lights(), {12, 0, 0});
  EXPECT_EQ(kinds(split.program), "SCS") << pass::format_pass_program(split.program);
  try {
    select_glsl(shader, two_lights(), {8, 0, 0});
    ADD_FAILURE() << "no error";
  } catch (const SelectionError& error) {
    EXPECT_EQ(error.origin().line, 7);
    EXPECT_NE(std::string(error.what())
                  .find("diffuse term over 1 light needs instructions=9 over the limit "
                        "instructions=8"),
              std::string::npos)
        << error.what();
  }
  // A binary operation on two varying values needs two units when both are restored: textures=1 cannot.
  EXPECT_THROW(select_glsl(three_textures(), {}, {0, 1, 0}), SelectionError);
}

// A 16 × 16 quad, fp32 or rgba8.
scene::Scene quad_scene() {
  scene::Scene scene;
  scene.width = 16;
  scene.height = 16;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  return scene;
}

std::vector<std::array<double, 4>> simulate(const scene::Scene& scene, const pass::PassProgram& program,
                                            reference::SimulationMode mode, Precision precision) {
  testing::gl_context();  // the G-buffer is rasterised on GL
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  gl::GBuffer g = gl::rasterize_gbuffer(scene, all, 0);
  reference::SimulationOptions options;
  options.mode = mode;
  options.precision = precision;
  return reference::simulate_passes(scene, {g}, {pass::ObjectProgram{0, &program, {}}}, scene::builtin_texture, options)
      .pixels;
}

std::vector<gl::Rgba> run_on_gl(const scene::Scene& scene, const pass::PassProgram& program, Precision precision) {
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.precision = precision;
  return executor.run({pass::ObjectProgram{0, &program, {}}}, options).pixels;
}

TEST(GlslLimits, APartitionedProgramRendersAsTheOnePassProgram) {
  // The partition changes only where values are kept: in exact simulation nothing is rounded, so the 5-pass
  // partition of FB = ramp; FB = FB + checker · grid gives the one-pass program's values exactly. At fp32 on GL
  // every intermediate is a binary32 value and an fp32 store keeps it exactly, so the images are bit-identical;
  // at rgba8 each of the two intermediates rounds to 1/255 (at most 1/510 off), which moves the final sum by at
  // most 1/255 before its own rounding: at most one step of 1/255 apart.
  const pass::PassProgram one = one_pass(framebuffer_then_product());
  const pass::PassProgram parts = partitioned(framebuffer_then_product(), {0, 2, 0});
  ASSERT_EQ(kinds(parts), "SCSCS");
  const scene::Scene scene = quad_scene();
  const auto exact_one = simulate(scene, one, reference::SimulationMode::exact, Precision::fp32);
  const auto exact_parts = simulate(scene, parts, reference::SimulationMode::exact, Precision::fp32);
  ASSERT_EQ(exact_one.size(), exact_parts.size());
  for (std::size_t p = 0; p < exact_one.size(); ++p)
    for (std::size_t c = 0; c < 4; ++c) EXPECT_EQ(exact_one[p][c], exact_parts[p][c]) << p;

  const auto gl_one = run_on_gl(scene, one, Precision::fp32);
  const auto gl_parts = run_on_gl(scene, parts, Precision::fp32);
  for (std::size_t p = 0; p < gl_one.size(); ++p) {
    EXPECT_EQ(gl_one[p].r, gl_parts[p].r) << p;
    EXPECT_EQ(gl_one[p].a, gl_parts[p].a) << p;
  }
  const auto byte_one = run_on_gl(scene, one, Precision::rgba8);
  const auto byte_parts = run_on_gl(scene, parts, Precision::rgba8);
  for (std::size_t p = 0; p < byte_one.size(); ++p)
    EXPECT_LE(std::fabs(byte_one[p].g - byte_parts[p].g), 1.0 / 255 + 1e-6) << p;
}

TEST(GlslLimits, ALightingTermSplitPerLightRendersAsTheWholeTerm) {
  // diffuse over two lights at instructions=12: the first light in a pass of its own, summed through a texture
  // variable with alpha 1. In exact simulation the sum (l0 + l1) is the term's own sum (the lighting formulas add
  // the lights in the same order, from 0), so the images agree to fp64 rounding of the geometry (1e-12).
  const ir::Shader shader = diffuse_shader();
  const SelectionResult one = select_glsl(shader, two_lights());
  const SelectionResult parts = select_glsl(shader, two_lights(), {12, 0, 0});
  ASSERT_EQ(kinds(parts.program), "SCS");
  scene::Scene scene = quad_scene();
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}, {0.6, 0.5, 0.4}));
  scene.lights.push_back(scene::distant_light_toward({-1, 0.5, 1}, {0.3, 0.4, 0.2}));
  const auto whole = simulate(scene, one.program, reference::SimulationMode::exact, Precision::fp32);
  const auto split = simulate(scene, parts.program, reference::SimulationMode::exact, Precision::fp32);
  for (std::size_t p = 0; p < whole.size(); ++p)
    for (std::size_t c = 0; c < 4; ++c) EXPECT_NEAR(whole[p][c], split[p][c], 1e-12) << p << " " << c;
}

// isl+: FB = ramp; if (FB.r > 0.5) FB = checker · grid; else FB = FB · noise. Under textures=2 the conditional
// cannot be one pass (the framebuffer copy and three images), each branch can.
ir::Shader conditional_over_three_images() {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_if({0, pass::Comparison::greater, 0.5, -1}, line(2));
  b.assign_framebuffer(b.multiply(b.texture("checker"), b.texture("grid")), line(3));
  b.begin_else();
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("noise")), line(5));
  b.end_if();
  return b.finish();
}

// Every pixel of two images the same, channel by channel.
void expect_same_pixels(const std::vector<std::array<double, 4>>& a, const std::vector<std::array<double, 4>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p)
    for (std::size_t c = 0; c < 4; ++c) ASSERT_EQ(a[p][c], b[p][c]) << "pixel " << p << " channel " << c;
}
void expect_same_pixels(const std::vector<gl::Rgba>& a, const std::vector<gl::Rgba>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_EQ(a[p].r, b[p].r) << "pixel " << p;
    ASSERT_EQ(a[p].g, b[p].g) << "pixel " << p;
    ASSERT_EQ(a[p].b, b[p].b) << "pixel " << p;
    ASSERT_EQ(a[p].a, b[p].a) << "pixel " << p;
  }
}

// The split program renders as the one-pass program: in exact simulation nothing rounds, and at fp32 on GL every
// value a split stores is the binary32 register value the one-pass program held, and the relation compares the
// same value (FB.r − v + ½ against ½ flips only for a value within rounding of v, and the ramp at the 16 pixel
// centres reads about (i + ½)/16, none near 0.25, 0.5 or 0.75), so the images are bit-identical.
void expect_renders_as_one_pass(const pass::PassProgram& one, const pass::PassProgram& split) {
  const scene::Scene scene = quad_scene();
  expect_same_pixels(simulate(scene, one, reference::SimulationMode::exact, Precision::fp32),
                     simulate(scene, split, reference::SimulationMode::exact, Precision::fp32));
  expect_same_pixels(run_on_gl(scene, one, Precision::fp32), run_on_gl(scene, split, Precision::fp32));
}

TEST(GlslLimits, AConditionalThatDoesNotFitIsSplitUnderAStencilBit) {
  const ir::Shader shader = conditional_over_three_images();
  const SelectionResult one = select_glsl(shader, {});
  const SelectionResult split = select_glsl(shader, {}, {0, 2, 0});
  // ramp's pass; clear bit 0; the relation's pass; the then branch where the bit is set, the else where clear.
  ASSERT_EQ(kinds(split.program), "SKRSS") << pass::format_pass_program(split.program) << split.explanation;
  EXPECT_EQ(split.program.stencil_bits_used, 0x81u);
  const auto& relation = std::get<pass::ShaderPass>(split.program.passes[2]);
  EXPECT_EQ(relation.state.alpha_test.comparison, pass::Comparison::greater);
  EXPECT_EQ(relation.state.stencil.on_pass, pass::StencilOperation::invert);
  EXPECT_EQ(std::get<pass::ShaderPass>(split.program.passes[3]).state.stencil.reference, 0x81u);
  EXPECT_EQ(std::get<pass::ShaderPass>(split.program.passes[4]).state.stencil.reference, 0x80u);
  EXPECT_EQ(std::get<pass::ShaderPass>(split.program.passes[4]).state.stencil.read_mask, 0x81u);
  for (const pass::Pass& p : split.program.passes) {
    if (const auto* shader_pass = std::get_if<pass::ShaderPass>(&p)) {
      EXPECT_EQ(exceeded_limit(measure_program(shader_pass->program, {}), {0, 2, 0}), "");
    }
  }
  EXPECT_NE(split.explanation.find("1 varying conditionals and loops split"), std::string::npos) << split.explanation;
  expect_renders_as_one_pass(one.program, split.program);
}

// isl+: FB = ramp; while (FB.r < 0.75) FB = FB + 0.125 (at most 16 times). Under instructions=2 the loop cannot be
// one pass (its relation, the add and the framebuffer read are 3), its body can (2), and so can its relation's pass
// (the framebuffer read and the channel move: 2).
ir::Shader counting_loop() {
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_while({0, pass::Comparison::less, 0.75, -1}, 16, line(2));
  b.assign_framebuffer(b.add(b.framebuffer(), b.constant({0.125, 0.125, 0.125, 0.125})), line(3));
  b.end_while();
  return b.finish();
}

TEST(GlslLimits, ALoopThatDoesNotFitRepeatsItsPassesWhileAPixelIsInIt) {
  const ir::Shader shader = counting_loop();
  const SelectionResult one = select_glsl(shader, {});
  const SelectionResult split = select_glsl(shader, {}, {2, 0, 0});
  ASSERT_EQ(kinds(split.program), "SKRSQ") << pass::format_pass_program(split.program) << split.explanation;
  const auto& query = std::get<pass::QueryPass>(split.program.passes[4]);
  EXPECT_EQ(query.jump_to, 1);  // back to the clear: the relation is evaluated again before each iteration
  EXPECT_EQ(query.max_iterations, 16);
  EXPECT_EQ(query.state.stencil.reference, 0x81u);
  // The ramp is linear between its texel centres, so column 0's pixels read s = 1/32 exactly; r climbs by 1/8
  // until it is ≥ 0.75: 6 steps, to 25/32.
  expect_renders_as_one_pass(one.program, split.program);
  const auto pixels = simulate(quad_scene(), split.program, reference::SimulationMode::exact, Precision::fp32);
  EXPECT_DOUBLE_EQ(pixels[0][0], 1.0 / 32 + 6 * 0.125);
}

// FB = ramp; v = FB; while (FB.r < 0.75) { FB = v + 0.125; v = FB; } as a fragment program (the IR would redraw v,
// a texture read, rather than keep it). Under instructions=2 the loop is split; v, saved before it and in each
// iteration's last pass, is read in the body's first, so it lives in one texture variable across the passes and
// the iterations.
TEST(GlslLimits, ARegisterCarriedAcrossASplitLoopLivesInATexture) {
  ProgramBuilder b;
  b.assign(b.texture("ramp"), 1);
  b.save(0, 2);
  pass::FragmentLoop loop{{{0, pass::Comparison::less, 0.75, -1}, {}}, {}, 16, line(3)};
  loop.body.emplace_back(
      pass::FragmentAssign{b.operation(FragmentOperation::add, b.reg(0), b.constant(0.125)), line(4)});
  loop.body.emplace_back(pass::FragmentSave{0, line(5)});
  b.program.body.emplace_back(std::move(loop));
  const pass::PassProgram split = partitioned(b.program, {2, 0, 0});
  // ramp and its save; clear, relation; the body's sum and its save; the query.
  ASSERT_EQ(kinds(split), "SCKRSCQ") << pass::format_pass_program(split);
  EXPECT_EQ(std::get<pass::CopyTexturePass>(split.passes[1]).texture_variable,
            std::get<pass::CopyTexturePass>(split.passes[5]).texture_variable);
  expect_renders_as_one_pass(one_pass(b.program), split);
}

TEST(GlslLimits, NestedSplitConditionalsTakeABitALevel) {
  // if (FB.r > 0.25) { if (FB.r < 0.75) FB = checker · grid; } under textures=2: both levels are split, the
  // inner one's passes under bits 0 and 1.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.begin_if({0, pass::Comparison::greater, 0.25, -1}, line(2));
  b.begin_if({0, pass::Comparison::less, 0.75, -1}, line(3));
  b.assign_framebuffer(b.multiply(b.texture("checker"), b.texture("grid")), line(4));
  b.end_if();
  b.end_if();
  const ir::Shader shader = b.finish();
  const SelectionResult split = select_glsl(shader, {}, {0, 2, 0});
  ASSERT_EQ(kinds(split.program), "SKRKRS") << pass::format_pass_program(split.program) << split.explanation;
  EXPECT_EQ(split.program.stencil_bits_used, 0x83u);
  EXPECT_EQ(std::get<pass::ShaderPass>(split.program.passes[5]).state.stencil.reference, 0x83u);
  expect_renders_as_one_pass(select_glsl(shader, {}).program, split.program);
}

TEST(GlslLimits, ARelationThatDoesNotFitAPassIsAnErrorNamingItsLine) {
  // instructions=1: the relation's pass needs the framebuffer read and the channel move.
  try {
    select_glsl(counting_loop(), {}, {1, 0, 0});
    ADD_FAILURE() << "no error";
  } catch (const SelectionError& error) {
    EXPECT_EQ(error.origin().line, 2);
    EXPECT_NE(std::string(error.what()).find("the relation of the varying loop of line 2"), std::string::npos)
        << error.what();
  }
}

TEST(GlslLimits, APassEndsBeforeASaveRatherThanSendTheRegisterThroughATexture) {
  // FB = ramp·½ + ¼ (3 instructions); v = FB (1); FB = checker (1); FB = FB·grid (2); FB = FB + v (1) under
  // instructions=6. The first four statements are 7: a pass must end before FB·grid. Ending it there leaves v,
  // saved in it and read after it, to cross in a texture (its save then ends the pass: ramp and v, a copy, the
  // rest: 3 passes). Ending it before `v = FB` moves the save into the second pass, which reads FB (the first
  // pass's result) from the framebuffer: v, checker, FB·grid and the sum are 1 + 1 + 1 + 2 + 1 = 6, and v never
  // leaves a register: 2 passes, no copy.
  ProgramBuilder b;
  b.assign(b.operation(FragmentOperation::add,
                       b.operation(FragmentOperation::multiply, b.texture("ramp"), b.constant(0.5)), b.constant(0.25)),
           1);
  b.save(0, 2);
  b.assign(b.texture("checker"), 3);
  b.assign(b.operation(FragmentOperation::multiply, b.framebuffer(), b.texture("grid")), 4);
  b.assign(b.operation(FragmentOperation::add, b.framebuffer(), b.reg(0)), 5);
  const PartitionedProgram parts = partition_program(b.program, {6, 0, 0}, {});
  pass::PassProgram split;
  split.passes = parts.passes;
  ASSERT_EQ(kinds(split), "SS") << parts.description;
  EXPECT_TRUE(parts.saved_registers.empty());
  EXPECT_EQ(optimal_pass_count(b.program, {6, 0, 0}, {}), 2);
  expect_renders_as_one_pass(one_pass(b.program), split);
}

TEST(GlslLimits, EveryReadOfOneTextureVariableInAPassIsOneInstruction) {
  // A restore reads the variable at the fragment's own pixel: two reads are one TEX, as two reads of the incoming
  // framebuffer are one. (A statement reading FB twice whose pieces move FB into a texture variable used to count
  // the second restore and end over the limit it was cut to fit: generated/0195_program_14ops_quad at
  // instructions=8, an internal error.)
  ProgramBuilder b;
  const int restored = b.source(pass::RestoreVariable{0});
  const int again = b.source(pass::RestoreVariable{0});
  b.assign(b.operation(FragmentOperation::add, restored, again), 1);
  EXPECT_EQ(measure_program(b.program, {}).instructions, 2);  // one TEX, one ADD
  ProgramBuilder c;
  c.assign(c.operation(FragmentOperation::add, c.source(pass::RestoreVariable{0}), c.source(pass::RestoreVariable{1})),
           1);
  EXPECT_EQ(measure_program(c.program, {}).instructions, 3);  // two variables: two TEX
}

}  // namespace
}  // namespace mpshade::select
