// The two pass-list oracles: the CPU simulator in exact mode against values derived by hand, and the GL
// executor against the simulator emulating each precision (they must agree to the format's resolution).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gbuffer.h"
#include "core/gl/pass_executor.h"
#include "core/pass/pass.h"
#include "refrender/pass_simulator.h"

namespace mpshade {
namespace {

using namespace pass;

constexpr int width = 16, height = 8;

scene::Scene quad_scene() {
  scene::Scene scene;
  scene.width = width;
  scene.height = height;
  scene.camera = scene::default_camera_for(scene::GeometryKind::quad);
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  return scene;
}

scene::Scene lit_sphere_scene() {
  scene::Scene scene;
  scene.width = 32;
  scene.height = 32;
  scene.camera = scene::default_camera_for(scene::GeometryKind::sphere);
  scene.objects.push_back({scene::GeometryKind::sphere, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}, {0.9, 0.8, 0.7}));
  scene.lights.push_back(scene::point_light_at({-2, 0, 3}, {0.3, 0.3, 0.6}));
  scene::Light ambient;
  ambient.kind = scene::LightKind::ambient;
  ambient.colour = {0.1, 0.1, 0.1};
  scene.lights.push_back(ambient);
  return scene;
}

PassState geometry_state() {
  PassState state;
  state.depth = {true, Comparison::equal, false};
  return state;
}

PassState additive(PassState state) {
  state.blend = {true, BlendEquation::add, BlendFactor::one, BlendFactor::one};
  return state;
}

PassState multiplicative(PassState state) {
  state.blend = {true, BlendEquation::add, BlendFactor::destination_colour, BlendFactor::zero};
  return state;
}

// FB = ramp; then the varying loop "while (FB.r < 1) FB += 0.125" with stencil bit 0 as the loop mask.
PassProgram ramp_loop_program() {
  PassProgram program;
  program.stencil_bits_used = 0x01;
  program.passes.emplace_back(GeomPass{TextureLookup{"ramp", scene::Matrix4::identity()},
                                       Coverage::object_geometry,
                                       geometry_state(),
                                       {"loop.islp", 1}});
  program.passes.emplace_back(ClearPass{0x01, {"loop.islp", 2}});  // loop start: pass 1
  ColourMatrix red_to_alpha;
  red_to_alpha.matrix[0][3] = 1;
  red_to_alpha.matrix[3][3] = 0;
  PassState relation;
  relation.mask = {false, false, false, false};
  relation.alpha_test = {true, Comparison::less, 1.0};
  relation.stencil = {true,
                      Comparison::always,
                      0x01,
                      0xff,
                      0x01,
                      StencilOperation::keep,
                      StencilOperation::keep,
                      StencilOperation::replace};
  program.passes.emplace_back(CopyPass{red_to_alpha, relation, {"loop.islp", 2}});
  PassState body = additive({});
  body.stencil = {
      true, Comparison::equal, 0x01, 0x01, 0, StencilOperation::keep, StencilOperation::keep, StencilOperation::keep};
  program.passes.emplace_back(
      GeomPass{ConstantColour{{0.125, 0, 0, 0}, -1}, Coverage::bounding_box_under_stencil, body, {"loop.islp", 3}});
  PassState counting;
  counting.stencil = body.stencil;
  program.passes.emplace_back(QueryPass{counting, 1, 100, {"loop.islp", 2}});
  return program;
}

// diffuse · base + specular(20), then the ambient term and direct light 1's diffuse in another colour added,
// then texture modulation.
PassProgram lighting_program() {
  PassProgram program;
  program.texture_variable_count = 1;
  program.passes.emplace_back(
      GeomPass{Lighting{LightingTerm::diffuse, 0, {}}, Coverage::object_geometry, geometry_state(), {}});
  program.passes.emplace_back(GeomPass{
      ConstantColour{{0.8, 0.5, 0.3, 1}, -1}, Coverage::object_geometry, multiplicative(geometry_state()), {}});
  program.passes.emplace_back(CopyTexturePass{0, {}});
  program.passes.emplace_back(
      GeomPass{Lighting{LightingTerm::specular, 20, {}}, Coverage::object_geometry, geometry_state(), {}});
  program.passes.emplace_back(GeomPass{RestoreVariable{0}, Coverage::object_geometry, additive(geometry_state()), {}});
  program.passes.emplace_back(
      GeomPass{Lighting{LightingTerm::ambient, 0, {}}, Coverage::object_geometry, additive(geometry_state()), {}});
  // Direct light 1 alone in a light shader's colour: the executor and the simulator must pick the same light.
  program.passes.emplace_back(
      GeomPass{Lighting{LightingTerm::diffuse, 0, {std::vector<int>{1}, Colour{0.5, 0.4, 0.3, 1}}},
               Coverage::object_geometry,
               additive(geometry_state()),
               {}});
  program.passes.emplace_back(GeomPass{TextureLookup{"noise", scene::Matrix4::scale(2, 2, 1), {1.5, 1, 0.5, 1}},
                                       Coverage::object_geometry,
                                       multiplicative(geometry_state()),
                                       {}});
  program.passes.emplace_back(
      GeomPass{EnvironmentLookup{"sky"}, Coverage::object_geometry, additive(geometry_state()), {}});
  return program;
}

// Values beyond [0, 1] and a lookup table: FB = 3·checker − 1, then a colour matrix, then sqrt by table.
PassProgram range_program() {
  PassProgram program;
  LookupTable sqrt_table{"sqrt", 256, {}};
  for (size_t c = 0; c < 4; ++c)
    for (int i = 0; i < 256; ++i) sqrt_table.entries[c].push_back(std::sqrt(i / 255.0));
  program.lookup_tables.push_back(sqrt_table);
  program.passes.emplace_back(GeomPass{
      TextureLookup{"checker", scene::Matrix4::scale(0.5, 0.5, 1)}, Coverage::object_geometry, geometry_state(), {}});
  program.passes.emplace_back(CopyPass{ScaleBias{{3, 3, 3, 1}, {-1, -1, -1, 0}}, {}, {}});
  scene::Matrix4 mix = scene::Matrix4::identity();
  mix[0][1] = 0.5;  // green += 0.5·red
  program.passes.emplace_back(CopyPass{ColourMatrix{mix, {0.25, 0, 0, 0}}, {}, {}});
  program.passes.emplace_back(CopyTexturePass{0, {}});
  program.passes.emplace_back(
      GeomPass{TextureLookup{"ramp", scene::Matrix4::identity()}, Coverage::object_geometry, geometry_state(), {}});
  program.passes.emplace_back(CopyPass{ChannelLookup{0}, {}, {}});
  program.passes.emplace_back(GeomPass{RestoreVariable{0}, Coverage::object_geometry, additive(geometry_state()), {}});
  program.texture_variable_count = 1;
  return program;
}

// The range program with isl's fragment clamping: every pass's output is clamped before blending.
PassProgram clamped_range_program() {
  PassProgram program = range_program();
  program.clamp_fragment_colours = true;
  return program;
}

gl::GBuffer object_gbuffer(const scene::Scene& scene, int object) {
  gl::AttributeSet all;
  all.position = all.normal = all.texcoord = all.depth = true;
  return gl::rasterize_gbuffer(scene, all, object);
}

reference::SimulatedImage simulate(const scene::Scene& scene, const PassProgram& program,
                                   reference::SimulationOptions options) {
  return reference::simulate_passes(scene, {object_gbuffer(scene, 0)}, {ObjectProgram{0, &program, {}}},
                                    scene::builtin_texture, options);
}

TEST(PassSimulatorExact, VaryingLoopEndsAtEachPixelWhereTheRampSays) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  PassProgram program = ramp_loop_program();
  reference::SimulatedImage image = simulate(scene, program, {});
  for (int x = 0; x < width; ++x) {
    // The loop adds 0.125 until red reaches 1: R = s + 0.125·⌈(1 − s)/0.125⌉ (never a tie for W = 16).
    double s = (x + 0.5) / width;
    double expected = s + 0.125 * std::ceil((1 - s) / 0.125);
    EXPECT_NEAR(image.pixels[static_cast<size_t>(3 * width + x)][0], expected, 1e-6) << "column " << x;
  }
}

