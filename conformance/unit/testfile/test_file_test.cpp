// The test-file reader and writer (core/testfile): every section read as documented in corpus/README.md,
// malformed files rejected with file:line:col, and the writer's text read back to the same test.
#include "core/testfile/test_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

namespace mpshade::testfile {
namespace {

using ::testing::HasSubstr;

constexpr const char* complete_test =
    "# A comment before the first section.\n"
    "[test]\n"
    "purpose: FB += 0.75 twice saturates at 1 in isl\n"
    "dialect: isl\n"
    "quick: yes\n"
    "\n"
    "[scene]\n"
    "size: 16x8\n"
    "geometry: sphere\n"
    "light: distant:0,0,1\n"
    "light: ambient:0.2,0.2,0.2\n"
    "param: k=0.5\n"
    "frame: 3\n"
    "\n"
    "[surface]\n"
    "surface s(uniform float k = 1) {\n"
    "  FB = k;\n"
    "}\n"
    "\n"
    "[light-shader at 1,2,3]\n"
    "pointlight p() { FB = 1; }\n"
    "\n"
    "[expect fp16 fp32]\n"
    "max-abs: 1e-4\n"
    "flip-mean: 0.001\n"
    "\n"
    "[expect rgba8]\n"
    "divergence: values are quantised to k/255\n"
    "stored-max-abs: 0.004\n"
    "non-finite: forbid\n";

TestFile parse_ok(const std::string& text) {
  auto result = parse_test_file("t.shader_test", text);
  if (const auto* failure = std::get_if<ReadFailure>(&result)) ADD_FAILURE() << failure->render();
  return result.index() == 0 ? std::get<TestFile>(result) : TestFile{};
}

std::string first_error(const std::string& text) {
  auto result = parse_test_file("t.shader_test", text);
  if (result.index() == 0) return "(accepted)";
  return std::get<ReadFailure>(result).errors.front();
}

TEST(TestFileReader, ReadsEverySection) {
  TestFile test = parse_ok(complete_test);
  EXPECT_EQ(test.purpose, "FB += 0.75 twice saturates at 1 in isl");
  EXPECT_EQ(test.dialect, "isl");
  EXPECT_TRUE(test.quick);
  EXPECT_EQ(test.size, "16x8");
  EXPECT_EQ(test.geometry, "sphere");
  EXPECT_EQ(test.lights, (std::vector<std::string>{"distant:0,0,1", "ambient:0.2,0.2,0.2"}));
  EXPECT_EQ(test.parameters, (std::vector<std::string>{"k=0.5"}));
  EXPECT_EQ(test.frame, 3);
  ASSERT_EQ(test.surfaces.size(), 1u);
  EXPECT_EQ(test.surfaces[0].source, "surface s(uniform float k = 1) {\n  FB = k;\n}\n");
  EXPECT_EQ(test.surfaces[0].first_line, 16);
  ASSERT_EQ(test.light_shaders.size(), 1u);
  ASSERT_TRUE(test.light_shaders[0].placement.has_value());
  EXPECT_EQ(test.light_shaders[0].placement->z, 3);

  const Expectation& fp32 = test.expectation(Precision::fp32);
  ASSERT_EQ(fp32.bounds.size(), 2u);
  EXPECT_EQ(fp32.bounds[0].metric, Metric::max_abs);
  EXPECT_EQ(fp32.bounds[0].limit, 1e-4);
  EXPECT_EQ(fp32.bounds[1].metric, Metric::flip_mean);
  EXPECT_FALSE(fp32.divergence.has_value());
  EXPECT_EQ(test.expectation(Precision::fp16).bounds.size(), 2u);
  const Expectation& rgba8 = test.expectation(Precision::rgba8);
  EXPECT_EQ(rgba8.divergence, "values are quantised to k/255");
  EXPECT_EQ(rgba8.non_finite, NonFiniteRule::forbid);
  EXPECT_EQ(rgba8.bounds.at(0).metric, Metric::stored_max_abs);
}

TEST(TestFileReader, SceneRequestNamesTheTestFileAndKeepsItsLineNumbers) {
  TestFile test = parse_ok(complete_test);
  scene::SceneRequest request = scene_request(test);
  EXPECT_EQ(request.scene.width, 16);
  EXPECT_EQ(request.scene.height, 8);
  EXPECT_EQ(request.scene.objects.at(0).geometry, scene::GeometryKind::sphere);
  EXPECT_EQ(request.scene.lights.size(), 2u);
  EXPECT_EQ(request.scene.frame, 3);
  const scene::ShaderSource& surface = request.scene.objects[0].surface_shaders.at(0);
  EXPECT_EQ(surface.name, "t.shader_test");
  EXPECT_EQ(surface.dialect, "isl");
  // Line 17 of the test file ("  FB = k;") is line 17 of the source the front end reads.
  std::string text = *surface.text;
  size_t line = 1;
  size_t at = text.find("  FB = k;");
  for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
  EXPECT_EQ(line, 17u);
  ASSERT_EQ(request.light_shaders.size(), 1u);
  EXPECT_EQ(request.light_shaders[0].placement->y, 2);
}

TEST(TestFileWriter, WritesTextThatReadsBackToTheSameTest) {
  TestFile test = parse_ok(complete_test);
  std::string written = format_test_file(test);
  TestFile again = parse_ok(written);
  EXPECT_EQ(format_test_file(again), written);
  EXPECT_EQ(again.purpose, test.purpose);
  EXPECT_EQ(again.surfaces.at(0).source, test.surfaces.at(0).source);
  EXPECT_EQ(again.lights, test.lights);
  EXPECT_EQ(again.expectation(Precision::rgba8).divergence, test.expectation(Precision::rgba8).divergence);
  // Equal expectations share one section.
  EXPECT_THAT(written, HasSubstr("[expect fp16 fp32]\nmax-abs: 1e-4\nflip-mean: 0.001\n"));
}

TEST(TestFileReader, MalformedFilesNameLineAndColumn) {
  std::string base = "[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nmax-abs: 0\n";
  EXPECT_EQ(first_error(base), "(accepted)");
  EXPECT_EQ(first_error("[test]\npurpose: p\nsize: 3x3\n"),
            "t.shader_test:3:1: error: unknown key 'size' in [test]; keys are purpose, dialect, quick, constant");
  EXPECT_THAT(first_error("[test]\npurpose: p\nconstant:\n"),
              HasSubstr("t.shader_test:3:10: error: 'constant' has no value"));
  EXPECT_THAT(first_error("[test]\npurpose: p\nconstant: a\n  constant: b\n"),
              HasSubstr("t.shader_test:4:3: error: 'constant' given twice"));
  EXPECT_EQ(first_error("[test]\npurpose: p\ndialect: glsl\n"),
            "t.shader_test:3:10: error: dialect 'glsl': expected isl or isl+");
  EXPECT_THAT(first_error("[test]\npurpose: p\n[scene]\nsize: 64\n"),
              HasSubstr("t.shader_test:4:7: error: size: expected WIDTHxHEIGHT"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[scene]\ngeometry: teapot\n"),
              HasSubstr("t.shader_test:4:11: error: geometry: unknown geometry 'teapot'"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[scene]\nlight: spot:1,2,3\n"),
              HasSubstr("t.shader_test:4:8: error: light:"));
  EXPECT_THAT(first_error("[tset]\n"), HasSubstr("t.shader_test:1:2: error: unknown section [tset]"));
  EXPECT_THAT(first_error("stray\n[test]\n"), HasSubstr("t.shader_test:1:1: error: text before the first section"));
  EXPECT_THAT(first_error(base + "[expect fp64]\nmax-abs: 1\n"),
              HasSubstr("t.shader_test:7:9: error: unknown precision 'fp64'"));
  EXPECT_THAT(first_error(base + "[expect fp32]\nmax-abs: 1\n"),
              HasSubstr("t.shader_test:7:2: error: a second expectation for fp32 (the first is at line 5)"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nmax-abs: -1\n"),
              HasSubstr("t.shader_test:6:10: error: max-abs '-1': expected a number"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nmaxabs: 1\n"),
              HasSubstr("t.shader_test:6:1: error: unknown key 'maxabs' in [expect]"));
  EXPECT_THAT(
      first_error("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nnon-finite: sometimes\n"),
      HasSubstr("t.shader_test:6:13: error: non-finite 'sometimes'"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect rgba8 fp16]\nmax-abs: 1\n"),
              HasSubstr("no expectation for fp32: add [expect fp32]"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\n"),
              HasSubstr("t.shader_test:5:1: error: [expect] for rgba8 states no bound"));
  EXPECT_THAT(first_error("[test]\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nmax-abs: 0\n"),
              HasSubstr("no 'purpose:' line"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[expect all]\nmax-abs: 0\n"), HasSubstr("no [surface] section"));
  EXPECT_THAT(first_error("[test]\npurpose: p\npurpose: q\n"),
              HasSubstr("t.shader_test:3:1: error: 'purpose' given twice"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[light-shader near 1,2,3]\ndistantlight d() { FB = 1; }\n"),
              HasSubstr("t.shader_test:3:2: error: expected [light-shader] or [light-shader at X,Y,Z]"));
  EXPECT_THAT(first_error("[test]\npurpose: p\n[surface]\n\n[expect all]\nmax-abs: 0\n"),
              HasSubstr("t.shader_test:3:2: error: [surface] section without ISL source"));
  EXPECT_THAT(first_error("[test\n"), HasSubstr("t.shader_test:1:6: error: section header without its closing ']'"));
}

// `constant: REASON` says why a test's reference is spatially trivial on purpose; it is kept verbatim and
// written back after the other [test] keys.
TEST(TestFileReader, ConstantKeyKeepsItsReasonAndRoundTrips) {
  std::string text =
      "[test]\npurpose: p\nconstant: a folded constant is the point of the test\n[surface]\n"
      "surface s() { FB = 1; }\n[expect all]\nmax-abs: 0\n";
  TestFile test = parse_ok(text);
  ASSERT_TRUE(test.constant.has_value());
  EXPECT_EQ(*test.constant, "a folded constant is the point of the test");
  EXPECT_THAT(format_test_file(test), HasSubstr("constant: a folded constant is the point of the test\n"));
  EXPECT_EQ(parse_ok(format_test_file(test)).constant, test.constant);
  EXPECT_FALSE(parse_ok("[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n[expect all]\nmax-abs: 0\n")
                   .constant.has_value());
}

// `passes:` gives each named target's exact pass count at the section's precisions (the published tests'
// shader-db counts); it is checked against the targets mpshade has, and written back.
TEST(TestFileReader, PassCountsPerTargetAreReadCheckedAndRoundTrip) {
  const std::string head = "[test]\npurpose: p\n[surface]\nsurface s() { FB = 1; }\n";
  TestFile test = parse_ok(head +
                           "[expect rgba8]\nmax-abs: 0\npasses: gl12 12, combiners 10\n[expect fp16 fp32]\n"
                           "max-abs: 0\npasses: glsl 1\n");
  const Expectation& rgba8 = test.expectation(Precision::rgba8);
  EXPECT_EQ(rgba8.passes, (std::map<std::string, int>{{"gl12", 12}, {"combiners", 10}}));
  EXPECT_EQ(rgba8.passes_line, 7);
  EXPECT_EQ(test.expectation(Precision::fp32).passes, (std::map<std::string, int>{{"glsl", 1}}));
  const TestFile again = parse_ok(format_test_file(test));
  EXPECT_EQ(again.expectation(Precision::rgba8).passes, rgba8.passes);
  EXPECT_EQ(again.expectation(Precision::fp16).passes, test.expectation(Precision::fp16).passes);
  EXPECT_THAT(first_error(head + "[expect all]\nmax-abs: 0\npasses: gl13 4\n"),
              HasSubstr("t.shader_test:7:9: error: passes: unknown target 'gl13'; targets are gl12, glsl, combiners"));
  EXPECT_THAT(first_error(head + "[expect all]\nmax-abs: 0\npasses: gl12 4, glsl\n"),
              HasSubstr("t.shader_test:7:17: error: passes 'glsl': expected a target and a pass count"));
  EXPECT_THAT(first_error(head + "[expect all]\nmax-abs: 0\npasses: gl12 0\n"), HasSubstr("pass count ≥ 1"));
  EXPECT_THAT(first_error(head + "[expect all]\nmax-abs: 0\npasses: gl12 3, gl12 4\n"),
              HasSubstr("t.shader_test:7:17: error: passes: target gl12 counted twice"));
}

TEST(TestFileReader, UnreadableFileIsAnErrorNamingIt) {
  auto result = read_test_file("/nonexistent/x.shader_test");
  ASSERT_EQ(result.index(), 1u);
  EXPECT_THAT(std::get<ReadFailure>(result).render(), HasSubstr("/nonexistent/x.shader_test: error: cannot read"));
}

}  // namespace
}  // namespace mpshade::testfile
