// The fp64 reference interpreter against expectations derived by hand from the specification and
// refrender/README.md ("Interpreter"): every expected number below is reasoned in its comment, never
// taken from the interpreter's output.
#include "refrender/interpreter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gbuffer.h"
#include "core/image/image_io.h"
#include "core/lang/frontend.h"
#include "core/textures/texture_files.h"
#include "refrender/surface_samples.h"

namespace mpshade::reference {
namespace {

using lang::Dialect;
using Pixel = std::array<double, 4>;

std::unique_ptr<lang::FrontEndResult> checked(const std::string& source, Dialect dialect = Dialect::isl) {
  lang::FrontEndOptions options;
  options.dialect = dialect;
  auto result = std::make_unique<lang::FrontEndResult>(
      lang::parse_and_check_source(dialect == Dialect::isl ? "test.isl" : "test.islp", source, options));
  EXPECT_TRUE(result->ok()) << result->diagnostics->render_all();
  return result;
}

scene::Scene scene_of(scene::GeometryKind kind, int width, int height) {
  scene::Scene scene;
  scene.width = width;
  scene.height = height;
  scene.camera = scene::default_camera_for(kind);
  scene::SceneObject object;
  object.geometry = kind;
  scene.objects.push_back(object);
  return scene;
}

// Renders `sources` (applied in turn) with the fp64 ray-cast samples, or the GL G-buffer when `gl` is set.
Rendering render(const std::vector<std::string>& sources, const scene::Scene& scene, Dialect dialect = Dialect::isl,
                 bool use_gl = false, const std::string& texture_directory = "") {
  std::vector<std::unique_ptr<lang::FrontEndResult>> shaders;
  ObjectShaders surfaces(1);
  gl::AttributeSet wanted;
  for (const std::string& source : sources) {
    shaders.push_back(checked(source, dialect));
    if (!shaders.back()->ok()) return {};
    surfaces[0].push_back(&*shaders.back()->program);
    gl::AttributeSet a = required_attributes(*shaders.back()->program);
    wanted.position |= a.position, wanted.normal |= a.normal, wanted.texcoord |= a.texcoord;
  }
  auto resolver = textures::texture_resolver(texture_directory);
  if (use_gl) {
    testing::gl_context();
    return interpret(scene, surfaces, gl::rasterize_gbuffer(scene, wanted), resolver);
  }
  return interpret(scene, surfaces, ray_cast_samples(scene), resolver);
}

Pixel render_one(const std::string& source, Dialect dialect = Dialect::isl) {
  Rendering image = render({source}, scene_of(scene::GeometryKind::quad, 4, 4), dialect);
  if (image.pixels.empty()) return {-99, -99, -99, -99};
  return image.at(1, 2);
}

void expect_pixel(const Pixel& actual, const Pixel& expected, double tolerance = 0) {
  for (size_t c = 0; c < 4; ++c) {
    if (tolerance == 0) {
      EXPECT_EQ(actual[c], expected[c]) << "channel " << c;
    } else {
      EXPECT_NEAR(actual[c], expected[c], tolerance) << "channel " << c;
    }
  }
}

TEST(Interpreter, ConstantShaderIsExactEverywhere) {
  // 0.25, 0.5, 0.75 are binary fractions: no rounding anywhere, so every pixel holds them exactly.
  Rendering image =
      render({"surface c() { FB = color(0.25, 0.5, 0.75, 1); }"}, scene_of(scene::GeometryKind::quad, 16, 8));
  ASSERT_EQ(image.pixels.size(), 16u * 8u);
  for (const Pixel& p : image.pixels) expect_pixel(p, {0.25, 0.5, 0.75, 1});
  EXPECT_EQ(image.nan_pixels, 0);
  // In isl+ nothing clamps: the same literal doubles come out, 0.1 as the double nearest 0.1.
  expect_pixel(render_one("surface c() { FB = color(2, -1, 0.1, 1); }", Dialect::isl_plus), {2, -1, 0.1, 1});
}

TEST(Interpreter, RampOnQuadGivesPixelCentres) {
  // The default quad camera maps column x to s = (x + 0.5)/W (core/scene/README.md), and the ramp's
  // bilinear filtering between texel centres (i + 0.5)/4096 of a linear function returns s itself.
  for (bool use_gl : {false, true}) {
    for (int width : {64, 100}) {
      Rendering image = render({"surface r() { FB = texture(\"ramp\"); }"},
                               scene_of(scene::GeometryKind::quad, width, 3), Dialect::isl, use_gl);
      ASSERT_EQ(image.width, width);
      // The ray-cast samples are fp64 (error ~1e-16); the GL G-buffer stores s at binary32 (1 ulp ≈ 6e-8).
      double tolerance = use_gl ? 1e-6 : 1e-12;
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < width; ++x) {
          double s = (x + 0.5) / width;
          expect_pixel(image.at(x, y), {s, s, s, 1}, tolerance);
        }
    }
  }
}

TEST(Interpreter, LambertOnSphereMatchesTheClosedForm) {
  // A unit sphere seen by the default camera: 45° vertical field of view from (0, 0, 4) toward the
  // origin, so the ray through pixel (x, y) of a W × W image has view direction
  // (u·tan 22.5°, v·tan 22.5°, −1) with u = 2(x + 0.5)/W − 1, v likewise, and world = view (no rotation,
  // eye at z = 4). It meets |e + λd|² = 1 at the smaller root λ; there N = P. One distant light toward
  // L = (1, 2, 2)/3, colour 1: diffuse() = max(0, N·L), alpha 1.
  const int size = 65;
  scene::Scene scene = scene_of(scene::GeometryKind::sphere, size, size);
  scene.lights.push_back(scene::distant_light_toward({1, 2, 2}));
  Rendering image = render({"surface lambert() { FB = diffuse(); }"}, scene);
  ASSERT_EQ(image.width, size);
  const double half = std::tan(22.5 * std::numbers::pi / 180);
  int checked_pixels = 0;
  for (int y = 0; y < size; y += 4)
    for (int x = 0; x < size; x += 4) {
      double dx = (2 * (x + 0.5) / size - 1) * half, dy = (2 * (y + 0.5) / size - 1) * half, dz = -1;
      double ez = 4;
      double a = dx * dx + dy * dy + dz * dz, b = 2 * ez * dz, c = ez * ez - 1;
      double discriminant = b * b - 4 * a * c;
      if (discriminant < 1e-6) {  // a miss (or a grazing ray, where one ulp decides): background
        if (discriminant < 0) expect_pixel(image.at(x, y), {0, 0, 0, 0});
        continue;
      }
      double lambda = (-b - std::sqrt(discriminant)) / (2 * a);
      double nx = lambda * dx, ny = lambda * dy, nz = ez + lambda * dz;
      double lambert = std::max(0.0, (nx + 2 * ny + 2 * nz) / 3);
      expect_pixel(image.at(x, y), {lambert, lambert, lambert, 1}, 1e-9);
      ++checked_pixels;
    }
  // The sphere subtends asin(1/4) = 14.5° of the 22.5° half field: a disc of radius 0.62 in NDC,
  // about 30% of the 17 × 17 samples (≈ 88).
  EXPECT_GT(checked_pixels, 70);
  // The centre pixel looks straight down −z onto N = (0, 0, 1): N·L = 2/3.
  expect_pixel(image.at(32, 32), {2.0 / 3, 2.0 / 3, 2.0 / 3, 1}, 1e-12);
}

TEST(Interpreter, IslClampsParameterColoursConvertedToVarying) {
  // Spec VII.A: a parameter colour converted to varying is clamped to [0,1]; isl+ never clamps.
  const char* source = "surface s(parameter color k = color(1.5, -0.5, 0.25, 2)) { FB = k; }";
  expect_pixel(render_one(source), {1, 0, 0.25, 1});
  expect_pixel(render_one(source, Dialect::isl_plus), {1.5, -0.5, 0.25, 2});
  // FB *= 2: the uniform 2 becomes the varying colour (1, 1, 1, 1) before the product, so 0.375 stays.
  const char* times_two = "surface s() { FB = color(0.375, 0.375, 0.375, 0.375); FB *= 2; }";
  expect_pixel(render_one(times_two), {0.375, 0.375, 0.375, 0.375});
  expect_pixel(render_one(times_two, Dialect::isl_plus), {0.75, 0.75, 0.75, 0.75});
}

TEST(Interpreter, IslClampsVaryingResults) {
  // 0.75 + 0.5 = 1.25 is clamped to 1 at the FB write; 0.25 − 0.5 = −0.25 to 0. isl+ keeps both.
  const char* add = "surface s() { FB = color(0.75, 0.75, 0.75, 0.75); FB += color(0.5, 0.5, 0.5, 0.5); }";
  expect_pixel(render_one(add), {1, 1, 1, 1});
  expect_pixel(render_one(add, Dialect::isl_plus), {1.25, 1.25, 1.25, 1.25});
  const char* subtract = "surface s() { FB = color(0.25, 0.25, 0.25, 0.25); FB -= color(0.5, 0.5, 0.5, 0); }";
  expect_pixel(render_one(subtract), {0, 0, 0, 0.25});
  expect_pixel(render_one(subtract, Dialect::isl_plus), {-0.25, -0.25, -0.25, 0.25});
  // Two distant lights from +z on the quad (normal +z): diffuse() = 1 + 1 = 2 per channel, a
  // varying result that isl clamps to 1 when it is written into FB. Alpha of lighting is 1.
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 4, 4);
  scene.lights = {scene::distant_light_toward({0, 0, 1}), scene::distant_light_toward({0, 0, 1})};
  expect_pixel(render({"surface s() { FB = diffuse(); }"}, scene).at(2, 2), {1, 1, 1, 1});
  expect_pixel(render({"surface s() { FB = diffuse(); }"}, scene, Dialect::isl_plus).at(2, 2), {2, 2, 2, 1});
}

