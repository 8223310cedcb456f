// Per-light lighting (diffuse(n), specular(n, e), ambient(n), setupLight with runDiffuse/runSpecular) and
// light shaders in the gl12 compiler: pass structure derived by hand, the errors a user gets, golden pass
// lists of light-shader scenes (golden/light_shader_*.passes, explained in golden/README.md), and images on GL
// against the fp64 reference interpreter, the independent oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "conformance/support/gl_test_environment.h"
#include "conformance/unit/select/compile_source.h"
#include "core/pass/pass_text.h"
#include "core/render/multipass_render.h"
#include "core/scene/texture.h"
#include "core/testfile/test_file.h"
#include "refrender/reference_render.h"

namespace mpshade::select {
namespace {

using testing::Compiled;
using testing::program_of;

// Two direct lights and two ambient lights, as the lowering sees the scene.
ir::LoweringInputs two_of_each() {
  ir::LoweringInputs inputs;
  inputs.uniforms.numdirectlights = 2;
  inputs.uniforms.numambientlights = 2;
  return inputs;
}

Compiled compile(const std::string& source, const ir::LoweringInputs& inputs = two_of_each(),
                 Precision precision = Precision::fp32) {
  return testing::compile_source(source, {precision, CostModel::passes}, inputs);
}

const pass::Lighting& lighting_of(const pass::Pass& p) {
  static const pass::Lighting none;
  const auto* geom = std::get_if<pass::GeomPass>(&p);
  EXPECT_NE(geom, nullptr) << pass::format_pass(p);
  const pass::Lighting* lighting = geom ? std::get_if<pass::Lighting>(&geom->source) : nullptr;
  EXPECT_NE(lighting, nullptr) << pass::format_pass(p);
  return lighting ? *lighting : none;
}

// ---- per-light terms ----------------------------------------------------------------------------------

TEST(PerLight, DiffuseOfOneLightIsOneLightingPassForThatLight) {
  Compiled c = compile("surface s() { FB = diffuse(1); }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 1u) << pass::format_pass_program(p);
  const pass::Lighting& l = lighting_of(p.passes[0]);
  EXPECT_EQ(l.term, pass::LightingTerm::diffuse);
  EXPECT_EQ(l.selection.lights, (std::vector<int>{1}));
  EXPECT_FALSE(l.selection.colour.has_value());
}

TEST(PerLight, SpecularAndAmbientOfOneLightNameTheirLight) {
  // floor(1.7) = 1: light numbers are floored as everywhere in ISL (refrender/README.md, "Lighting").
  Compiled c = compile("surface s() { FB = specular(0, 12); FB += ambient(1.7); }", two_of_each(), Precision::rgba8);
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);  // the clamp after += is free at rgba8
  EXPECT_EQ(lighting_of(p.passes[0]).selection.lights, (std::vector<int>{0}));
  EXPECT_EQ(lighting_of(p.passes[0]).specular_exponent, 12);
  EXPECT_EQ(lighting_of(p.passes[1]).term, pass::LightingTerm::ambient);
  EXPECT_EQ(lighting_of(p.passes[1]).selection.lights, (std::vector<int>{1}));
}

TEST(PerLight, NumberWithNoLightIsBlack) {
  // The spec: a light number out of range gives black. With the scene known that is a constant pass.
  for (const char* call : {"diffuse(2)", "specular(5, 8)", "ambient(2)", "diffuse(-1)"}) {
    Compiled c = compile(std::string("surface s() { FB = ") + call + "; }");
    const pass::PassProgram& p = program_of(c);
    ASSERT_EQ(p.passes.size(), 1u) << call << "\n" << pass::format_pass_program(p);
    const auto& source = std::get<pass::GeomPass>(p.passes[0]).source;
    ASSERT_TRUE(std::holds_alternative<pass::ConstantColour>(source)) << call << "\n" << pass::format_pass_program(p);
    EXPECT_EQ(std::get<pass::ConstantColour>(source).value, (pass::Colour{0, 0, 0, 1})) << call;
  }
}

TEST(PerLight, NumberBeyondTheSceneSelectsNoLightWhenTheSceneIsUnknown) {
  // `mpshade compile` knows no lights: the pass names light 3, and a scene without it sums nothing.
  Compiled c = compile("surface s() { FB = diffuse(3); }", {});
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 1u);
  const pass::Lighting& l = lighting_of(p.passes[0]);
  EXPECT_EQ(l.selection.lights, (std::vector<int>{3}));
  std::vector<scene::Light> lights = {scene::distant_light_toward({0, 0, 1}), scene::point_light_at({1, 1, 1})};
  EXPECT_TRUE(pass::selected_lights(l.term, l.selection, lights).empty());
}

TEST(PerLight, SelectionCountsLightsOfTheTermsKindAndOverridesTheirColour) {
  scene::Light ambient;
  ambient.kind = scene::LightKind::ambient;
  ambient.colour = {0.2, 0.3, 0.4};
  std::vector<scene::Light> lights = {ambient, scene::distant_light_toward({0, 0, 1}, {0.5, 0.5, 0.5}), ambient,
                                      scene::point_light_at({1, 1, 1}, {0.1, 0.2, 0.3})};
  lights[3].intensity = 2;
  // Direct light 1 is the point light (scene index 3); ambient light 1 is scene index 2.
  auto direct = pass::selected_lights(pass::LightingTerm::diffuse, {std::vector<int>{1}, std::nullopt}, lights);
  ASSERT_EQ(direct.size(), 1u);
  EXPECT_EQ(direct[0].kind, scene::LightKind::point);
  EXPECT_EQ(direct[0].intensity, 2);
  auto tinted = pass::selected_lights(pass::LightingTerm::specular, {std::nullopt, pass::Colour{1, 1, 1, 1}}, lights);
  ASSERT_EQ(tinted.size(), 2u);
  for (const scene::Light& light : tinted) {
    EXPECT_EQ(light.intensity, 1);
    EXPECT_EQ(light.colour.x, 1);
  }
  EXPECT_EQ(pass::selected_lights(pass::LightingTerm::ambient, {}, lights).size(), 2u);
}

TEST(PerLight, SetupLightThenRunDiffuseIsDiffuseOfThatLight) {
  // spec: diffuse(n) = setupLight(n); runDiffuse(lightVector); before any setupLight the light is 0.
  std::string run = pass::format_pass_program(program_of(
      compile("surface s() { FB = runSpecular(9, lightVector); setupLight(1); FB += runDiffuse(lightVector); }")));
  std::string direct =
      pass::format_pass_program(program_of(compile("surface s() { FB = specular(0, 9); FB += diffuse(1); }")));
  EXPECT_EQ(run, direct);
  Compiled none = compile("surface s() { setupLight(4); FB = runDiffuse(lightVector); }");
  ASSERT_EQ(program_of(none).passes.size(), 1u);
  EXPECT_TRUE(
      std::holds_alternative<pass::ConstantColour>(std::get<pass::GeomPass>(program_of(none).passes[0]).source));
}

TEST(PerLight, ComputedLightVectorIsRefusedWithItsLocation) {
  Compiled c = compile("surface s() {\n  FB = runDiffuse(color(0, 0, 1, 0));\n}");
  EXPECT_FALSE(c.lowered.has_value());
  EXPECT_NE(c.errors.find("test.isl:2:19: error: runDiffuse() along a computed light vector"), std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("pass lightVector itself"), std::string::npos) << c.errors;
}

TEST(PerLight, SetupLightUnderAVaryingConditionIsRefused) {
  Compiled c = compile(
      "surface s() {\n  FB = texture(\"ramp\");\n  if (FB[0] > .5) {\n    setupLight(1);\n  }\n"
      "  FB = runDiffuse(lightVector);\n}");
  EXPECT_FALSE(c.lowered.has_value());
  EXPECT_NE(c.errors.find("test.isl:4:5: error: setupLight() under a varying condition"), std::string::npos)
      << c.errors;
}

// ---- light shaders --------------------------------------------------------------------------------------

// A test file's scene compiled as `mpshade render` compiles it.
std::variant<render::CompiledRequest, render::RenderFailure> compile_test_file(const std::string& path,
                                                                               Precision precision) {
  auto read = testfile::read_test_file(path);
  if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) return render::RenderFailure{failure->render()};
  render::MultipassSettings settings;
  settings.precision = precision;
  return render::compile_request(testfile::scene_request(std::get<testfile::TestFile>(read)), settings);
}

