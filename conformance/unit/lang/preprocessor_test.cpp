// The preprocessor: macro expansion, include search order, include depth, and how a diagnostic inside
// an included file is rendered with its include chain.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "conformance/unit/lang/test_support.h"

namespace mpshade::lang {
namespace {

class TempFolder {
 public:
  TempFolder() {
    path_ = std::filesystem::temp_directory_path() /
            ("mpshade_lang_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    std::filesystem::path file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST(Preprocessor, ObjectMacrosExpandAtTheirUse) {
  FrontEndResult result = testing::run(
      "#define HALF 0.5\n"
      "#define GREY color(HALF, HALF, HALF, 1)\n"
      "surface s() { FB = GREY; }\n");
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

TEST(Preprocessor, DiagnosticInMacroPointsAtTheUse) {
  FrontEndResult result = testing::run("#define BAD nothing_here\nsurface s() { FB = BAD; }\n");
  EXPECT_EQ(testing::compact(result),
            std::vector<std::string>{"test.isl:2:20: error: use of undeclared identifier 'nothing_here'"});
}

TEST(Preprocessor, MacroExpansionDepthIsBounded) {
  std::string text;
  for (int i = 0; i < 80; ++i) text += "#define M" + std::to_string(i) + " M" + std::to_string(i + 1) + "\n";
  text += "surface s() { FB = M0; }\n";
  FrontEndResult result = testing::run(text);
  ASSERT_FALSE(testing::messages(result).empty());
  EXPECT_EQ(testing::messages(result).front(), "macro expansion nested too deeply");
}

TEST(Preprocessor, SelfReferentialMacroDoesNotLoop) {
  FrontEndResult result = testing::run("#define X X\nsurface s() { FB = X; }\n");
  EXPECT_EQ(testing::messages(result), std::vector<std::string>{"use of undeclared identifier 'X'"});
}

TEST(Preprocessor, ErrorInIncludedFileShowsTheIncludeChain) {
  TempFolder folder;
  folder.write("inner.h", "uniform float broken = \"text\";\n");
  folder.write("outer.h", "// outer\n#include \"inner.h\"\n");
  std::string main = folder.write("main.isl", "#include \"outer.h\"\nsurface s() { FB = 1; }\n");
  FrontEndResult result = parse_and_check(main, {});
  std::string expected = "In file included from " + folder.path() + "/outer.h:2,\n" + "                 from " + main +
                         ":1:\n" + folder.path() +
                         "/inner.h:1:24: error: the initial value of 'broken' must be a float, not a string (uniform "
                         "string)\n"
                         " uniform float broken = \"text\";\n"
                         " " +
                         std::string(23, ' ') + "^" + std::string(5, '~') + "\n";  // "text" is 6 bytes
  EXPECT_EQ(result.diagnostics->render_all(), expected);
}

TEST(Preprocessor, QuotedIncludeSearchesTheIncludingFolderFirstThenDashI) {
  TempFolder folder;
  folder.write("lib/values.h", "uniform float which = 2;\n");
  folder.write("src/values.h", "uniform float which = 1;\n");
  folder.write("other/only_here.h", "uniform float extra = 3;\n");
  std::string main = folder.write("src/main.isl",
                                  "#include \"values.h\"\n#include \"only_here.h\"\n"
                                  "surface s() { FB = which + extra; }\n");
  FrontEndOptions options;
  options.preprocess.include_directories = {folder.path() + "/lib", folder.path() + "/other"};
  FrontEndResult result = parse_and_check(main, options);
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  // "which" came from src/values.h (the including folder), so the folded sum is 1 + 3.
  bool found = false;
  for (const auto& [expr, value] : result.folded->values) {
    if (expr->kind == ast::NodeKind::Binary) {
      EXPECT_EQ(value.scalar(), 4);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(Preprocessor, IncludeDepthIsBounded) {
  TempFolder folder;
  for (int i = 0; i < 70; ++i) {
    folder.write("h" + std::to_string(i) + ".h", "#include \"h" + std::to_string(i + 1) + ".h\"\n");
  }
  folder.write("h70.h", "\n");
  std::string main = folder.write("main.isl", "#include \"h0.h\"\nsurface s() { FB = 1; }\n");
  FrontEndResult result = parse_and_check(main, {});
  EXPECT_EQ(testing::messages(result), std::vector<std::string>{"#include nested too deeply (more than 64 levels)"});
}

TEST(Preprocessor, AngleIncludeSearchesOnlyDashI) {
  TempFolder folder;
  folder.write("here.h", "uniform float v = 1;\n");
  std::string main = folder.write("main.isl", "#include <here.h>\nsurface s() { FB = v; }\n");
  FrontEndResult without = parse_and_check(main, {});
  EXPECT_EQ(testing::messages(without), (std::vector<std::string>{"'here.h' file not found (searched: nothing)",
                                                                  "use of undeclared identifier 'v'"}));
  FrontEndOptions options;
  options.preprocess.include_directories = {folder.path()};
  EXPECT_TRUE(parse_and_check(main, options).ok());
}

TEST(Preprocessor, UnreadableMainFileIsADiagnostic) {
  FrontEndResult result = parse_and_check("/nonexistent/shader.isl", {});
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(testing::messages(result),
            std::vector<std::string>{"cannot read '/nonexistent/shader.isl': No such file or directory"});
}

}  // namespace
}  // namespace mpshade::lang
