// Target combiners: runs of gl12's blends fold into one pass of texture-environment stages, never more passes
// than gl12, and the stages compute on GL (fixed-function ARB_texture_env_combine) and in the pass simulator what
// the texture-environment equations say.
#include "core/select/combiners.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/ramp_scene.h"
#include "core/gl/gbuffer.h"
#include "core/gl/pass_executor.h"
#include "core/ir/shader_builder.h"
#include "core/pass/pass_text.h"
#include "core/select/gl12.h"
#include "refrender/pass_simulator.h"

namespace mpshade::select {
namespace {

using pass::CombineArgument;
using pass::CombineFunction;
using pass::CombineOperand;
using pass::CombineSource;

pass::SourceOrigin line(int n) { return {"test.isl", n}; }

// The builtin ramp holds s in every channel: its texels lie in [0, 1], which the folding must know.
SelectionOptions options_at(Precision precision) {
  SelectionOptions options{precision, CostModel::passes};
  ir::ChannelIntervals unit;
  unit.fill({0, 1});
  options.texture_ranges["ramp"] = unit;
  return options;
}

SelectionResult compile(const ir::Shader& shader, Precision precision = Precision::fp32) {
  return combiners_target().select(shader, options_at(precision));
}
std::size_t gl12_passes(const ir::Shader& shader, Precision precision = Precision::fp32) {
  return gl12_target().select(shader, options_at(precision)).program.passes.size();
}

// The ramp texture is s itself in every channel.
using testing_scenes::ramp_scene;

// Row 0 of the frame on GL, and of the pass simulator emulating the GL at `precision`.
struct Frames {
  std::vector<gl::Rgba> gl;
  std::vector<std::array<double, 4>> simulated;
};
Frames run_both(const pass::PassProgram& program, Precision precision = Precision::fp32,
                pass::Colour background = {0, 0, 0, 0}) {
  testing::gl_context();
  const scene::Scene scene = ramp_scene();
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.precision = precision;
  options.background = background;
  Frames frames;
  frames.gl = executor.run({pass::ObjectProgram{0, &program, {}}}, options).pixels;
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  reference::SimulationOptions simulation;
  simulation.mode = reference::SimulationMode::emulate;
  simulation.precision = precision;
  simulation.background = background;
  frames.simulated =
      reference::simulate_passes(scene, {gl::rasterize_gbuffer(scene, all, 0)}, {pass::ObjectProgram{0, &program, {}}},
                                 scene::builtin_texture, simulation)
          .pixels;
  return frames;
}

using testing_scenes::ramp;

std::size_t combiner_passes(const pass::PassProgram& program) {
  return static_cast<std::size_t>(std::count_if(program.passes.begin(), program.passes.end(), [](const pass::Pass& p) {
    return std::holds_alternative<pass::CombinerPass>(p);
  }));
}

TEST(Combiners, ATextureTimesATextureIsOnePassOfTwoStages) {
  // isl: FB = ramp; FB *= ramp is s² (no clamp can act on values in [0, 1]). gl12 draws the ramp, then blends the
  // ramp dst·src: 2 passes; combiners modulates in a second stage.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("ramp")), line(2));
  ir::Shader shader = b.finish();
  SelectionResult r = compile(shader);
  ASSERT_EQ(gl12_passes(shader), 2u);
  ASSERT_EQ(r.program.passes.size(), 1u) << pass::format_pass_program(r.program);
  const auto& stages = std::get<pass::CombinerPass>(r.program.passes[0]);
  ASSERT_EQ(stages.stages.size(), 2u);
  EXPECT_EQ(stages.stages[0].function, CombineFunction::replace);
  EXPECT_EQ(stages.stages[1].function, CombineFunction::modulate);
  EXPECT_FALSE(stages.state.blend.enabled);
  Frames frames = run_both(r.program);
  for (int x = 0; x < 16; ++x) {
    EXPECT_NEAR(frames.gl[static_cast<size_t>(x)].r, ramp(x) * ramp(x), 1e-6) << "column " << x;
    EXPECT_NEAR(frames.simulated[static_cast<size_t>(x)][0], ramp(x) * ramp(x), 1e-6) << "column " << x;
  }
}

TEST(Combiners, EveryStageClampsAsIslDoes) {
  // isl: FB = ramp; FB += .75; FB *= .5 is clamp(s + .75)·.5: .5 for s ≥ .25, else (s + .75)/2. gl12 at fp32 takes
  // 4 passes (ramp, add, the clamp copy, modulate); the stages clamp the add themselves: 1 pass. Without the clamp
  // after the add the right half would reach (s + .75)/2 > .5.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.constant({0.75, 0.75, 0.75, 0.75})), line(2));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.constant({0.5, 0.5, 0.5, 0.5})), line(3));
  ir::Shader shader = b.finish();
  SelectionResult r = compile(shader);
  EXPECT_EQ(gl12_passes(shader), 4u);
  ASSERT_EQ(r.program.passes.size(), 1u) << pass::format_pass_program(r.program);
  Frames frames = run_both(r.program);
  for (int x = 0; x < 16; ++x) {
    const double expected = std::min(ramp(x) + 0.75, 1.0) * 0.5;
    EXPECT_NEAR(frames.gl[static_cast<size_t>(x)].r, expected, 1e-6) << "column " << x;
    EXPECT_NEAR(frames.simulated[static_cast<size_t>(x)][0], expected, 1e-6) << "column " << x;
  }
}

TEST(Combiners, ABlendRunCollectsItsSourcesAndBlendsOnce) {
  // isl: FB (the background, .5) *= ramp; FB *= ramp is .5·s²: one blend dst·src of the stages' ramp·ramp.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("ramp")), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("ramp")), line(2));
  ir::Shader shader = b.finish();
  SelectionResult r = compile(shader);
  EXPECT_EQ(gl12_passes(shader), 2u);
  ASSERT_EQ(r.program.passes.size(), 1u) << pass::format_pass_program(r.program);
  EXPECT_TRUE(std::get<pass::CombinerPass>(r.program.passes[0]).state.blend.enabled);
  Frames frames = run_both(r.program, Precision::fp32, {0.5, 0.5, 0.5, 1});
  for (int x = 0; x < 16; ++x) {
    EXPECT_NEAR(frames.gl[static_cast<size_t>(x)].r, 0.5 * ramp(x) * ramp(x), 1e-6) << "column " << x;
    EXPECT_NEAR(frames.simulated[static_cast<size_t>(x)][0], 0.5 * ramp(x) * ramp(x), 1e-6) << "column " << x;
  }
}

TEST(Combiners, AnAdditiveBlendRunKeepsOneClamp) {
  // isl at fp32: FB (.5) += ramp; FB += ramp is clamp(clamp(.5 + s) + s) = clamp(.5 + 2s): gl12 adds, clamps, adds,
  // clamps (4 passes); combiners adds the stages' clamp(s + s) once and keeps the last clamp (2 passes).
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.add(b.framebuffer(), b.texture("ramp")), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.texture("ramp")), line(2));
  ir::Shader shader = b.finish();
  SelectionResult r = compile(shader);
  EXPECT_EQ(gl12_passes(shader), 4u);
  ASSERT_EQ(r.program.passes.size(), 2u) << pass::format_pass_program(r.program);
  EXPECT_TRUE(std::holds_alternative<pass::CopyPass>(r.program.passes[1]));
  Frames frames = run_both(r.program, Precision::fp32, {0.5, 0.5, 0.5, 1});
  for (int x = 0; x < 16; ++x) {
    const double expected = std::min(0.5 + 2 * ramp(x), 1.0);
    EXPECT_NEAR(frames.gl[static_cast<size_t>(x)].r, expected, 1e-6) << "column " << x;
    EXPECT_NEAR(frames.simulated[static_cast<size_t>(x)][0], expected, 1e-6) << "column " << x;
  }
}