// A test file written for one test (into the build's temporary folder), from its sections.
std::string write_test_file(const std::string& name, const std::string& text) {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("mpshade_light_" + name + ".shader_test");
  std::ofstream(path) << text;
  return path.string();
}

std::string scene_text(const std::string& lights, const std::string& surface, const std::string& dialect = "isl") {
  return "[test]\npurpose: unit test\ndialect: " + dialect + "\n\n[scene]\ngeometry: sphere\n" +
         "light: distant:1,1,2:0.5,0.5,0.5\n\n" + lights + "\n[surface]\n" + surface + "\n\n[expect all]\nmax-abs: 1\n";
}

std::string errors_of(const std::variant<render::CompiledRequest, render::RenderFailure>& result) {
  const auto* failure = std::get_if<render::RenderFailure>(&result);
  return failure ? failure->messages : "";
}

TEST(LightShaders, UniformColourFoldsIntoTheLightingPass) {
  // A light shader whose colour folds to a constant costs no pass: diffuse() is the scene light's pass plus the
  // shaded light's pass in its colour (isl clamps 1.5 to 1), added: 2 passes and a clamp copy at fp32.
  std::string path = write_test_file(
      "uniform", scene_text("[light-shader at 0,1,1]\ndistantlight d() { FB = color(0.25, 1.5, 0.5, 1); }\n",
                            "surface s() { FB = diffuse(); }"));
  auto result = compile_test_file(path, Precision::fp32);
  ASSERT_TRUE(std::holds_alternative<render::CompiledRequest>(result)) << errors_of(result);
  const pass::PassProgram& p = std::get<render::CompiledRequest>(result).shaders.at(0).selection.program;
  ASSERT_EQ(p.passes.size(), 3u) << pass::format_pass_program(p);
  const pass::Lighting& shaded = lighting_of(p.passes[0]);
  EXPECT_EQ(shaded.selection.lights, (std::vector<int>{1}));
  EXPECT_EQ(shaded.selection.colour, (pass::Colour{0.25, 1, 0.5, 1}));
  const pass::Lighting& plain = lighting_of(p.passes[1]);
  EXPECT_EQ(plain.selection.lights, (std::vector<int>{0}));
  EXPECT_FALSE(plain.selection.colour.has_value());
}

