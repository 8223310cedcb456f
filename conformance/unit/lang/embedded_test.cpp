// The embedded C++ form: the tree it builds prints as ISL that parses back to the same tree, and the
// printed shader checks like hand-written source.
#include <gtest/gtest.h>

#include "conformance/unit/lang/test_support.h"
#include "core/lang/ast_printer.h"
#include "core/lang/embedded/shader_builder.h"
#include "core/lang/source_printer.h"

namespace mpshade::lang {
namespace {

using namespace embedded;

// Parses `source`, returns its (unchecked) dump without positions, for comparing trees.
std::string untyped_shape(const ast::Program& program) {
  std::string dump = dump_ast(program);
  // Drop " line:col" so that a built tree (no positions) and a parsed one compare.
  std::string out;
  std::istringstream lines(dump);
  for (std::string line; std::getline(lines, line);) {
    std::size_t space = line.find_first_not_of(' ');
    std::size_t kind_end = line.find(' ', space);
    if (kind_end != std::string::npos) {
      std::size_t position_end = line.find(' ', kind_end + 1);
      std::string maybe_position = line.substr(kind_end + 1, position_end - kind_end - 1);
      if (maybe_position.find(':') != std::string::npos &&
          std::isdigit(static_cast<unsigned char>(maybe_position[0]))) {
        line.erase(kind_end, position_end == std::string::npos ? std::string::npos : position_end - kind_end);
      }
    }
    out += line + "\n";
  }
  return out;
}

std::unique_ptr<ast::Program> reparse(const std::string& source, FrontEndResult& holder) {
  FrontEndOptions options;
  options.fold = false;
  holder = testing::run(source, "embedded.isl", options);
  EXPECT_TRUE(holder.ok()) << source << "\n" << holder.diagnostics->render_all();
  return nullptr;
}

ShaderBuilder marble_like() {
  ShaderBuilder shader(ast::ShaderKind::surface, "generated");
  Expression scale = shader.parameter(DataClass::uniform, BaseType::float_, "s", 0.5);
  Expression tint = shader.parameter(DataClass::parameter, BaseType::color, "tint", color(1, 0.5, 0.25, 1));
  Expression saved = shader.declare(DataClass::varying, BaseType::color, "saved");
  Expression x = shader.declare(DataClass::uniform, BaseType::float_, "x", scale * 2 - 1);
  shader.assign(shader.fb(), embedded::texture("noise", call("scale", {x, x, x})));
  shader.begin_repeat(3);
  shader.assign(x, x * 0.5);
  shader.assign(shader.fb(), ast::AssignOp::multiply, 0.5);
  shader.assign(shader.fb(), ast::AssignOp::add, embedded::texture("noise", call("scale", {x, x, x})));
  shader.end_repeat();
  shader.assign(saved, shader.fb());
  shader.begin_if(shader.fb()[0] > 0.5);
  shader.assign(shader.fb_channels("rgb"), tint);
  shader.begin_else();
  shader.assign(shader.fb(), diffuse());
  shader.end_if();
  shader.assign(shader.fb(), ast::AssignOp::multiply, saved);
  shader.assign(shader.fb(), ast::AssignOp::add, -tint * (1.0 / 3));
  return shader;
}

TEST(Embedded, PrintsIslThatChecks) {
  ShaderBuilder shader = marble_like();
  std::string source = shader.source();
  FrontEndResult result = testing::run(source, "embedded.isl");
  EXPECT_TRUE(result.ok()) << source << "\n" << result.diagnostics->render_all();
  EXPECT_NE(source.find("surface generated(uniform float s = 0.5; parameter color tint = color(1, 0.5, 0.25, 1))"),
            std::string::npos)
      << source;
  EXPECT_NE(source.find("FB.rgb = tint;"), std::string::npos) << source;
}

TEST(Embedded, RoundTripThroughTheParserGivesTheSameTree) {
  ShaderBuilder shader = marble_like();
  std::unique_ptr<ast::Program> built = shader.build();
  FrontEndResult parsed;
  reparse(print_isl(*built), parsed);
  ASSERT_TRUE(parsed.program);
  // Compare before checking: the checker adds Convert nodes and types, so compare the built tree with
  // a fresh parse of the printed text (no checker).
  FrontEndOptions options;
  options.fold = false;
  std::string printed = print_isl(*built);
  std::string reprinted = print_isl(*parsed.program->ast);
  EXPECT_EQ(printed, reprinted);
  // And the shapes of the unchecked trees agree node for node.
  SourceManager sources;
  Diagnostics diagnostics(sources);
  FileId file = sources.add_buffer("embedded.isl", printed);
  std::vector<Token> tokens = preprocess(sources, file, {}, diagnostics);
  std::unique_ptr<ast::Program> reparsed = parse(tokens, {}, diagnostics);
  EXPECT_EQ(untyped_shape(*built), untyped_shape(*reparsed));
}

TEST(Embedded, NegativeNumbersBecomeNegation) {
  ShaderBuilder shader(ast::ShaderKind::surface, "n");
  shader.assign(shader.fb(), color(-1, 0.1, 1e-7, 1e20));
  std::string source = shader.source();
  EXPECT_NE(source.find("FB = color(-1, 0.1, 1e-07, 1e+20);"), std::string::npos) << source;
  FrontEndResult result = testing::run(source);
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

TEST(Embedded, WholeNumbersAreSpelledInFull) {
  ShaderBuilder shader(ast::ShaderKind::surface, "w");
  shader.assign(shader.fb(), color(20, 100, 65504, 1e20));
  std::string source = shader.source();
  // %g's shortest spelling of 20 is "2e+01"; below 1e15 a whole number is written out.
  EXPECT_NE(source.find("FB = color(20, 100, 65504, 1e+20);"), std::string::npos) << source;
  FrontEndResult result = testing::run(source);
  EXPECT_TRUE(result.ok()) << result.diagnostics->render_all();
}

TEST(Embedded, FunctionsAndGlobals) {
  ShaderBuilder file;
  file.declare(DataClass::uniform, BaseType::float_, "gain", 2);
  file.begin_function(DataClass::uniform, BaseType::float_, "twice");
  Expression x = file.function_parameter(DataClass::uniform, BaseType::float_, "x", 0);
  file.return_value(x * variable("gain"));
  file.end_function();
  std::string source = file.source() + "surface s() { FB = twice(0.25); }\n";
  FrontEndResult result = testing::run(source);
  EXPECT_TRUE(result.ok()) << source << result.diagnostics->render_all();
}

TEST(Embedded, IslPlusShader) {
  ShaderBuilder shader(ast::ShaderKind::surface, "plus");
  Expression v = shader.declare(DataClass::varying, BaseType::color, "v", embedded::texture("noise") * 0.5);
  shader.begin_while(shader.fb()[0] > 0.1);
  shader.assign(shader.fb(), ast::AssignOp::divide, 2);
  shader.end_while();
  shader.assign(shader.fb(), call("sqrt", {v}) + call("noise", {v * 8}));
  FrontEndResult result = testing::run(shader.source(), "plus.islp");
  EXPECT_TRUE(result.ok()) << shader.source() << result.diagnostics->render_all();
}

}  // namespace
}  // namespace mpshade::lang
