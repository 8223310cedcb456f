// Golden files: `mpshade compile` output (pass::format_pass_program at fp32) of the seed paper's Figure 2
// marble shader, the Figure 3 shaders and the specification's example, pinned in golden/*.passes. Each
// golden file was read pass by pass before it was checked in (golden/README.md says why each is right).
// A change in the output fails here; after a deliberate change, regenerate with
//   MPSHADE_UPDATE_GOLDEN=1 ctest --preset default -R Golden
// and read the diff. Also: every isl shader of the corpus compiles at every precision.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/ir/lower_ast.h"
#include "core/lang/frontend.h"
#include "core/pass/pass_text.h"
#include "core/select/gl12.h"

namespace mpshade::select {
namespace {

// Compiles a corpus file as `mpshade compile FILE --precision P` does (no scene: frame 0, no lights).
std::string compile_file(const std::string& path, Precision precision, std::string& errors) {
  lang::FrontEndResult front_end = lang::parse_and_check(path, {});
  if (!front_end.ok()) {
    errors = front_end.diagnostics->render_all();
    return {};
  }
  std::optional<ir::LoweredShader> lowered =
      ir::lower_shader(*front_end.program, *front_end.sources, {}, *front_end.diagnostics);
  if (!lowered) {
    errors = front_end.diagnostics->render_all();
    return {};
  }
  try {
    return pass::format_pass_program(select_gl12(lowered->shader, {precision, CostModel::passes}).program);
  } catch (const SelectionError& error) {
    errors = error.what();
    return {};
  }
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class Golden : public ::testing::TestWithParam<const char*> {};

TEST_P(Golden, CompileOutputIsUnchanged) {
  std::filesystem::path shader = GetParam();
  std::filesystem::path golden =
      std::filesystem::path("conformance/unit/select/golden") / (shader.stem().string() + ".passes");
  std::string errors;
  std::string output = compile_file(shader.string(), Precision::fp32, errors);
  ASSERT_FALSE(output.empty()) << errors;
  if (std::getenv("MPSHADE_UPDATE_GOLDEN")) {
    std::ofstream(golden) << output;
    GTEST_SKIP() << "rewrote " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden)) << "no golden file " << golden << "; output:\n" << output;
  EXPECT_EQ(output, read_text(golden)) << "the compile output of " << shader << " changed";
}

INSTANTIATE_TEST_SUITE_P(PaperShaders, Golden,
                         ::testing::Values("corpus/shaders/paper/marble.isl", "corpus/shaders/paper/celtic.isl",
                                           "corpus/shaders/paper/bump.isl", "corpus/shaders/paper/shiprockrot.isl",
                                           "corpus/shaders/paper/toon.isl", "corpus/shaders/paper/leaves.isl",
                                           "corpus/shaders/spec/shadertest.isl"),
                         [](const auto& info) { return std::filesystem::path(info.param).stem().string(); });

TEST(Corpus, EveryIslShaderCompilesAtEveryPrecision) {
  int compiled = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("corpus/shaders")) {
    if (entry.path().extension() != ".isl") continue;
    for (Precision precision : all_precisions) {
      std::string errors;
      EXPECT_FALSE(compile_file(entry.path().string(), precision, errors).empty())
          << entry.path() << " at " << precision << ":\n"
          << errors;
    }
    ++compiled;
  }
  EXPECT_GE(compiled, 8);
}

TEST(Corpus, IslPlusShadersCompileOrSayWhatGl12DoesNotLower) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator("corpus/shaders")) {
    if (entry.path().extension() != ".islp") continue;
    std::string errors;
    std::string output = compile_file(entry.path().string(), Precision::fp32, errors);
    if (output.empty()) {
      EXPECT_NE(errors.find(entry.path().filename().string() + ":"), std::string::npos) << errors;
      EXPECT_NE(errors.find("error:"), std::string::npos) << errors;
    }
  }
}

}  // namespace
}  // namespace mpshade::select