TEST(LightShadersErrors, VaryingIfInALightShaderIsRefusedAtItsLine) {
  std::string path =
      write_test_file("varying_if", scene_text("[light-shader]\ndistantlight d() {\n  FB = texture(\"ramp\");\n"
                                               "  if (FB[0] > .5) FB = 1;\n}\n",
                                               "surface s() { FB = diffuse(); }"));
  std::string errors = errors_of(compile_test_file(path, Precision::fp32));
  // The [light-shader] section starts at line 9: its if is line 12.
  EXPECT_NE(errors.find(".shader_test:12:"), std::string::npos) << errors;
  EXPECT_NE(errors.find("error: mpshade renders a light shader whose colour is one framebuffer expression"),
            std::string::npos)
      << errors;
}

TEST(LightShadersErrors, LightShaderThatMovesItsLightIsRefused) {
  std::string path =
      write_test_file("moves", scene_text("[light-shader]\ndistantlight d() {\n  lightVector = color(0, 1, 0, 0);\n}\n",
                                          "surface s() { FB = diffuse(); }"));
  std::string errors = errors_of(compile_test_file(path, Precision::fp32));
  EXPECT_NE(errors.find(".shader_test:11:3: error: mpshade does not render a light shader that assigns lightVector"),
            std::string::npos)
      << errors;
}

TEST(LightShadersErrors, LightShaderInAnotherDialectIsRefusedWhereItsLightIsUsed) {
  std::string path = write_test_file("dialect",
                                     "[test]\npurpose: unit test\ndialect: isl\n\n[scene]\ngeometry: sphere\n\n"
                                     "[light-shader]\ndistantlight d() { FB = texture(\"ramp\"); }\n\n"
                                     "[surface]\nsurface s() {\n  FB = diffuse();\n}\n\n[expect all]\nmax-abs: 1\n");
  // The surface keeps isl; the light shader alone is made isl+ (a light shader in isl+ is legal ISL+).
  auto read = testfile::read_test_file(path);
  ASSERT_TRUE(std::holds_alternative<testfile::TestFile>(read));
  scene::SceneRequest request = testfile::scene_request(std::get<testfile::TestFile>(read));
  request.light_shaders.at(0).source.dialect = "isl+";
  std::string errors = errors_of(render::compile_request(request, {}));
  EXPECT_NE(errors.find(".shader_test:13:8: error: mpshade draws a light shader's colour inside the surface shader's"),
            std::string::npos)
      << errors;
}