TEST(Interpreter, EveryChannelMaskWritesOnlyItsChannels) {
  // FB.C = v sets exactly the channels named in C (spec VII.A) and leaves the others.
  const Pixel before{0.125, 0.25, 0.375, 0.5}, value{1, 0.75, 0.625, 0.875};
  const char* letters = "rgba";
  for (unsigned mask = 1; mask < 16; ++mask) {
    std::string channels;
    Pixel expected = before;
    for (unsigned c = 0; c < 4; ++c) {
      if (mask & (1u << c)) {
        channels += letters[c];
        expected[c] = value[c];
      }
    }
    std::string source =
        "surface s() { FB = color(0.125, 0.25, 0.375, 0.5); FB." + channels + " = color(1, 0.75, 0.625, 0.875); }";
    SCOPED_TRACE(source);
    expect_pixel(render_one(source), expected);
  }
  // The compound forms too: FB.rgb *= 0.5 halves red, green and blue and keeps alpha.
  expect_pixel(render_one("surface s() { FB = color(0.125, 0.25, 0.375, 0.5); FB.rgb *= 0.5; }"),
               {0.0625, 0.125, 0.1875, 0.5});
  // A varying variable into a mask: a = FB saved (0.125, ...), then FB.ga = a after FB = 1.
  expect_pixel(render_one("surface s() { varying color a; FB = color(0.125, 0.25, 0.375, 0.5); a = FB; "
                          "FB = 1; FB.ga = a; }"),
               {1, 0.25, 1, 0.5});
}