TEST(PassSimulatorExact, RelationSplitsTheRampAtTheThresholdColumn) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  PassProgram program = ramp_loop_program();
  program.passes.resize(3);  // ramp, clear, relation R < 1 … replace the threshold by 0.4
  std::get<CopyPass>(program.passes[2]).state.alpha_test.reference = 0.4;
  // then paint the marked pixels white
  PassState marked;
  marked.stencil = {
      true, Comparison::equal, 0x01, 0x01, 0, StencilOperation::keep, StencilOperation::keep, StencilOperation::keep};
  program.passes.emplace_back(
      GeomPass{ConstantColour{{1, 1, 1, 1}, -1}, Coverage::bounding_box_under_stencil, marked, {}});
  reference::SimulatedImage image = simulate(scene, program, {});
  for (int x = 0; x < width; ++x) {
    bool below = (x + 0.5) / width < 0.4;  // columns 0…5 (s = 0.03 … 0.34); column 6 has s = 0.41
    EXPECT_EQ(image.pixels[static_cast<size_t>(x)][0] == 1.0, below) << "column " << x;
  }
}

TEST(PassSimulatorExact, FragmentClampingKeepsIslValuesInRangeExceptAfterAdditiveBlends) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  reference::SimulatedImage unclamped = simulate(scene, range_program(), {});
  reference::SimulatedImage clamped = simulate(scene, clamped_range_program(), {});
  // Pixel 0 sees checker texel 0 (black): 3·0 − 1 = −1 unclamped; clamped, the scale/bias output is 0.
  // The colour matrix then gives green = −1 + 0.5·(−1 + 0.25)… unclamped, and 0 + 0.5·0.25… clamped.
  // Finally ramp → sqrt table → + saved: red = sqrt(s) + (−1 + 0.25) unclamped; clamped the saved red
  // is 0.25 and the additive blend's result is not clamped (GL clamps sources, not blend results).
  double s = 0.5 / width;
  EXPECT_NEAR(unclamped.pixels[0][0], std::sqrt(s) - 0.75, 0.01);
  EXPECT_NEAR(clamped.pixels[0][0], std::sqrt(s) + 0.25, 0.01);
}