TEST(LightShadersErrors, SurfaceShaderGivenAsALightIsRefused) {
  std::string path = write_test_file(
      "not_light", scene_text("[light-shader]\nsurface d() { FB = 1; }\n", "surface s() { FB = diffuse(); }"));
  std::string errors = errors_of(compile_test_file(path, Precision::fp32));
  EXPECT_NE(errors.find("error: 'd' is not a light shader"), std::string::npos) << errors;
}

TEST(LightSums, RenderBoundsLightingByTheScenesLights) {
  // isl+ sqrt(diffuse()) needs a bound on diffuse(): unknown without a scene (an error naming the line),
  // Σ colour · intensity = 0.5 per channel with the scene's one light.
  Compiled alone = testing::compile_source("surface s() {\n  FB = sqrt(diffuse());\n}", {}, {}, "test.islp");
  ASSERT_TRUE(alone.lowered.has_value());
  EXPECT_FALSE(alone.selection.has_value());
  EXPECT_NE(alone.errors.find("test.islp:2:"), std::string::npos) << alone.errors;
  std::string path = write_test_file("sums", scene_text("", "surface s() { FB = sqrt(diffuse()); }", "isl+"));
  auto result = compile_test_file(path, Precision::fp32);
  ASSERT_TRUE(std::holds_alternative<render::CompiledRequest>(result)) << errors_of(result);
  const pass::PassProgram& p = std::get<render::CompiledRequest>(result).shaders.at(0).selection.program;
  ASSERT_EQ(p.lookup_tables.size(), 1u) << pass::format_pass_program(p);
  EXPECT_NE(p.lookup_tables[0].function.find("[0, 0.5]"), std::string::npos) << p.lookup_tables[0].function;
}

// ---- golden pass lists of light-shader scenes -----------------------------------------------------------

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class LightShaderGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(LightShaderGolden, CompileOutputIsUnchanged) {
  std::filesystem::path test = std::string("corpus/lights/") + GetParam() + ".shader_test";
  std::filesystem::path golden =
      std::filesystem::path("conformance/unit/select/golden") / (std::string(GetParam()) + ".passes");
  auto result = compile_test_file(test.string(), Precision::fp32);
  ASSERT_TRUE(std::holds_alternative<render::CompiledRequest>(result)) << errors_of(result);
  std::string output;
  for (const render::CompiledShader& shader : std::get<render::CompiledRequest>(result).shaders)
    output += pass::format_pass_program(shader.selection.program);
  if (std::getenv("MPSHADE_UPDATE_GOLDEN")) {
    std::ofstream(golden) << output;
    GTEST_SKIP() << "rewrote " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << "no golden file " << golden << "; output:\n" << output;
  EXPECT_EQ(output, read_text(golden)) << "the compile output of " << test << " changed";
}

INSTANTIATE_TEST_SUITE_P(LightScenes, LightShaderGolden,
                         ::testing::Values("light_shader_uniform_distant", "light_shader_spot_falloff",
                                           "light_shader_mixed_scene", "light_shader_setup_light"),
                         [](const auto& info) { return std::string(info.param); });

// ---- on GL, against the reference ---------------------------------------------------------------------

// Max abs difference between render (GL, fp32) and the fp64 reference over every channel of every pixel.
double render_against_reference(const scene::SceneRequest& request) {
  testing::gl_context();
  scene::TextureResolver builtins = [](const std::string& name) { return scene::builtin_texture(name); };
  auto reference = reference::render_reference(request, {}, builtins);
  const auto* ref = std::get_if<reference::ReferenceRendering>(&reference);
  EXPECT_NE(ref, nullptr) << std::get<reference::ReferenceFailure>(reference).messages;
  render::MultipassSettings settings;
  settings.precision = Precision::fp32;
  auto multipass = render::render_multipass(request, settings, builtins);
  const auto* gl = std::get_if<render::MultipassRendering>(&multipass);
  EXPECT_NE(gl, nullptr) << std::get<render::RenderFailure>(multipass).messages;
  if (!ref || !gl) return INFINITY;
  const reference::Rendering& r = ref->rendering;
  double worst = 0;
  int lit = 0;
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const auto& expected =
          r.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x)];
      const image::Rgba& got = gl->image.at(x, r.height - 1 - y);
      const float channels[4] = {got.r, got.g, got.b, got.a};
      for (std::size_t c = 0; c < 4; ++c) worst = std::max(worst, std::abs(channels[c] - expected[c]));
      lit += expected[0] > 0.05 ? 1 : 0;
    }
  }
  EXPECT_GT(lit, r.width * r.height / 8) << "the scene is too dark to test anything";
  return worst;
}