TEST(Interpreter, VaryingIfOnTheRampSplitsAtTheThresholdColumn) {
  // R = (x + 0.5)/64 > 0.3 ⟺ x > 18.7: columns 0..18 take the else branch, 19..63 the then branch
  // (18.5/64 = 0.289, 19.5/64 = 0.305: far from the threshold for any rounding of s).
  const char* source =
      "surface s() { FB = texture(\"ramp\"); if (FB[0] > 0.3) FB = color(1, 1, 1, 1); else FB = color(0, 0, 0, 1); }";
  for (bool use_gl : {false, true}) {
    Rendering image = render({source}, scene_of(scene::GeometryKind::quad, 64, 2), Dialect::isl, use_gl);
    ASSERT_EQ(image.width, 64);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 64; ++x) {
        double expected = x >= 19 ? 1 : 0;
        EXPECT_EQ(image.at(x, y)[0], expected) << "column " << x << (use_gl ? " (GL)" : " (ray cast)");
      }
  }
}

TEST(Interpreter, BlendOverUnderFollowTheSpecFormulas) {
  // FB = (0.5, 0.25, 0.75, 0.5).
  const std::string start = "surface s() { FB = color(0.5, 0.25, 0.75, 0.5); FB = ";
  // blend(v) = FB·(1 − v) + v with v = (0.5, 0.5, 0.25, 0.5):
  // r = 0.5·0.5 + 0.5 = 0.75, g = 0.25·0.5 + 0.5 = 0.625, b = 0.75·0.75 + 0.25 = 0.8125, a = 0.75.
  expect_pixel(render_one(start + "blend(color(0.5, 0.5, 0.25, 0.5)); }"), {0.75, 0.625, 0.8125, 0.75});
  // over(v) = v·(1 − FB.a) + FB·FB.a, FB.a = 0.5: the average of v and FB:
  // r = 0.5, g = (0.5 + 0.25)/2 = 0.375, b = (0.25 + 0.75)/2 = 0.5, a = 0.5.
  expect_pixel(render_one(start + "over(color(0.5, 0.5, 0.25, 0.5)); }"), {0.5, 0.375, 0.5, 0.5});
  // under(v) = FB·(1 − v.a) + v·v.a with v = (1, 0, 0.5, 0.25):
  // r = 0.5·0.75 + 0.25 = 0.625, g = 0.25·0.75 = 0.1875, b = 0.75·0.75 + 0.125 = 0.6875,
  // a = 0.5·0.75 + 0.0625 = 0.4375.
  expect_pixel(render_one(start + "under(color(1, 0, 0.5, 0.25)); }"), {0.625, 0.1875, 0.6875, 0.4375});
}