TEST(PassSimulatorExact, LightingProgramMatchesTheFormulasAtTheSphereCentre) {
  testing::gl_context();
  scene::Scene scene = lit_sphere_scene();
  PassProgram program;
  program.passes.emplace_back(
      GeomPass{Lighting{LightingTerm::diffuse, 0, {}}, Coverage::object_geometry, geometry_state(), {}});
  gl::GBuffer g = object_gbuffer(scene, 0);
  reference::SimulatedImage image =
      reference::simulate_passes(scene, {g}, {ObjectProgram{0, &program, {}}}, scene::builtin_texture, {});
  size_t p = g.pixel(16, 16);
  scene::Vec3 n = scene::normalize({g.normal[p][0], g.normal[p][1], g.normal[p][2]});
  scene::Vec3 position{g.position[p][0], g.position[p][1], g.position[p][2]};
  // By hand: distant light toward (1,1,2)/√6 with colour 0.9; point light at (−2,0,3) with colour 0.3.
  scene::Vec3 l1 = scene::normalize({1, 1, 2});
  scene::Vec3 l2 = scene::normalize(scene::Vec3{-2, 0, 3} - position);
  double expected = 0.9 * std::max(0.0, scene::dot(n, l1)) + 0.3 * std::max(0.0, scene::dot(n, l2));
  EXPECT_NEAR(image.pixels[p][0], expected, 1e-12);
  EXPECT_EQ(image.pixels[0][0], 0.0);  // background corner
}

TEST(PassExecutor, CountsPixelsAndPassesIncludingLoopIterations) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  PassProgram program = ramp_loop_program();
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::FrameResult frame = executor.run({ObjectProgram{0, &program, {}}}, {});
  // Column 0 (s = 1/32) needs 8 additions of 0.125 to reach 1; a ninth iteration finds no pixel left.
  // So: the ramp pass, then 9 iterations of clear, relation, body and query: 1 + 9·4 = 37 passes.
  ASSERT_EQ(frame.statistics.passes.size(), 37u);
  EXPECT_EQ(frame.statistics.passes[0].kind, "geom");
  EXPECT_EQ(frame.statistics.passes[0].pixels_touched, width * height);  // the quad covers the image
  EXPECT_EQ(frame.statistics.passes[0].origin.line, 1);
  // In the first iteration the body adds to every pixel (all s < 1); in the last, to none.
  EXPECT_EQ(frame.statistics.passes[3].pixels_touched, width * height);
  EXPECT_EQ(frame.statistics.passes[35].pixels_touched, 0);
  EXPECT_EQ(frame.statistics.passes[36].kind, "query");
}

TEST(PassExecutor, RunawayLoopIsStoppedWithAClearError) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  PassProgram program = ramp_loop_program();
  std::get<QueryPass>(program.passes[4]).max_iterations = 3;  // column 0 needs 8
  gl::PassExecutor executor(scene, scene::builtin_texture);
  try {
    executor.run({ObjectProgram{0, &program, {}}}, {});
    FAIL() << "the loop bound was not enforced";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("varying loop still running after 3 iterations"), std::string::npos)
        << error.what();
  }
}