scene::SceneRequest request_of(const std::string& path) {
  auto read = testfile::read_test_file(path);
  EXPECT_TRUE(std::holds_alternative<testfile::TestFile>(read));
  return testfile::scene_request(std::get<testfile::TestFile>(read));
}

TEST(LightShadersOnGl, DistantAndPointLightShadersMatchTheReferenceAtFp32) {
  // A spot pointlight (four projected ramps), a perspective slide projector placed by shadermatrix, a uniform
  // distantlight and a distantlight coloured by the surface's s: 1e-4 max abs, the bound of every isl shader.
  std::string path = write_test_file(
      "on_gl",
      "[test]\npurpose: unit test\n\n[scene]\nsize: 40x40\ngeometry: sphere\nlight: ambient:0.05,0.05,0.05\n\n"
      "[light-shader at 0.5,1,3]\npointlight spot() {\n"
      "  FB = project(\"ramp\", matrix(1.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1.25, 0, 0, 1));\n"
      "  FB *= project(\"ramp\", matrix(0, 0, 0, 0, -1.5, 1, 0, 0, 0, 0, 1, 0, 1.25, 0, 0, 1));\n}\n\n"
      "[light-shader at -0.5,1,4]\npointlight projector() {\n"
      "  FB = project(\"ramp\", translate(-shadermatrix[3][0], -shadermatrix[3][1], -shadermatrix[3][2]) *\n"
      "                     matrix(0.6, 0, 0, 0, 0, 0.6, 0, 0, -0.5, -0.5, 0, -1, 0, 0, 0, 0));\n"
      "  FB *= color(0.5, 0.4, 0.3, 1);\n}\n\n"
      "[light-shader at -1,0.5,1]\ndistantlight tint() { FB = color(0.2, 0.3, 0.4, 1); }\n\n"
      "[light-shader at 1,-0.5,1]\ndistantlight banded() {\n  FB = texture(\"ramp\");\n  FB *= 0.5;\n}\n\n"
      "[surface]\nsurface s() {\n  FB = diffuse();\n  FB += specular(25);\n  FB += ambient();\n}\n\n"
      "[expect all]\nmax-abs: 1\n");
  EXPECT_LE(render_against_reference(request_of(path)), 1e-4);
}

TEST(PerLightOnGl, DiffuseSpecularAndAmbientOfOneLightMatchTheReferenceAtFp32) {
  std::string path = write_test_file(
      "per_light_on_gl",
      "[test]\npurpose: unit test\n\n[scene]\nsize: 40x40\ngeometry: sphere\n"
      "light: distant:1,1,2:0.6,0.5,0.4\nlight: point:-2,1,3:0.4,0.6,0.9\n"
      "light: ambient:0.3,0.1,0.1\nlight: ambient:0.05,0.1,0.15\n\n"
      "[surface]\nsurface s() {\n  varying color d;\n  FB = diffuse(1);\n  FB *= color(0.5, 0.5, 0.5, 1);\n"
      "  d = FB;\n  setupLight(0);\n  FB = runSpecular(30, lightVector);\n  FB += d;\n  FB += ambient(1);\n"
      "  FB += specular(1, 8);\n}\n\n[expect all]\nmax-abs: 1\n");
  EXPECT_LE(render_against_reference(request_of(path)), 1e-4);
}

}  // namespace
}  // namespace mpshade::select
