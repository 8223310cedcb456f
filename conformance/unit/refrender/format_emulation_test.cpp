// The CPU emulation of framebuffer stores agrees with llvmpipe value by value, at every precision.
#include "refrender/format_emulation.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gl_api.h"
#include "core/gl/internal_program.h"
#include "core/gl/render_target.h"

namespace mpshade::reference {
namespace {

TEST(FormatEmulation, Binary16RoundsTowardZeroByHand) {
  EXPECT_EQ(binary16_toward_zero(1.000732421875f), 1.0);         // ¾ ulp above 1 truncates to 1
  EXPECT_EQ(binary16_toward_zero(1.0009765625f), 1.0009765625);  // exactly representable
  EXPECT_EQ(binary16_toward_zero(-1.000732421875f), -1.0);       // toward zero for negatives too
  EXPECT_EQ(binary16_toward_zero(70000.0f), 65504.0);            // saturates
  EXPECT_EQ(binary16_toward_zero(-1e9f), -65504.0);
  EXPECT_EQ(binary16_toward_zero(1e-6f), 16 * std::ldexp(1.0, -24));  // subnormal, truncated
  EXPECT_EQ(binary16_toward_zero(5e-8f), 0.0);                        // below the smallest subnormal
  EXPECT_TRUE(std::isinf(binary16_toward_zero(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(binary16_toward_zero(std::numeric_limits<float>::quiet_NaN())));
}

TEST(FormatEmulation, Unorm8ClampsAndRoundsByHand) {
  EXPECT_EQ(unorm8_store(0.5f), 128.0 / 255);  // the only exact tie in binary32 rounds up
  EXPECT_EQ(unorm8_store(0.31f), 79.0 / 255);  // 79.05
  EXPECT_EQ(unorm8_store(-3.0f), 0.0);
  EXPECT_EQ(unorm8_store(7.0f), 1.0);
  EXPECT_EQ(unorm8_store(std::numeric_limits<float>::quiet_NaN()), 0.0);
  EXPECT_EQ(unorm8_store(std::numeric_limits<float>::infinity()), 1.0);
}

// Writes 64 × 64 values through texelFetch of a binary32 texture (exact: no filtering, no interpolation)
// into a framebuffer of each precision and compares the read-back with the emulation.
class StoreAgreesWithLlvmpipe : public ::testing::TestWithParam<Precision> {};

TEST_P(StoreAgreesWithLlvmpipe, ForRandomAndSpecialValues) {
  testing::gl_context();
  constexpr size_t size = 64;
  std::vector<float> values;
  const float specials[] = {0.0f,
                            -0.0f,
                            1.0f,
                            0.5f,
                            65504.0f,
                            65519.0f,
                            65520.0f,
                            1e-8f,
                            6.1e-5f,
                            1e-40f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            254.5f / 255,
                            0.00196078f};
  for (float v : specials) values.push_back(v);
  std::mt19937 random(12345);
  std::uniform_real_distribution<float> unit(-0.25f, 1.25f);
  std::uniform_real_distribution<float> exponent(-30.0f, 20.0f);
  while (values.size() < size * size) {
    values.push_back(unit(random));
    float e = exponent(random);
    values.push_back((values.size() % 3 == 0 ? -1.0f : 1.0f) * std::exp2(e));
  }
  values.resize(size * size);

  std::vector<float> rgba;
  for (float v : values) rgba.insert(rgba.end(), {v, v, v, v});
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, static_cast<int>(size), static_cast<int>(size), 0, GL_RGBA, GL_FLOAT,
               rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // no mipmaps: keep it complete
  gl::InternalProgram program("store-test", testing::full_screen_vertex_source,
                              "#version 450 core\nuniform sampler2D values;\nout vec4 colour;\n"
                              "void main() { colour = texelFetch(values, ivec2(gl_FragCoord.xy), 0); }\n");
  gl::RenderTarget target(GetParam(), static_cast<int>(size), static_cast<int>(size));
  target.bind();
  program.use();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);  // RenderTarget's constructor left unit 0 unbound
  glUniform1i(program.uniform("values"), 0);
  testing::draw_full_screen();
  glUseProgram(0);
  glDeleteTextures(1, &texture);
  std::vector<gl::Rgba> pixels = target.read_pixels();

  int mismatches = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    double expected = emulate_framebuffer_store(GetParam(), values[i]);
    double got = pixels[i].r;
    bool same = (std::isnan(expected) && std::isnan(got)) || expected == got ||
                // rgba8: compare the stored level k. llvmpipe reads k back as a binary32 value up to one
                // ulp away from k/255 (e.g. 254 → 0.99607849, not the nearest 0.99607843).
                (GetParam() == Precision::rgba8 && std::lround(expected * 255) == std::lround(got * 255) &&
                 std::abs(got - expected) < 1e-7);
    if (!same && ++mismatches <= 10)
      ADD_FAILURE() << "value " << values[i] << " (bits 0x" << std::hex << std::bit_cast<unsigned>(values[i])
                    << std::dec << "): driver stored " << got << ", emulation says " << expected;
  }
  EXPECT_EQ(mismatches, 0);
}

INSTANTIATE_TEST_SUITE_P(AllPrecisions, StoreAgreesWithLlvmpipe,
                         ::testing::Values(Precision::rgba8, Precision::fp16, Precision::fp32),
                         [](const ::testing::TestParamInfo<Precision>& info) {
                           return std::string(precision_name(info.param));
                         });

}  // namespace
}  // namespace mpshade::reference