TEST(Interpreter, LookupIndexesClampTimesNMinusOneWithLinearInterpolation) {
  // Table {0.25, 0.5, 1}: n = 3, index = clamp(c, 0, 1)·2. c = 0 → entry 0 = 0.25; c = 1 → entry 2 = 1
  // (the top of the range is the last entry, not past it); c = 0.25 → index 0.5 → (0.25 + 0.5)/2 =
  // 0.375; c = 0.75 → index 1.5 → (0.5 + 1)/2 = 0.75.
  const char* floats =
      "uniform float t[3] = {0.25, 0.5, 1};\n"
      "surface s() { FB = color(0, 1, 0.25, 0.75); FB = lookup(t); }";
  expect_pixel(render_one(floats), {0.25, 1, 0.375, 0.75});
  // isl+ values outside [0,1] clamp to the ends of the table: −1 → 0.25, 2 → 1.
  const char* outside =
      "uniform float t[3] = {0.25, 0.5, 1};\n"
      "surface s() { FB = color(-1, 2, 0, 1); FB = lookup(t); }";
  expect_pixel(render_one(outside, Dialect::isl_plus), {0.25, 1, 0.25, 1});
  // A colour table: each channel looks up its own channel. Two entries, c = 0.5 → halfway.
  const char* colours =
      "table t = { {0, 0, 0, 0}, {1, 0.5, 0.25, 1} };\n"
      "surface s() { FB = color(0.5, 0.5, 0.5, 0.5); FB = lookup(FB, t); }";
  expect_pixel(render_one(colours), {0.5, 0.25, 0.125, 0.5});
}

TEST(Interpreter, TransformMultipliesTheRowVectorFB) {
  // FB' = FB · M with FB = (0.5, 0.25, 0.125, 1) a row vector. Rows of M: row 0 = (0, 0, 1, 0),
  // row 1 = (0, 1, 0, 0), row 2 = (1, 0, 0, 0), row 3 = (0.25, 0, 0, 1). Then
  // r' = Σ FB[j]·M[j][0] = 0.125 + 1·0.25 = 0.375, g' = 0.25, b' = 0.5, a' = 1.
  // (The column-vector reading M·FB would give r' = 0.125 and a' = 1.125.)
  expect_pixel(render_one("surface s() { FB = color(0.5, 0.25, 0.125, 1); "
                          "FB = transform(matrix(0,0,1,0, 0,1,0,0, 1,0,0,0, 0.25,0,0,1)); }"),
               {0.375, 0.25, 0.5, 1});
}

TEST(Interpreter, RepeatRunsFloorOfItsCountTimes) {
  // repeat (n) runs max(0, floor(n)) times: 3.7 → 3 steps of 0.125; −2 → none; 2.5·2 = 5 → 5 steps.
  expect_pixel(render_one("surface s() { FB = color(0, 0, 0, 1); repeat (3.7) FB += color(.125, .125, .125, 0); }"),
               {0.375, 0.375, 0.375, 1});
  expect_pixel(render_one("surface s() { FB = color(0, 0, 0, 1); repeat (-2) FB += color(.125, .125, .125, 0); }"),
               {0, 0, 0, 1});
  expect_pixel(render_one("surface s() { uniform float n = 2.5; FB = color(0, 0, 0, 1); "
                          "repeat (n * 2) FB += color(.125, .125, .125, 0); }"),
               {0.625, 0.625, 0.625, 1});
  // A uniform variable changing inside the loop: x = 1, 0.5, 0.25 summed = 1.75; FB = 1.75/4.
  expect_pixel(render_one("surface s() { uniform float x = 1; uniform float sum = 0; "
                          "repeat (3) { sum += x; x = x * .5; } FB = sum / 4; }"),
               {0.4375, 0.4375, 0.4375, 0.4375});
}

