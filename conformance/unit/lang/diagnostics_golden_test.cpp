// Golden diagnostics: each file in diagnostics/ lists, in "// EXPECT: file:line:col: severity: message"
// comments, exactly the diagnostics (and notes) the front end must report for it, in order. The
// expectations were written from the specification and the documented messages, not pasted from a run.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "conformance/unit/lang/test_support.h"

namespace mpshade::lang {
namespace {

const char* const golden_folder = "conformance/unit/lang/diagnostics";

std::vector<std::string> golden_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(golden_folder)) {
    std::string extension = entry.path().extension().string();
    if (extension == ".isl" || extension == ".islp") files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> expectations(const std::string& text) {
  std::vector<std::string> expected;
  static const std::regex pattern(R"(// EXPECT: (.*))");
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch match;
    if (std::regex_search(line, match, pattern)) expected.push_back(match[1].str());
  }
  return expected;
}

class GoldenDiagnostics : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenDiagnostics, MatchesExpectations) {
  std::string path = std::string(golden_folder) + "/" + GetParam();
  std::string text = testing::read_file(path);
  ASSERT_FALSE(text.empty()) << path;
  FrontEndOptions options;
  options.preprocess.include_directories = {std::string(golden_folder) + "/include"};
  FrontEndResult result = parse_and_check(path, options);
  std::vector<std::string> actual = testing::compact(result);
  std::vector<std::string> expected = expectations(text);
  EXPECT_EQ(actual, expected) << "in " << path << "\nactual diagnostics:\n" << result.diagnostics->render_all();
}

INSTANTIATE_TEST_SUITE_P(Files, GoldenDiagnostics, ::testing::ValuesIn(golden_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace mpshade::lang