TEST(Combiners, NothingFoldsWhereIslPlusValuesLeaveTheUnitRange) {
  // isl+ at fp16: FB = ramp; FB += ramp is 2s, up to 1.97, which a stage would clamp: gl12's passes stay. At rgba8
  // every store clamps anyway, and the run folds.
  ir::ShaderBuilder b(false);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  b.assign_framebuffer(b.add(b.framebuffer(), b.texture("ramp")), line(2));
  ir::Shader shader = b.finish();
  EXPECT_EQ(compile(shader, Precision::fp16).program.passes.size(), gl12_passes(shader, Precision::fp16));
  EXPECT_EQ(combiner_passes(compile(shader, Precision::fp16).program), 0u);
  EXPECT_EQ(compile(shader, Precision::rgba8).program.passes.size(), 1u);
}

TEST(Combiners, ATextureOfUnknownRangeIsNotFolded) {
  // "checker" has no range in these options: llvmpipe would not clamp a texel above 1 in a replace or modulate
  // stage, so the folding cannot know the stages compute gl12's clamped values.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("checker"), line(1));
  b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("ramp")), line(2));
  ir::Shader shader = b.finish();
  EXPECT_EQ(combiner_passes(compile(shader).program), 0u);
  EXPECT_EQ(compile(shader).program.passes.size(), 2u);
}