TEST(Interpreter, UserFunctionsReturnValuesAndVaryingResults) {
  // half(0.75) = 0.375, replicated into all four channels (float → color).
  expect_pixel(render_one("uniform float half(uniform float x = 0) { return x / 2; }\n"
                          "surface s() { FB = half(0.75); }"),
               {0.375, 0.375, 0.375, 0.375});
  // A varying function without return: its result is its FB at the end, c·0.5.
  expect_pixel(render_one("varying color lit(uniform color c = 1) { FB = c; FB *= 0.5; }\n"
                          "surface s() { FB = lit(color(0.5, 1, 1, 1)); }"),
               {0.25, 0.5, 0.5, 0.5});
}

TEST(Interpreter, IndexesFloorAndMatrixElementsAreFourIPlusJ) {
  // m[i][j] is element floor(4i + j) (spec V.A): m[0.5][1] is element 3, not m[0][1] = element 1.
  // With element k holding k/16: 3/16 = 0.1875. uc[2.9] is channel floor(2.9) = 2 (blue, 0.75).
  expect_pixel(render_one("surface s() { uniform matrix m = matrix(0,1,2,3, 4,5,6,7, 8,9,10,11, 12,13,14,15); "
                          "uniform color c = color(.25, .5, .75, 1); "
                          "FB = color(m[0.5][1] / 16, m[1][2] / 16, c[2.9], m[3][3] / 16); }"),
               {0.1875, 0.375, 0.75, 0.9375});
  // Element assignment: m[1][2] = 8 sets element 6 only; c[1] += .25 sets green only.
  expect_pixel(render_one("surface s() { uniform matrix m = 0; uniform color c = color(.25, .25, .25, .25); "
                          "m[1][2] = 8; c[1] += .25; FB = color(m[1][2] / 16, m[1][1], c[1], c[0]); }"),
               {0.5, 0, 0.5, 0.25});
}

TEST(Interpreter, ShadersApplyInTurnAndIslPlusWhileIsBounded) {
  // The second shader starts with the first one's result: 0.25 + 0.5.
  Rendering image =
      render({"surface a() { FB = color(0.25, 0.25, 0.25, 1); }", "surface b() { FB += color(0.5, 0.5, 0.5, 0); }"},
             scene_of(scene::GeometryKind::quad, 2, 2));
  expect_pixel(image.at(0, 0), {0.75, 0.75, 0.75, 1});
  // Halving from 1 while above 0.1: 1 → 0.5 → 0.25 → 0.125 → 0.0625 (four iterations).
  expect_pixel(render_one("surface w() { FB = 1; while (FB[0] > 0.1) FB /= 2; }", Dialect::isl_plus),
               {0.0625, 0.0625, 0.0625, 0.0625});
  // A loop that never ends stops at the bound of 1000 iterations: 1000 · 0.5 = 500, counted.
  Rendering bounded = render({"surface w() { FB = 0; while (FB[1] < 1) FB.r += .5; }"},
                             scene_of(scene::GeometryKind::quad, 2, 1), Dialect::isl_plus);
  EXPECT_EQ(bounded.at(0, 0)[0], 500);
  EXPECT_EQ(bounded.while_bound_hits, 2);
}

TEST(Interpreter, NanAndInfinityPropagateAndAreCounted) {
  // isl+: 0/0 is NaN and 1/0 is +inf; nothing clamps them away. Four pixels each.
  Rendering nan =
      render({"surface s() { FB = 0; FB /= 0; }"}, scene_of(scene::GeometryKind::quad, 2, 2), Dialect::isl_plus);
  EXPECT_TRUE(std::isnan(nan.at(0, 0)[0]));
  EXPECT_EQ(nan.nan_pixels, 4);
  Rendering inf =
      render({"surface s() { FB = 1; FB /= 0; }"}, scene_of(scene::GeometryKind::quad, 2, 2), Dialect::isl_plus);
  EXPECT_EQ(inf.at(1, 1)[2], INFINITY);
  EXPECT_EQ(inf.infinite_pixels, 4);
  EXPECT_EQ(inf.nan_pixels, 0);
}

