// The reference's texture sampling follows OpenGL: hand-derived cases, then llvmpipe itself as a
// second, independent implementation of the same rules.
#include "refrender/texture_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gl_api.h"
#include "core/gl/internal_program.h"
#include "core/gl/render_target.h"
#include "core/gl/texture_object.h"

namespace mpshade::reference {
namespace {

using scene::TextureFilter;
using scene::TextureWrap;

TEST(TextureSampling, RampGivesSAtEveryPixelCentreOfAnyWidthUpTo4096) {
  scene::TextureImage ramp = *scene::builtin_texture("ramp");
  for (int width : {1, 3, 64, 1000, 4096})
    for (int x = 0; x < width; x += std::max(1, width / 17)) {
      double s = (x + 0.5) / width;
      EXPECT_NEAR(sample_texture(ramp, s, 0.5)[0], s, 1e-12) << "width " << width << " x " << x;
    }
}

TEST(TextureSampling, NearestPicksTheTexelContainingTheCoordinate) {
  scene::TextureImage checker = *scene::builtin_texture("checker");
  // s = 9/64 lies in texel 9 (square 1): white; s = 7.99/64 in texel 7: black.
  EXPECT_EQ(sample_texture(checker, 9.0 / 64, 0.01, TextureFilter::nearest, TextureWrap::repeat)[0], 1);
  EXPECT_EQ(sample_texture(checker, 7.99 / 64, 0.01, TextureFilter::nearest, TextureWrap::repeat)[0], 0);
  // Repeat: s = 1 + 9/64 is s = 9/64 again; clamp: s = 1.5 is the last texel (63: square 7, white).
  EXPECT_EQ(sample_texture(checker, 1 + 9.0 / 64, 0.01, TextureFilter::nearest, TextureWrap::repeat)[0], 1);
  EXPECT_EQ(sample_texture(checker, 1.5, 0.01, TextureFilter::nearest, TextureWrap::clamp_to_edge)[0], 1);
  EXPECT_EQ(sample_texture(checker, -0.5, 0.01, TextureFilter::nearest, TextureWrap::clamp_to_edge)[0], 0);
}

TEST(TextureSampling, LinearBlendsNeighboursAndWrapsAtTheEdge) {
  scene::TextureImage checker = *scene::builtin_texture("checker");
  // At s = 8/64 (the boundary between texels 7 and 8) u − ½ = 7.5: half texel 7 (0), half texel 8 (1).
  double t = 0.5 / 64;  // row 0's centre: no vertical blend
  EXPECT_DOUBLE_EQ(sample_texture(checker, 8.0 / 64, t, TextureFilter::linear, TextureWrap::repeat)[0], 0.5);
  // A quarter of the way from texel 7's centre to texel 8's: 0.25.
  EXPECT_DOUBLE_EQ(sample_texture(checker, 7.75 / 64, t, TextureFilter::linear, TextureWrap::repeat)[0], 0.25);
  // At s = 0 repeat blends texel 63 (1) and texel 0 (0) equally; clamp gives texel 0 alone.
  EXPECT_DOUBLE_EQ(sample_texture(checker, 0, t, TextureFilter::linear, TextureWrap::repeat)[0], 0.5);
  EXPECT_DOUBLE_EQ(sample_texture(checker, 0, t, TextureFilter::linear, TextureWrap::clamp_to_edge)[0], 0);
}

TEST(TextureSampling, NonFiniteCoordinatesGiveATexelNotACrash) {
  scene::TextureImage noise = *scene::builtin_texture("noise");
  for (double s : {double(NAN), double(INFINITY), -double(INFINITY), 1e300}) {
    Colour c = sample_texture(noise, s, 0.5);
    EXPECT_TRUE(std::isfinite(c[0]));
  }
}

// llvmpipe samples each texture at pixel centres of a 64 × 64 image with the coordinates
// (s, t) = scale · ((x + 0.5)/64, (y + 0.5)/64) + offset, computed in the fragment shader from
// gl_FragCoord so no interpolation error enters; the result is compared with sample_texture.
struct SamplingCase {
  std::string texture;
  TextureFilter filter;
  TextureWrap wrap;
  double scale;
  double offset;
};

void PrintTo(const SamplingCase& c, std::ostream* out) {
  *out << c.texture << " scale " << c.scale << " offset " << c.offset;
}

class SamplingAgreesWithLlvmpipe : public ::testing::TestWithParam<SamplingCase> {};

TEST_P(SamplingAgreesWithLlvmpipe, AtEveryPixel) {
  testing::gl_context();
  const SamplingCase& c = GetParam();
  scene::TextureImage image = *scene::builtin_texture(c.texture);
  image.filter = c.filter;
  image.wrap = c.wrap;
  gl::TextureObject texture(image);
  gl::RenderTarget target(Precision::fp32, 64, 64);
  gl::InternalProgram program(
      "sampling-test", testing::full_screen_vertex_source,
      "#version 450 core\nuniform sampler2D image;\nuniform float scale;\nuniform float offset;\n"
      "out vec4 colour;\nvoid main() { vec2 st = gl_FragCoord.xy / 64.0 * scale + offset;\n"
      "  colour = texture(image, st); }\n");
  target.bind();
  program.use();
  texture.bind(0);
  glUniform1i(program.uniform("image"), 0);
  glUniform1f(program.uniform("scale"), static_cast<float>(c.scale));
  glUniform1f(program.uniform("offset"), static_cast<float>(c.offset));
  testing::draw_full_screen();
  glUseProgram(0);
  std::vector<gl::Rgba> pixels = target.read_pixels();

  double worst = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      // The shader's coordinates, rounded to binary32 as the GPU computes them.
      float s = static_cast<float>(static_cast<float>(x + 0.5) / 64.0f * static_cast<float>(c.scale) +
                                   static_cast<float>(c.offset));
      float t = static_cast<float>(static_cast<float>(y + 0.5) / 64.0f * static_cast<float>(c.scale) +
                                   static_cast<float>(c.offset));
      Colour expected = sample_texture(image, s, t);
      const gl::Rgba& got = pixels[static_cast<size_t>(y) * 64 + static_cast<size_t>(x)];
      worst = std::max({worst, std::abs(got.r - expected[0]), std::abs(got.g - expected[1]),
                        std::abs(got.b - expected[2]), std::abs(got.a - expected[3])});
    }
  char worst_text[32];
  std::snprintf(worst_text, sizeof worst_text, "%.3g", worst);
  RecordProperty("worst_abs_difference", worst_text);
  // llvmpipe filters binary32 textures with binary32 weights: measured worst 9e-8 (sky), i.e. within a
  // few binary32 ulps of 1; the bound leaves a factor of ten.
  EXPECT_LT(worst, 1e-6) << c.texture;
}

INSTANTIATE_TEST_SUITE_P(
    Textures, SamplingAgreesWithLlvmpipe,
    ::testing::Values(SamplingCase{"ramp", TextureFilter::linear, TextureWrap::clamp_to_edge, 1, 0},
                      SamplingCase{"checker", TextureFilter::nearest, TextureWrap::repeat, 3.1, 0.013},
                      SamplingCase{"checker", TextureFilter::linear, TextureWrap::repeat, 3.1, 0.013},
                      SamplingCase{"noise", TextureFilter::linear, TextureWrap::repeat, 1.7, -0.4},
                      SamplingCase{"bricks", TextureFilter::linear, TextureWrap::clamp_to_edge, 1.5, -0.25},
                      SamplingCase{"sky", TextureFilter::linear, TextureWrap::clamp_to_edge, 1, 0}),
    [](const ::testing::TestParamInfo<SamplingCase>& info) {
      const SamplingCase& c = info.param;
      return c.texture + (c.filter == TextureFilter::linear ? "_linear" : "_nearest") +
             (c.wrap == TextureWrap::repeat ? "_repeat" : "_clamp");
    });

}  // namespace
}  // namespace mpshade::reference