// A hand-made gl12 program: a replace of the ramp, then a modulate of the ramp, twice, and a query that jumps to
// pass `jump_to`.
pass::PassProgram two_runs_and_a_loop(int jump_to) {
  pass::PassProgram program;
  program.clamp_fragment_colours = true;
  pass::PassState replace;
  replace.depth = {true, pass::Comparison::equal, false};
  pass::PassState modulate = replace;
  modulate.blend = {true, pass::BlendEquation::add, pass::BlendFactor::destination_colour, pass::BlendFactor::zero};
  pass::TextureLookup ramp_lookup{"ramp", scene::Matrix4::identity(), {1, 1, 1, 1}};
  for (int k = 0; k < 2; ++k) {
    program.passes.emplace_back(pass::GeomPass{ramp_lookup, pass::Coverage::object_geometry, replace, line(1)});
    program.passes.emplace_back(pass::GeomPass{ramp_lookup, pass::Coverage::object_geometry, modulate, line(2)});
  }
  pass::QueryPass query;
  query.jump_to = jump_to;
  query.max_iterations = 1;
  program.passes.emplace_back(query);
  return program;
}

TEST(Combiners, LoopJumpsAreRenumberedAndNeverLandInsideAFoldedRun) {
  std::string explanation;
  // The loop starts at pass 2, a run's first pass: both runs fold, the query now jumps to pass 1.
  pass::PassProgram folded = fold_into_stages(two_runs_and_a_loop(2), options_at(Precision::fp32), 8, explanation);
  ASSERT_EQ(folded.passes.size(), 3u) << pass::format_pass_program(folded);
  EXPECT_EQ(std::get<pass::QueryPass>(folded.passes[2]).jump_to, 1);
  // The loop starts at pass 3, inside the second run: that run cannot fold, the query jumps to the modulate.
  folded = fold_into_stages(two_runs_and_a_loop(3), options_at(Precision::fp32), 8, explanation);
  ASSERT_EQ(folded.passes.size(), 4u) << pass::format_pass_program(folded);
  EXPECT_EQ(std::get<pass::QueryPass>(folded.passes[3]).jump_to, 2);
  EXPECT_TRUE(std::holds_alternative<pass::GeomPass>(folded.passes[2]));
}

TEST(Combiners, AChainNeverExceedsTheStageLimit) {
  // Nine modulates of the ramp after a replace: 10 passes on gl12; 8 stages fold, then 2 more stages: 2 passes.
  ir::ShaderBuilder b(true);
  b.assign_framebuffer(b.texture("ramp"), line(1));
  for (int k = 0; k < 9; ++k) b.assign_framebuffer(b.multiply(b.framebuffer(), b.texture("ramp")), line(2 + k));
  ir::Shader shader = b.finish();
  SelectionResult r = compile(shader);
  ASSERT_EQ(r.program.passes.size(), 2u) << pass::format_pass_program(r.program);
  EXPECT_EQ(std::get<pass::CombinerPass>(r.program.passes[0]).stages.size(), 8u);
  // The second pass is a blend run of the two modulates left.
  EXPECT_EQ(std::get<pass::CombinerPass>(r.program.passes[1]).stages.size(), 2u);
}

// One stage on the ramp (the texture, t = s) with constant colour c = (.25, .5, .75, .6) and primary colour
// p = (.8, .4, .2, 1), computed on GL and in the simulator: every function, operand and scale of the stages.
struct StageCase {
  const char* name;
  CombineFunction function;
  std::array<CombineArgument, 3> arguments;
  int rgb_scale, alpha_scale;
  // The texture-environment equation (OpenGL 4.5 compatibility profile, table 16.2), written out for channel
  // `c` of t = (s, s, s, 1): red, and alpha (channel 3).
  double (*expected)(double s, int channel);
};

constexpr pass::Colour stage_constant{0.25, 0.5, 0.75, 0.6};
constexpr pass::Colour primary{0.8, 0.4, 0.2, 1};
double texel(double s, int channel) { return channel == 3 ? 1 : s; }
double unit(double value) { return std::clamp(value, 0.0, 1.0); }