TEST(Interpreter, ParametersAreTypedAgainstTheDeclaration) {
  auto shader = checked("surface s(parameter color k = 0; uniform float f = 1) { FB = k * f; }");
  ObjectShaders surfaces{{&*shader->program}};
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 2, 2);
  auto samples = ray_cast_samples(scene);
  auto resolver = textures::texture_resolver("");
  // k = (0.5, 0.25, 1, 1), f = 0.5: FB = (0.25, 0.125, 0.5, 0.5).
  scene.parameters = {{"k", "0.5,0.25,1,1"}, {"f", "0.5"}};
  expect_pixel(interpret(scene, surfaces, samples, resolver).at(0, 0), {0.25, 0.125, 0.5, 0.5});
  // One number for a colour fills all four channels.
  scene.parameters = {{"k", "0.5"}};
  expect_pixel(interpret(scene, surfaces, samples, resolver).at(0, 0), {0.5, 0.5, 0.5, 0.5});
  for (std::vector<scene::ParameterSetting> bad :
       {std::vector<scene::ParameterSetting>{{"nope", "1"}}, {{"k", "1,2"}}, {{"f", "x"}}}) {
    scene.parameters = bad;
    EXPECT_THROW(interpret(scene, surfaces, samples, resolver), InterpreterError) << bad[0].name;
  }
}

TEST(Interpreter, UnknownTexturesAndMisplacedShadersAreUserErrors) {
  auto shader = checked("surface s() { FB = texture(\"no_such_texture\"); }");
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 2, 2);
  scene.lights = {scene::distant_light_toward({0, 0, 1})};
  ObjectShaders surfaces{{&*shader->program}};
  EXPECT_THROW(interpret(scene, surfaces, ray_cast_samples(scene), textures::texture_resolver("")), InterpreterError);
  auto light = checked("distantlight d() { FB = color(1, 1, 1, 1); }");
  EXPECT_TRUE(is_light_shader_program(*light->program));
  ObjectShaders lights{{&*light->program}};
  EXPECT_THROW(interpret(scene, lights, ray_cast_samples(scene), textures::texture_resolver("")), InterpreterError);
  // ... and a surface shader given as a light shader.
  EXPECT_THROW(interpret(scene, surfaces, ray_cast_samples(scene), textures::texture_resolver(""), {&*shader->program}),
               InterpreterError);
}

TEST(Interpreter, TextureMatrixArraysProjectAndEnvironment) {
  // Quad 8 × 1: column x sees s = (x + 0.5)/8 and world P.x = 2s − 1 (core/scene/README.md).
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 8, 1);
  auto column = [&](const std::string& source, int x) { return render({source}, scene).at(x, 0); };
  for (int x : {0, 3, 7}) {
    SCOPED_TRACE(x);
    double s = (x + 0.5) / 8;
    // (s, t, 0, 1)·scale(0.5, 0.5, 0.5) = (s/2, t/2, 0, 1): the ramp gives s/2.
    expect_pixel(column("surface s() { FB = texture(\"ramp\", scale(.5, .5, .5)); }", x), {s / 2, s / 2, s / 2, 1},
                 1e-12);
    // Element [3][3] = 4 makes q = 4: (s, t, 0, 4) divided by q samples at s/4.
    expect_pixel(column("surface s() { FB = texture(\"ramp\", matrix(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,4)); }", x),
                 {s / 4, s / 4, s / 4, 1}, 1e-12);
    // A float array {0, 1} as a 1-D texture: texel centres at s = 0.25 and 0.75, bilinear and clamped,
    // so 0 below 0.25, 1 above 0.75, (s − 0.25)/0.5 between; texels are (v, v, v, 1).
    double ramp2 = std::clamp((s - 0.25) / 0.5, 0.0, 1.0);
    expect_pixel(column("uniform float a[2] = {0, 1};\nsurface s() { FB = texture(a); }", x), {ramp2, ramp2, ramp2, 1},
                 1e-12);
    // project: (P.x, P.y, P.z, 1)·scale(0.5, 1, 1)·translate(0.5, 0, 0) has x = (P.x + 1)/2 = s.
    expect_pixel(column("surface s() { FB = project(\"ramp\", scale(.5, 1, 1) * translate(.5, 0, 0)); }", x),
                 {s, s, s, 1}, 1e-12);
    // environment on the quad seen orthographically: u = (0, 0, −1), n = (0, 0, 1) in eye space, so
    // r = u − 2(n·u)n = (0, 0, 1), m = 2·√(0 + 0 + 2²) = 4 and (s, t) = (0.5, 0.5) at every pixel; the
    // ramp gives 0.5, and through scale(0.5, 0.5, 0.5) 0.25.
    expect_pixel(column("surface s() { FB = environment(\"ramp\"); }", x), {0.5, 0.5, 0.5, 1}, 1e-12);
    expect_pixel(column("surface s() { FB = environment(\"ramp\", scale(.5, .5, .5)); }", x), {0.25, 0.25, 0.25, 1},
                 1e-12);
  }
}

