// Pins what llvmpipe's framebuffer formats do with extreme values, as measured by core/gl/format_probe.
//
// These are facts about the driver that the pass simulator's format emulation and the extremes corpus
// rely on. If a Mesa update changes one, this test fails and docs/ARCHITECTURE.md ("Precision
// semantics") and the simulator must be updated together.
#include "core/gl/format_probe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/support/gl_test_environment.h"

namespace mpshade {
namespace {

float probe(Precision precision, const std::string& prefix) {
  testing::gl_context();
  for (const gl::ProbeResult& result : gl::probe_format(precision)) {
    if (result.probe.name.rfind(prefix, 0) == 0) return result.read_back;
  }
  ADD_FAILURE() << "no probe case starts with " << prefix;
  return 0;
}

TEST(FormatProbe, Rgba8ClampsAndQuantises) {
  EXPECT_FLOAT_EQ(probe(Precision::rgba8, "0.5 "), 128.0f / 255.0f);  // 127.5 rounds up on llvmpipe
  EXPECT_EQ(probe(Precision::rgba8, "2.0 "), 1.0f);
  EXPECT_EQ(probe(Precision::rgba8, "-0.5 "), 0.0f);
  EXPECT_EQ(probe(Precision::rgba8, "70000 "), 1.0f);
}

TEST(FormatProbe, Fp16SaturatesOverflowTo65504) {
  EXPECT_EQ(probe(Precision::fp16, "70000 "), 65504.0f);
  EXPECT_EQ(probe(Precision::fp16, "60000 + 60000"), 65504.0f);
}

// llvmpipe converts binary32 to binary16 by rounding toward zero, measured three ways: a value 3/4 of
// an ulp above 1 becomes 1 (nearest would give 1 + 2^-10); 1e-6, between the subnormals 16·2^-24 and
// 17·2^-24 and nearer 17, becomes 16·2^-24; and finite overflow saturates at 65504 (above), while an
// infinity written as such stays infinite. Round-toward-zero explains all of them at once.
TEST(FormatProbe, Fp16RoundsTowardZero) {
  EXPECT_EQ(probe(Precision::fp16, "1 + 3/4 binary16 ulp"), 1.0f);
  EXPECT_EQ(probe(Precision::fp16, "1e-6 "), 16.0f * std::ldexp(1.0f, -24));
  EXPECT_EQ(probe(Precision::fp16, "+inf"), INFINITY);
  EXPECT_TRUE(std::isnan(probe(Precision::fp16, "NaN")));
}

// A binary32 subnormal written with flat shading is stored as it is (smooth interpolation of the same
// value flushed it to 0 in an earlier measurement: interpolation, not the format, loses subnormals).
TEST(FormatProbe, Fp32KeepsSubnormals) { EXPECT_EQ(probe(Precision::fp32, "1e-40 "), 1e-40f); }

TEST(FormatProbe, Fp32KeepsLargeValues) {
  EXPECT_EQ(probe(Precision::fp32, "70000 "), 70000.0f);
  EXPECT_EQ(probe(Precision::fp32, "60000 + 60000"), 120000.0f);
  EXPECT_EQ(probe(Precision::fp32, "1 + 3/4 binary16 ulp"), 1.000732421875f);
  EXPECT_EQ(probe(Precision::fp32, "+inf"), INFINITY);
  EXPECT_TRUE(std::isnan(probe(Precision::fp32, "NaN")));
}

}  // namespace
}  // namespace mpshade
