// Bad input: any byte sequence gives diagnostics and an answer, never a crash, a hang or an
// exception: truncated corpus files, random bytes, NUL bytes, invalid UTF-8, a 10 MB line, deep
// nesting.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "conformance/unit/lang/test_support.h"

namespace mpshade::lang {
namespace {

void expect_survives(const std::string& text, const std::string& name = "bad.isl") {
  FrontEndResult result = testing::run(text, name);
  ASSERT_TRUE(result.diagnostics);
  (void)result.diagnostics->render_all();  // rendering must survive too
}

TEST(BadInput, EveryTruncationOfEveryCorpusShader) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator("corpus/shaders")) {
    if (entry.path().extension() != ".isl") continue;
    std::string text = testing::read_file(entry.path().string());
    for (std::size_t length = 0; length < text.size(); length += 7) {
      FrontEndResult result = testing::run(text.substr(0, length), entry.path().string());
      (void)result.diagnostics->render_all();
    }
  }
}

TEST(BadInput, RandomBytes) {
  std::mt19937 random(12345);
  for (int round = 0; round < 300; ++round) {
    std::string text(random() % 400, '\0');
    for (char& c : text) c = static_cast<char>(random() & 0xFF);
    expect_survives(text);
  }
}

TEST(BadInput, RandomTokenSoup) {
  const std::vector<std::string> pieces = {
      "FB",      "=",         "+=",      "(",        ")",       "{",       "}",      "[",       "]",
      ";",       ",",         ".",       "rgb",      "if",      "else",    "repeat", "while",   "return",
      "uniform", "parameter", "varying", "float",    "color",   "matrix",  "string", "surface", "table",
      "texture", "\"t\"",     "1",       ".5",       "0x1",     "x",       "<",      "&&",      "!",
      "-",       "*",         "/",       "#include", "#define", "diffuse", "lookup", "\n"};
  std::mt19937 random(777);
  for (int round = 0; round < 500; ++round) {
    std::string text;
    int count = static_cast<int>(random() % 80);
    for (int i = 0; i < count; ++i) text += pieces[random() % pieces.size()] + " ";
    expect_survives(text, round % 2 ? "soup.isl" : "soup.islp");
  }
}

TEST(BadInput, TenMegabyteLine) {
  std::string text = "surface s() { FB = 1; }  // " + std::string(std::size_t{10} * 1024 * 1024, 'x') + "\n";
  EXPECT_TRUE(testing::run(text).ok());
  std::string bad(std::size_t{10} * 1024 * 1024, 'a');
  bad += " @";
  FrontEndResult result = testing::run(bad);
  EXPECT_TRUE(result.diagnostics->has_errors());
  std::string rendered = result.diagnostics->render_all();
  EXPECT_LT(rendered.size(), 4096u);  // the source line is shown in a window, not in full
}

TEST(BadInput, TenThousandDeepNesting) {
  struct Case {
    const char* prefix;
    const char* open;
  };
  for (const Case& c :
       {Case{"surface s() { FB = ", "("}, Case{"surface s() ", "{"}, Case{"surface s() { FB = ", "-"},
        Case{"surface s() { FB = ", "!"}, Case{"surface s() { ", "if (1 < 2) "}, Case{"surface s() { ", "repeat (2) "},
        Case{"surface s() { FB = ", "a["}, Case{"surface s() { FB = ", "f("}}) {
    const char* open = c.open;
    std::string text = c.prefix;
    for (int i = 0; i < 10000; ++i) text += open;
    FrontEndResult result = testing::run(text);
    ASSERT_TRUE(result.diagnostics->has_errors()) << open;
    bool said_so = false;
    for (const Diagnostic& d : result.diagnostics->all()) said_so |= d.message.rfind("nesting too deep", 0) == 0;
    EXPECT_TRUE(said_so) << open << ": " << result.diagnostics->render_all().substr(0, 500);
  }
}

TEST(BadInput, NulBytesAndInvalidUtf8InAShader) {
  std::string text = "surface s() {\n  FB = 1;";
  text += std::string(2, '\0');  // two NUL bytes after the statement
  text += "\n  FB *= \"\xff\xfe\";\n}\n";
  FrontEndResult result = testing::run(text);
  EXPECT_EQ(testing::messages(result),
            (std::vector<std::string>{"null character in source", "invalid UTF-8 in string literal",
                                      // and FB *= "..." is a type error of its own
                                      "the value assigned with '*=' into FB must be a color, not a string (uniform "
                                      "string)"}));
}

TEST(BadInput, ManyErrorsAreCappedAndFast) {
  std::string text;
  for (int i = 0; i < 200000; ++i) text += ") ";
  FrontEndResult result = testing::run(text);
  EXPECT_LE(result.diagnostics->all().size(), 50u);
}

}  // namespace
}  // namespace mpshade::lang