TEST(Interpreter, LightingBuiltinsSelectAndPlaceLights) {
  // Quad, N = +z, orthographic camera: V = normalize(eye − target) = +z. Direct light 0 from +z
  // (colour 1), direct light 1 toward (0, 0.6, 0.8) with colour (0.5, 0.5, 0.5); one ambient light 0.25.
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 2, 2);
  scene::Light ambient;
  ambient.kind = scene::LightKind::ambient;
  ambient.colour = {0.25, 0.25, 0.25};
  scene.lights = {scene::distant_light_toward({0, 0, 1}), ambient,
                  scene::distant_light_toward({0, 0.6, 0.8}, {0.5, 0.5, 0.5})};
  auto at = [&](const std::string& body) { return render({"surface s() { " + body + " }"}, scene).at(0, 0); };
  // diffuse(0): light 0 alone, N·L = 1. diffuse(1): 0.5 · 0.8 = 0.4. diffuse(5): no such light, black.
  expect_pixel(at("FB = diffuse(0);"), {1, 1, 1, 1}, 1e-15);
  expect_pixel(at("FB = diffuse(1);"), {0.4, 0.4, 0.4, 1}, 1e-15);
  expect_pixel(at("FB = diffuse(5);"), {0, 0, 0, 1});
  // ambient(0) is the one ambient light; ambient() the sum of all (the same here).
  expect_pixel(at("FB = ambient(0);"), {0.25, 0.25, 0.25, 1});
  expect_pixel(at("FB = ambient();"), {0.25, 0.25, 0.25, 1});
  // setupLight(1) then runDiffuse from +z instead of its own direction: 0.5 · 1.
  expect_pixel(at("setupLight(1); FB = runDiffuse(color(0, 0, 1, 0));"), {0.5, 0.5, 0.5, 1}, 1e-15);
  // specular(1, 2): light 1, N·L = 0.8 > 0, H = normalize(L + V) = (0, 0.6, 1.8)/√3.6, N·H = 1.8/√3.6,
  // (N·H)² = 3.24/3.6 = 0.9, times its colour 0.5: 0.45.
  expect_pixel(at("FB = specular(1, 2);"), {0.45, 0.45, 0.45, 1}, 1e-15);
  // specular(2) sums both lights: light 0 has H = V = N, so 1, plus 0.45.
  expect_pixel(at("FB = specular(2);"), {1, 1, 1, 1});  // 1.45 clamped by isl
  expect_pixel(render({"surface s() { FB = specular(2); }"}, scene, Dialect::isl_plus).at(0, 0), {1.45, 1.45, 1.45, 1},
               1e-15);
}

TEST(Interpreter, LightShadersGiveColourAndDirection) {
  // Quad 4 × 4, N = +z. The surface is FB = diffuse() (or ambient()).
  auto diffuse = checked("surface s() { FB = diffuse(); }");
  auto ambient = checked("surface s() { FB = ambient(); }");
  scene::Scene scene = scene_of(scene::GeometryKind::quad, 4, 4);
  auto samples = ray_cast_samples(scene);
  auto resolver = textures::texture_resolver("");
  ObjectShaders lit{{&*diffuse->program}};
  // A distant light shader leaving FB = (0.5, 0.25, 1, 1) with the identity shadermatrix shines from
  // +z (lightVector = shadermatrix[2] = (0, 0, 1, 0)): N·L = 1, so diffuse() = its colour, alpha 1.
  auto coloured = checked("distantlight d() { FB = color(0.5, 0.25, 1, 1); }");
  scene.lights = {scene::Light{}};
  expect_pixel(interpret(scene, lit, samples, resolver, {&*coloured->program}).at(1, 2), {0.5, 0.25, 1, 1});
  // It may turn lightVector: (0, 0.6, 0.8) gives N·L = 0.8 with FB = 1.
  auto turned = checked("distantlight d() { lightVector = color(0, 0.6, 0.8, 0); FB = 1; }");
  expect_pixel(interpret(scene, lit, samples, resolver, {&*turned->program}).at(1, 2), {0.8, 0.8, 0.8, 1}, 1e-15);
  // A point light shader at (0, 0, 2) (shadermatrix = translate(0, 0, 2), lightVector = its row 3):
  // pixel (1, 2) of the 4 × 4 quad sees P = (−0.25, 0.25, 0), L = normalize((0.25, −0.25, 2)),
  // N·L = 2/√(0.0625 + 0.0625 + 4) = 2/√4.125; the shader's FB = 0.5 scales it.
  auto point = checked("pointlight p() { FB = 0.5; }");
  scene.lights = {scene::point_light_at({0, 0, 2})};
  double expected = 0.5 * 2 / std::sqrt(4.125);
  expect_pixel(interpret(scene, lit, samples, resolver, {&*point->program}).at(1, 2), {expected, expected, expected, 1},
               1e-12);
  // An ambient light shader's FB is its colour for ambient().
  auto dim = checked("ambientlight a() { FB = color(0.25, 0.25, 0.25, 1); }");
  scene::Light ambient_light;
  ambient_light.kind = scene::LightKind::ambient;
  scene.lights = {ambient_light};
  ObjectShaders ambient_surface{{&*ambient->program}};
  expect_pixel(interpret(scene, ambient_surface, samples, resolver, {&*dim->program}).at(0, 0), {0.25, 0.25, 0.25, 1});
}

