// Every shader of the seed papers and the specification (corpus/shaders, corpus/samples) parses and
// checks in its dialect without a diagnostic, and the older forms are recognised as such.
#include <gtest/gtest.h>

#include <filesystem>

#include "conformance/unit/lang/test_support.h"
#include "core/lang/ast_visitor.h"
#include "core/lang/source_printer.h"

namespace mpshade::lang {
namespace {

std::vector<std::string> corpus_files() {
  std::vector<std::string> files;
  for (const char* folder : {"corpus/shaders", "corpus/samples"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
      std::string extension = entry.path().extension().string();
      if (extension == ".isl" || extension == ".islp") files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class CorpusShader : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusShader, ChecksWithoutDiagnostics) {
  FrontEndResult result = parse_and_check(GetParam(), {});
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
  EXPECT_TRUE(result.diagnostics->all().empty()) << result.diagnostics->render_all();
  ASSERT_TRUE(result.program);
  EXPECT_NE(result.program->shader, nullptr) << "no shader in " << GetParam();
  EXPECT_TRUE(result.folded.has_value());
}

TEST_P(CorpusShader, PrintedBackAsIslItChecksAndPrintsTheSame) {
  FrontEndResult result = parse_and_check(GetParam(), {});
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  std::string printed = print_isl(*result.program->ast);
  FrontEndResult again = testing::run(printed, GetParam());
  ASSERT_TRUE(again.ok()) << printed << again.diagnostics->render_all();
  EXPECT_EQ(print_isl(*again.program->ast), printed);
}

INSTANTIATE_TEST_SUITE_P(Files, CorpusShader, ::testing::ValuesIn(corpus_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(Corpus, HoldsTheSeedShaders) {
  // Figure 2 (marble), the five shaders of Figure 3, the specification's example, the LOD figure.
  for (const char* path :
       {"corpus/shaders/paper/marble.isl", "corpus/shaders/paper/celtic.isl", "corpus/shaders/paper/leaves.isl",
        "corpus/shaders/paper/bump.isl", "corpus/shaders/paper/shiprockrot.isl", "corpus/shaders/paper/toon.isl",
        "corpus/shaders/spec/shadertest.isl", "corpus/shaders/lod/candidate_block.isl"}) {
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
  }
}

// Counts the calls written in an older form, by form.
struct OlderForms : ast::ConstVisitor<OlderForms> {
  std::map<std::string, int> count;
  template <typename T>
  void children(const T&) {}
  void visit(const ast::Program& p) {
    for (const auto& item : p.items) dispatch(*item);
  }
  void visit(const ast::FunctionDef& f) { dispatch(*f.body); }
  void visit(const ast::Block& b) {
    for (const auto& s : b.statements) dispatch(*s);
  }
  void visit(const ast::Assign& a) { dispatch(*a.value); }
  void visit(const ast::If& s) {
    dispatch(*s.then_branch);
    if (s.else_branch) dispatch(*s.else_branch);
  }
  void visit(const ast::Repeat& s) { dispatch(*s.body); }
  void visit(const ast::Call& c) {
    if (!c.older_form.empty()) ++count[c.callee + ": " + c.older_form];
  }
  void visit(const ast::Node&) {}
};

TEST(Corpus, MarbleUsesTheFigureTwoOlderForms) {
  FrontEndResult result = parse_and_check("corpus/shaders/paper/marble.isl", {});
  ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
  OlderForms forms;
  forms.dispatch(*result.program->ast);
  EXPECT_EQ(forms.count["lookup: FB argument"], 1);
  EXPECT_EQ(forms.count["diffuse: bare name"], 1);
}

TEST(Corpus, ToonAndBumpUseTransformWithFB) {
  for (const char* path : {"corpus/shaders/paper/toon.isl", "corpus/shaders/paper/bump.isl"}) {
    FrontEndResult result = parse_and_check(path, {});
    ASSERT_TRUE(result.ok()) << result.diagnostics->render_all();
    OlderForms forms;
    forms.dispatch(*result.program->ast);
    EXPECT_EQ(forms.count["transform: FB argument"], 1) << path;
  }
}

}  // namespace
}  // namespace mpshade::lang
