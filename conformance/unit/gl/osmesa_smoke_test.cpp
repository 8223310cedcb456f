// OSMesa smoke test: the GL the executor relies on exists and behaves as the precision semantics say.
//
// Expected values are worked out by hand from the formats' definitions: rgba8 stores round(255·clamp(v))/255,
// binary16 and binary32 store 0.75, 1.5, 2.25 and -0.5 exactly.
#include <gtest/gtest.h>

#include <string>

#include "conformance/support/gl_test_environment.h"
#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"
#include "core/gl/render_target.h"

namespace mpshade {
namespace {

using testing::gl_context;

void draw_full_screen_quad(float value) {
  glBegin(GL_TRIANGLE_STRIP);
  glColor4f(value, value, value, value);
  glVertex2f(-1, -1);
  glVertex2f(1, -1);
  glVertex2f(-1, 1);
  glVertex2f(1, 1);
  glEnd();
}

class OsmesaSmoke : public ::testing::TestWithParam<Precision> {
 protected:
  void SetUp() override {
    gl_context();
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
  }
  void TearDown() override { glDisable(GL_BLEND); }
};

TEST(OsmesaContext, IsOpenGL45CompatibilityProfile) {
  const gl::ContextInfo& info = gl_context().info();
  EXPECT_NE(info.version.find("4.5"), std::string::npos) << info.version;
  EXPECT_NE(info.version.find("Compatibility Profile"), std::string::npos) << info.version;
  EXPECT_GE(info.max_texture_size, 1024);
}

TEST(OsmesaContext, SecondContextInOneProcessIsRefused) {
  gl_context();
  EXPECT_THROW(gl::OffscreenContext second, gl::GlError);
}

TEST_P(OsmesaSmoke, FramebufferIsCompleteWithEightStencilBits) {
  gl::RenderTarget target(GetParam(), 16, 8);
  EXPECT_EQ(target.width(), 16);
  EXPECT_EQ(target.height(), 8);
  EXPECT_EQ(target.stencil_bits(), 8);
}

TEST_P(OsmesaSmoke, AdditiveBlending) {
  gl::RenderTarget target(GetParam(), 4, 4);
  target.bind();
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE);
  draw_full_screen_quad(0.75f);
  draw_full_screen_quad(0.75f);
  gl::check_gl_errors("additive blending");
  // 0.75 + 0.75 = 1.5, exact in binary16 and binary32; rgba8 saturates at 255/255.
  float expected = GetParam() == Precision::rgba8 ? 1.0f : 1.5f;
  for (const gl::Rgba& pixel : target.read_pixels()) {
    ASSERT_EQ(pixel.r, expected);
    ASSERT_EQ(pixel.a, expected);
  }
}

TEST_P(OsmesaSmoke, MultiplicativeBlending) {
  gl::RenderTarget target(GetParam(), 4, 4);
  target.bind();
  glClearColor(3, 3, 3, 3);  // float formats keep 3; rgba8 stores 1
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_DST_COLOR, GL_ZERO);  // FB = FB * source
  draw_full_screen_quad(0.75f);
  gl::check_gl_errors("multiplicative blending");
  // Float: 3 · 0.75 = 2.25 exactly, above 1 and kept. rgba8: 1 · round(0.75·255)/255 = 191/255.
  float expected = GetParam() == Precision::rgba8 ? 191.0f / 255.0f : 2.25f;
  gl::Rgba pixel = target.read_pixel(2, 1);
  EXPECT_FLOAT_EQ(pixel.r, expected);
  EXPECT_FLOAT_EQ(pixel.g, expected);
}

TEST_P(OsmesaSmoke, ValuesOutsideUnitRangeKeptByFloatClampedByRgba8) {
  gl::RenderTarget target(GetParam(), 2, 2);
  target.bind();
  draw_full_screen_quad(2.0f);
  float above = target.read_pixel(0, 0).r;
  draw_full_screen_quad(-0.5f);
  float below = target.read_pixel(1, 1).r;
  if (precision_is_float(GetParam())) {
    EXPECT_EQ(above, 2.0f);
    EXPECT_EQ(below, -0.5f);
  } else {
    EXPECT_EQ(above, 1.0f);
    EXPECT_EQ(below, 0.0f);
  }
}

TEST_F(OsmesaSmoke, Rgba8QuantisesToMultiplesOf1Over255) {
  gl::RenderTarget target(Precision::rgba8, 1, 1);
  target.bind();
  draw_full_screen_quad(0.3f);  // 0.3·255 = 76.5 is a tie; 0.31·255 = 79.05 is not
  draw_full_screen_quad(0.31f);
  EXPECT_FLOAT_EQ(target.read_pixel(0, 0).r, 79.0f / 255.0f);
}

INSTANTIATE_TEST_SUITE_P(AllPrecisions, OsmesaSmoke,
                         ::testing::Values(Precision::rgba8, Precision::fp16, Precision::fp32),
                         [](const ::testing::TestParamInfo<Precision>& info) {
                           return std::string(precision_name(info.param));
                         });

}  // namespace
}  // namespace mpshade