TEST(Interpreter, RequiredAttributesFollowTheBuiltinsUsed) {
  auto constant = checked("surface s() { FB = 1; }");
  gl::AttributeSet none = required_attributes(*constant->program);
  EXPECT_FALSE(none.position || none.normal || none.texcoord);
  // texture() inside a user function: texture coordinates only.
  auto textured = checked("varying color t() { FB = texture(\"ramp\"); }\nsurface s() { FB = t(); }");
  gl::AttributeSet a = required_attributes(*textured->program);
  EXPECT_TRUE(a.texcoord);
  EXPECT_FALSE(a.position || a.normal);
  auto lit = checked("surface s() { FB = diffuse(); FB += ambient(); }");
  gl::AttributeSet b = required_attributes(*lit->program);
  EXPECT_TRUE(b.position && b.normal);
  EXPECT_FALSE(b.texcoord);
}

// Every seed shader renders. Texture names that are not built-ins get small files written here.
TEST(Interpreter, EveryCorpusShaderRenders) {
  std::filesystem::path folder = std::filesystem::temp_directory_path() / "mpshade_interpreter_corpus";
  std::filesystem::create_directories(folder);
  for (const char* name : {"noisebw.tx", "env", "park.env", "sun", "celtic", "silk", "photo", "steps", "coordinates",
                           "bump", "wood", "tex", "rot", "rock", "moss", "leaves"}) {
    image::Image texture(4, 4);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) texture.at(x, y) = {0.25f * static_cast<float>(x), 0.5f, 0.25f * y, 1};
    image::write_exr(texture, folder / (std::string(name) + ".exr"));
  }
  int rendered = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("corpus/shaders")) {
    std::string path = entry.path().string();
    if (entry.path().extension() != ".isl" && entry.path().extension() != ".islp") continue;
    SCOPED_TRACE(path);
    lang::FrontEndResult result = lang::parse_and_check(path, {});
    ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
    scene::Scene scene = scene_of(scene::GeometryKind::sphere, 16, 16);
    scene.lights = {scene::distant_light_toward({1, 1, 1}), scene::point_light_at({2, 2, 2})};
    scene::Light ambient;
    ambient.kind = scene::LightKind::ambient;
    scene.lights.push_back(ambient);
    if (path.find("bump.isl") != std::string::npos) scene.parameters = {{"b", "bump"}, {"tx", "wood"}};
    ObjectShaders surfaces{{&*result.program}};
    auto resolver = textures::texture_resolver(folder.string());
    if (is_light_shader_program(*result.program)) {
      // A light shader lights a diffuse surface as the scene's first (distant) light.
      auto surface = checked("surface lit() { FB = diffuse(); }");
      ObjectShaders lit{{&*surface->program}};
      Rendering image = interpret(scene, lit, ray_cast_samples(scene), resolver, {&*result.program});
      EXPECT_EQ(image.nan_pixels, 0);
      ++rendered;
      continue;
    }
    Rendering image = interpret(scene, surfaces, ray_cast_samples(scene), resolver);
    EXPECT_EQ(image.nan_pixels, 0);
    ++rendered;
  }
  EXPECT_EQ(rendered, 15);  // the 15 shader files of corpus/shaders, one of them a light shader (leaves)
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace mpshade::reference
