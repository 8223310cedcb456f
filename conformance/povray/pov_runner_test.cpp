// The POV-Ray runner: the image it returns, POV-Ray's message when a scene fails, a missing executable,
// the timeout, and that it leaves nothing behind in the temporary folder or the working directory.
#include "refrender/povray/pov_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

namespace mpshade::reference::povray {
namespace {

namespace fs = std::filesystem;

// An orthographic view of the square [-1, 1]² in which a polygon covers the left half with an
// unlit-looking colour: ambient 1 under ambient_light 1, so every covered pixel is exactly the pigment.
const char* const half_covered_scene = R"(#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light color rgb <1, 1, 1> }
background { color rgbt <0, 0, 0, 1> }
camera { orthographic location <0, 0, 3> direction <0, 0, -1> right <2, 0, 0> up <0, 2, 0> }
polygon { 4, <-1, -1, 0>, <0, -1, 0>, <0, 1, 0>, <-1, 1, 0>
  pigment { color rgb <0.25, 0.5, 0.75> } finish { ambient 1 diffuse 0 } }
)";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string error_of(const PovRenderRequest& request) {
  try {
    render_with_povray(request);
  } catch (const PovRayError& error) {
    return error.what();
  }
  return "(no error)";
}

std::set<std::string> listing(const fs::path& folder) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename());
  return names;
}

TEST(PovRunner, ArgumentsAreTheFixedHeadlessOptions) {
  std::vector<std::string> arguments = povray_arguments(32, 16);
  for (const char* expected : {"+Iscene.pov", "+Oimage.exr", "+FE", "+UA", "+W32", "+H16", "-A", "-D", "-P"})
    EXPECT_NE(std::find(arguments.begin(), arguments.end(), expected), arguments.end()) << expected;
}

TEST(PovRunner, ReturnsTheImageWithCoverageInAlpha) {
  PovRenderRequest request;
  request.scene_text = half_covered_scene;
  request.width = 8;
  request.height = 4;
  PovRendering result = render_with_povray(request);
  ASSERT_EQ(result.image.width(), 8);
  ASSERT_EQ(result.image.height(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      const image::Rgba& p = result.image.at(x, y);
      if (x < 4) {  // 0.25, 0.5, 0.75 and 1 are exact in POV-Ray's half-float output
        EXPECT_EQ(p, (image::Rgba{0.25f, 0.5f, 0.75f, 1.0f})) << x << ", " << y;
      } else {
        EXPECT_EQ(p.a, 0.0f) << x << ", " << y;
      }
    }
  EXPECT_GT(result.seconds, 0);
}

TEST(PovRunner, ParseErrorCarriesPovRaysMessage) {
  PovRenderRequest request;
  request.scene_text =
      "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nsphere { 0, 1 pigment { rgb nonsense } }\n";
  std::string error = error_of(request);
  EXPECT_TRUE(contains(error, "exited with status")) << error;
  EXPECT_TRUE(contains(error, "File 'scene.pov' line 3: Parse Error")) << error;
  EXPECT_TRUE(contains(error, "nonsense")) << error;
}

TEST(PovRunner, MissingExecutableSaysHowToInstallIt) {
  PovRenderRequest request;
  request.scene_text = half_covered_scene;
  request.executable = "mpshade-no-such-povray";
  std::string error = error_of(request);
  EXPECT_TRUE(contains(error, "cannot run 'mpshade-no-such-povray'")) << error;
  EXPECT_TRUE(contains(error, "ci/setup")) << error;
}

TEST(PovRunner, MissingInputFileIsNamed) {
  PovRenderRequest request;
  request.scene_text = half_covered_scene;
  request.input_files = {"/nonexistent/mpshade/bricks.exr"};
  std::string error = error_of(request);
  EXPECT_TRUE(contains(error, "/nonexistent/mpshade/bricks.exr")) << error;
}

TEST(PovRunner, RunawaySceneIsKilledAtTheTimeout) {
  PovRenderRequest request;
  // The parser loops (POV-Ray's scene language has loops) long after the timeout.
  request.scene_text = "#version 3.7;\n#declare I = 0;\n#while (I < 1e12)\n  #declare I = I + 1;\n#end\n";
  request.timeout = std::chrono::milliseconds(400);
  auto start = std::chrono::steady_clock::now();
  std::string error = error_of(request);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(contains(error, "did not finish within 400 ms")) << error;
  EXPECT_LT(seconds, 10);
}

TEST(PovRunner, LeavesNothingBehind) {
  // Every run's folder is made under TMPDIR; this case points TMPDIR at a
  // fresh folder, so that whatever a run leaves there is visible.
  fs::path tmpdir = fs::path(::testing::TempDir()) / ("mpshade-povray-runner-" + std::to_string(getpid()));
  fs::create_directories(tmpdir);
  // The suite runs in one process: the next case must find TMPDIR as it was.
  struct RestoreTmpdir {
    std::optional<std::string> saved;
    ~RestoreTmpdir() {
      if (saved) {
        setenv("TMPDIR", saved->c_str(), 1);
      } else {
        unsetenv("TMPDIR");
      }
    }
  } restore{std::getenv("TMPDIR") ? std::optional<std::string>(std::getenv("TMPDIR")) : std::nullopt};
  ASSERT_EQ(setenv("TMPDIR", tmpdir.c_str(), 1), 0);
  std::set<std::string> working_directory_before = listing(fs::current_path());
  PovRenderRequest request;
  request.scene_text = half_covered_scene;
  render_with_povray(request);
  request.scene_text = "#version 3.7;\nsphere { 0, 1 pigment { rgb nonsense } }\n";
  error_of(request);
  EXPECT_TRUE(listing(tmpdir).empty());
  EXPECT_EQ(listing(fs::current_path()), working_directory_before);
  fs::remove_all(tmpdir);
}

}  // namespace
}  // namespace mpshade::reference::povray