TEST(PassExecutor, TextureMemoryOverTheLimitNamesTheSaveAndTheLimit) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  scene.width = scene.height = 512;  // one fp32 texture variable: 512·512·16 bytes = 4 MB
  PassProgram program = range_program();
  program.passes.emplace_back(CopyTexturePass{1, {"big.islp", 12}});
  program.texture_variable_count = 2;
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.max_texture_bytes = 9ll << 20;  // scratch + one variable fit (8 MB), the second does not
  try {
    executor.run({ObjectProgram{0, &program, {}}}, options);
    FAIL() << "the texture budget was not enforced";
  } catch (const std::runtime_error& error) {
    std::string message = error.what();
    EXPECT_EQ(message.rfind("big.islp:12: ", 0), 0u) << message;
    EXPECT_NE(message.find("limit of 9 MB (--max-texture-mb)"), std::string::npos) << message;
  }
  options.max_texture_bytes = 13ll << 20;
  EXPECT_NO_THROW(executor.run({ObjectProgram{0, &program, {}}}, options));
}

TEST(PassExecutor, UnknownTextureNamesThePass) {
  testing::gl_context();
  scene::Scene scene = quad_scene();
  PassProgram program;
  program.passes.emplace_back(GeomPass{
      TextureLookup{"no-such-texture", scene::Matrix4::identity()}, Coverage::object_geometry, geometry_state(), {}});
  gl::PassExecutor executor(scene, scene::builtin_texture);
  EXPECT_THROW(executor.run({ObjectProgram{0, &program, {}}}, {}), std::runtime_error);
}

// GL and the emulating simulator, pass list by pass list, at every precision.
struct OracleCase {
  std::string name;
  scene::Scene (*make_scene)();
  PassProgram (*make_program)();
};

void PrintTo(const OracleCase& c, std::ostream* out) { *out << c.name; }

class ExecutorAgreesWithEmulation : public ::testing::TestWithParam<std::tuple<OracleCase, Precision>> {};

TEST_P(ExecutorAgreesWithEmulation, AtEveryPixel) {
  testing::gl_context();
  const auto& [c, precision] = GetParam();
  scene::Scene scene = c.make_scene();
  PassProgram program = c.make_program();
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.precision = precision;
  options.check_gl_after_every_pass = true;
  gl::FrameResult frame = executor.run({ObjectProgram{0, &program, {}}}, options);
  reference::SimulationOptions simulation;
  simulation.mode = reference::SimulationMode::emulate;
  simulation.precision = precision;
  reference::SimulatedImage emulated = simulate(scene, program, simulation);

  // DESIGN.md: GL and the emulation agree to about one unit of the format per pass. The unit is one
  // level for rgba8 (llvmpipe's fixed-point blend may round a product the other way) and four units in
  // the last place for binary16 and binary32 (GLSL's normalize, pow and division are not correctly
  // rounded, and pow(x, 20) multiplies a relative error by 20). Measured worst, all within one pass's
  // unit or a few: lighting at rgba8 2 levels over 8 passes, at fp32 20 ulp (1.2e-6 on 0.82).
  const double passes = static_cast<double>(program.passes.size());
  double worst = 0, worst_allowed = 0;
  int failures = 0;
  for (size_t p = 0; p < frame.pixels.size(); ++p) {
    const float got[4] = {frame.pixels[p].r, frame.pixels[p].g, frame.pixels[p].b, frame.pixels[p].a};
    for (size_t k = 0; k < 4; ++k) {
      double expected = emulated.pixels[p][k];
      double magnitude = std::abs(expected);
      double unit = precision == Precision::rgba8  ? 1.0 / 255
                    : precision == Precision::fp16 ? 4 * std::ldexp(std::max(magnitude, 6.1e-5), -10)
                                                   : 4 * std::ldexp(std::max(magnitude, 1e-30), -23);
      double allowed = passes * unit + 1e-7;
      double difference = std::abs(got[k] - expected);
      if (difference > worst) {
        worst = difference;
        worst_allowed = allowed;
      }
      if (!(difference <= allowed) && ++failures <= 8)
        ADD_FAILURE() << "pixel " << p << " channel " << k << ": GL " << got[k] << ", emulation " << expected;
    }
  }
  RecordProperty("worst_abs_difference", std::to_string(worst));
  EXPECT_EQ(failures, 0) << "worst difference " << worst << " (allowed there " << worst_allowed << ")";
  EXPECT_EQ(frame.statistics.passes.size() >= program.passes.size(), true);
}

const OracleCase oracle_cases[] = {
    {"ramp_loop", quad_scene, ramp_loop_program},
    {"lighting", lit_sphere_scene, lighting_program},
    {"range", quad_scene, range_program},
    {"clamped_range", quad_scene, clamped_range_program},
};

INSTANTIATE_TEST_SUITE_P(Programs, ExecutorAgreesWithEmulation,
                         ::testing::Combine(::testing::ValuesIn(oracle_cases),
                                            ::testing::Values(Precision::rgba8, Precision::fp16, Precision::fp32)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name + "_" +
                                  std::string(precision_name(std::get<1>(info.param)));
                         });

}  // namespace
}  // namespace mpshade