const CombineArgument texture_argument{CombineSource::texture, CombineOperand::colour};
const CombineArgument constant_argument{CombineSource::constant, CombineOperand::colour};
const CombineArgument primary_argument{CombineSource::primary_colour, CombineOperand::colour};

const StageCase stage_cases[] = {
    {"add_signed t + c − ½",
     CombineFunction::add_signed,
     {texture_argument, constant_argument, {}},
     1,
     1,
     [](double s, int c) { return unit(texel(s, c) + stage_constant[static_cast<size_t>(c)] - 0.5); }},
    {"interpolate t·c.a + p·(1 − c.a)",
     CombineFunction::interpolate,
     {texture_argument, primary_argument, CombineArgument{CombineSource::constant, CombineOperand::alpha}},
     1,
     1,
     [](double s, int c) { return unit(texel(s, c) * 0.6 + primary[static_cast<size_t>(c)] * 0.4); }},
    {"subtract p − t",
     CombineFunction::subtract,
     {primary_argument, texture_argument, {}},
     1,
     1,
     [](double s, int c) { return unit(primary[static_cast<size_t>(c)] - texel(s, c)); }},
    {"modulate (1 − t)·c ×4, alpha ×2",
     CombineFunction::modulate,
     {CombineArgument{CombineSource::texture, CombineOperand::one_minus_colour}, constant_argument, {}},
     4,
     2,
     [](double s, int c) {
       return unit((1 - texel(s, c)) * stage_constant[static_cast<size_t>(c)] * (c == 3 ? 2 : 4));
     }},
    {"replace 1 − t.a broadcast",
     CombineFunction::replace,
     {CombineArgument{CombineSource::texture, CombineOperand::one_minus_alpha}, {}, {}},
     1,
     1,
     [](double, int) { return 0.0; }},
    // dot3: 4·Σ_rgb (t − ½)(c − ½) = 4·(s − ½)·(−¼ + 0 + ¼) = 0 would test nothing: use the primary colour,
    // 4·(s − ½)·(.3 − .1 − .3) = −.4·(s − ½), so .2 − .4s: positive left of s = ½, clamped to 0 right of it.
    {"dot3_rgb t·p",
     CombineFunction::dot3_rgb,
     {texture_argument, primary_argument, {}},
     1,
     1,
     [](double s, int c) { return c == 3 ? 1.0 : unit(0.2 - 0.4 * s); }},
    {"dot3_rgba t·p ×2",
     CombineFunction::dot3_rgba,
     {texture_argument, primary_argument, {}},
     2,
     2,
     [](double s, int) { return unit(2 * (0.2 - 0.4 * s)); }},
};

TEST(Combiners, EveryStageFunctionComputesItsEquationOnGlAndInTheSimulator) {
  for (const StageCase& test : stage_cases) {
    pass::PassProgram program;
    pass::CombinerPass one;
    one.primary_colour.value = primary;
    pass::CombinerStage stage;
    stage.function = test.function;
    stage.arguments = test.arguments;
    stage.rgb_scale = test.rgb_scale;
    stage.alpha_scale = test.alpha_scale;
    stage.constant.value = stage_constant;
    stage.texture = pass::TextureLookup{"ramp", scene::Matrix4::identity(), {1, 1, 1, 1}};
    one.stages.push_back(stage);
    one.state.depth = {true, pass::Comparison::equal, false};
    program.passes.emplace_back(one);
    Frames frames = run_both(program);
    for (int x = 0; x < 16; ++x) {
      const gl::Rgba& p = frames.gl[static_cast<size_t>(x)];
      const auto& q = frames.simulated[static_cast<size_t>(x)];
      EXPECT_NEAR(p.r, test.expected(ramp(x), 0), 1e-6) << test.name << ", column " << x;
      EXPECT_NEAR(p.a, test.expected(ramp(x), 3), 1e-6) << test.name << ", column " << x;
      EXPECT_NEAR(q[0], test.expected(ramp(x), 0), 1e-6) << test.name << ", column " << x << " (simulator)";
      EXPECT_NEAR(q[3], test.expected(ramp(x), 3), 1e-6) << test.name << ", column " << x << " (simulator)";
    }
  }
}

TEST(Combiners, TheTargetIsListedAndPromisesNoMorePassesThanGl12) {
  EXPECT_EQ(find_target("combiners"), &combiners_target());
  EXPECT_TRUE(combiners_target().capabilities().never_more_passes_than_gl12);
  EXPECT_FALSE(gl12_target().capabilities().never_more_passes_than_gl12);
}

}  // namespace
}  // namespace mpshade::select
