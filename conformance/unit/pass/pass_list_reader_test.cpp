// The pass-list reader on lists written by hand from the format (core/pass/pass_text.h): every field is read
// into the value the line spells, and each kind of malformed line is an error at the line and column of
// the offending token (columns counted by hand from the strings below, 1-based).
#include "core/pass/pass_list_reader.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mpshade::pass {
namespace {

const std::string header = "# mpshade passes: 3 passes, 1 texture variables, 1 lookup tables, stencil bits 0x01\n";
const std::string table =
    "table 0 size=2 sqrt on [0, 1]\n"
    "  red 0 1\n  green 0 1\n  blue 0 1\n  alpha 1 1\n";
const std::string geom_line =
    "  0 geom    cover=geometry source=texture(\"noise\" identity modulate(0.5 0.5 0.5 1)) "
    "blend=add(dst_colour,zero) mask=r-b- stencil=equal(ref=0x01,read=0x01,write=0x02;keep,keep,replace) "
    "alpha=greater(0.5) depth=equal  @marble.isl:7\n";
const std::string copy_line =
    "  1 copy    op=lookup(table 0) blend=off mask=rgba stencil=off alpha=off depth=off  @m.isl:9\n";
const std::string save_line = "  2 copytex variable=0  @compiler\n";

std::variant<std::vector<RunnableProgram>, PassListError> read(const std::string& text) { return read_pass_list(text); }

PassListError error_of(const std::string& text) {
  auto result = read(text);
  EXPECT_TRUE(std::holds_alternative<PassListError>(result)) << text;
  if (!std::holds_alternative<PassListError>(result)) return {};
  return std::get<PassListError>(result);
}

TEST(PassListReader, ReadsEveryFieldOfAHandWrittenList) {
  auto result = read(header + table + "parameter 0 (0.25 0.5 0.75 1)\n" + geom_line + copy_line + save_line);
  ASSERT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(result)) << std::get<PassListError>(result).message;
  const auto& programs = std::get<std::vector<RunnableProgram>>(result);
  ASSERT_EQ(programs.size(), 1u);
  const PassProgram& program = programs[0].program;
  EXPECT_EQ(program.texture_variable_count, 1);
  EXPECT_EQ(program.stencil_bits_used, 0x01u);
  EXPECT_FALSE(program.clamp_fragment_colours);
  ASSERT_EQ(program.lookup_tables.size(), 1u);
  EXPECT_EQ(program.lookup_tables[0].function, "sqrt on [0, 1]");
  EXPECT_EQ(program.lookup_tables[0].entries[3], (std::vector<double>{1, 1}));
  ASSERT_EQ(programs[0].hidden_parameters.size(), 1u);
  EXPECT_EQ(programs[0].hidden_parameters[0], (Colour{0.25, 0.5, 0.75, 1}));
  ASSERT_EQ(program.passes.size(), 3u);
  const auto& geom = std::get<GeomPass>(program.passes[0]);
  const auto& texture = std::get<TextureLookup>(geom.source);
  EXPECT_EQ(texture.texture, "noise");
  EXPECT_EQ(texture.modulate, (Colour{0.5, 0.5, 0.5, 1}));
  EXPECT_EQ(geom.state.blend, (Blend{true, BlendEquation::add, BlendFactor::destination_colour, BlendFactor::zero}));
  EXPECT_EQ(geom.state.mask, (ChannelMask{true, false, true, false}));
  EXPECT_EQ(geom.state.stencil, (Stencil{true, Comparison::equal, 1, 1, 2, StencilOperation::keep,
                                         StencilOperation::keep, StencilOperation::replace}));
  EXPECT_EQ(geom.state.alpha_test, (AlphaTest{true, Comparison::greater, 0.5}));
  EXPECT_EQ(geom.state.depth, (DepthTest{true, Comparison::equal, false}));
  EXPECT_EQ(geom.origin, (SourceOrigin{"marble.isl", 7}));
  EXPECT_EQ(std::get<ChannelLookup>(std::get<CopyPass>(program.passes[1]).operation).table, 0);
  EXPECT_EQ(std::get<CopyTexturePass>(program.passes[2]).origin, SourceOrigin{});
  // Written again, it is the text it was read from.
  EXPECT_EQ(format_pass_list(programs),
            header + table + "parameter 0 (0.25 0.5 0.75 1)\n" + geom_line + copy_line + save_line);
}

TEST(PassListReader, ReadsEverySourceAndOperation) {
  std::string text =
      "# mpshade passes: 9 passes, 0 texture variables, 0 lookup tables, stencil bits 0x03, clamped\n"
      "  0 geom    cover=bbox source=constant(0.25 -0 inf 1) blend=max mask=rgba stencil=off alpha=off depth=off  "
      "@a b.isl:1\n"
      "  1 geom    cover=geometry source=specular(20) lights=[0 2] light_colour(1 0.5 0 1) blend=off mask=rgba "
      "stencil=off alpha=off depth=equal  @x:2\n"
      "  2 geom    cover=geometry source=project(\"sky\" [1 0 0 0; 0 1 0 0; 0 0 1 0; 0.5 0 0 1]) blend=off "
      "mask=rgba stencil=off alpha=off depth=equal,write  @x:3\n"
      "  3 geom    cover=geometry source=environment(\"sky\") blend=off mask=rgba stencil=off alpha=off "
      "depth=equal  @x:4\n"
      "  4 copy    op=matrix(identity bias(0 0 0 0.5)) blend=subtract(one,one) mask=rgba stencil=off alpha=off "
      "depth=off  @x:5\n"
      "  5 copy    op=scale_bias(scale(2 2 2 1) bias(-1 -1 -1 0)) blend=off mask=rgba stencil=off alpha=off "
      "depth=off  @x:6\n"
      "  6 copy    op=dependent_read(\"ramp\") blend=off mask=rgba stencil=off alpha=off depth=off  @x:7\n"
      "  7 query   blend=off mask=---- stencil=notequal(ref=0x00,read=0x02,write=0x00;keep,keep,keep) alpha=off "
      "depth=off jump=1 max_iterations=64  @x:8\n"
      "  8 clear   stencil=0x02  @compiler\n";
  auto result = read(text);
  ASSERT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(result))
      << std::get<PassListError>(result).line << ":" << std::get<PassListError>(result).column << " "
      << std::get<PassListError>(result).message;
  const PassProgram& program = std::get<std::vector<RunnableProgram>>(result)[0].program;
  EXPECT_TRUE(program.clamp_fragment_colours);
  const auto& constant = std::get<ConstantColour>(std::get<GeomPass>(program.passes[0]).source);
  EXPECT_TRUE(std::signbit(constant.value[1]));
  EXPECT_TRUE(std::isinf(constant.value[2]));
  EXPECT_EQ(std::get<GeomPass>(program.passes[0]).origin.file, "a b.isl");
  const auto& lighting = std::get<Lighting>(std::get<GeomPass>(program.passes[1]).source);
  EXPECT_EQ(lighting.term, LightingTerm::specular);
  EXPECT_EQ(lighting.specular_exponent, 20);
  EXPECT_EQ(lighting.selection.lights, (std::vector<int>{0, 2}));
  EXPECT_EQ(lighting.selection.colour, (Colour{1, 0.5, 0, 1}));
  EXPECT_EQ(std::get<ProjectiveLookup>(std::get<GeomPass>(program.passes[2]).source).projection_matrix[3][0], 0.5);
  EXPECT_TRUE(std::get<GeomPass>(program.passes[2]).state.depth.write);
  EXPECT_EQ(std::get<ColourMatrix>(std::get<CopyPass>(program.passes[4]).operation).bias, (Colour{0, 0, 0, 0.5}));
  EXPECT_EQ(std::get<ScaleBias>(std::get<CopyPass>(program.passes[5]).operation).bias, (Colour{-1, -1, -1, 0}));
  const auto& query = std::get<QueryPass>(program.passes[7]);
  EXPECT_EQ(query.jump_to, 1);
  EXPECT_EQ(query.max_iterations, 64);
  EXPECT_EQ(query.state.stencil.comparison, Comparison::not_equal);
  EXPECT_EQ(std::get<ClearPass>(program.passes[8]).stencil_bits, 0x02u);
  EXPECT_EQ(format_pass_list(std::get<std::vector<RunnableProgram>>(result)), text);
}

TEST(PassListReader, AnUnknownBlendFactorIsAnErrorAtItsColumn) {
  std::string line = geom_line;
  line.replace(line.find("dst_colour"), 10, "dst_color");
  PassListError error = error_of(header + table + "parameter 0 (0 0 0 1)\n" + line + copy_line + save_line);
  EXPECT_EQ(error.line, 8);  // header, table and its four entry lines, the parameter, then the pass
  EXPECT_EQ(error.column, static_cast<int>(line.find("dst_color")) + 1);
  EXPECT_NE(error.message.find("expected a blend factor"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("one_minus_dst_alpha"), std::string::npos) << error.message;
}

TEST(PassListReader, MissingTableEntriesAreAnError) {
  PassListError error = error_of(header + "table 0 size=2 sqrt\n  red 0 1\n" + geom_line);
  EXPECT_EQ(error.line, 4);  // the pass line where the green entries were expected
  EXPECT_NE(error.message.find("green entries of table 0"), std::string::npos) << error.message;
}

TEST(PassListReader, TheHeaderCountMustMatch) {
  PassListError error = error_of(header + table + "parameter 0 (0 0 0 1)\n" + geom_line + copy_line);
  EXPECT_EQ(error.line, 9);  // reported at the program's last line
  EXPECT_NE(error.message.find("announces 3 passes, the program has 2"), std::string::npos) << error.message;
}

TEST(PassListReader, AnIndexBeyondWhatTheProgramHasIsAnError) {
  std::string line = copy_line;
  line.replace(line.find("table 0"), 7, "table 4");
  line.replace(2, 1, "0");
  std::string one_pass = header;
  one_pass.replace(one_pass.find("3 passes"), 8, "1 passes");
  PassListError error = error_of(one_pass + table + line);
  EXPECT_EQ(error.line, 7);
  EXPECT_EQ(error.column, 5);  // the pass body, after "  1 " (hand count)
  EXPECT_NE(error.message.find("lookup table 4 does not exist (the program has 1)"), std::string::npos)
      << error.message;
}

TEST(PassListReader, PassesAreNumberedInOrderAndQueriesJumpBack) {
  std::string line = save_line;
  line.replace(2, 1, "5");
  PassListError error = error_of(header + table + geom_line + copy_line + line);
  EXPECT_EQ(error.line, 9);
  EXPECT_EQ(error.column, 3);
  EXPECT_NE(error.message.find("expected pass 2"), std::string::npos) << error.message;
  error = error_of(
      "# mpshade passes: 1 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00\n"
      "  0 query   blend=off mask=rgba stencil=off alpha=off depth=off jump=3 max_iterations=1  @x:1\n");
  EXPECT_NE(error.message.find("jumps back"), std::string::npos) << error.message;
}

TEST(PassListReader, StencilValuesHaveEightBits) {
  PassListError error = error_of(
      "# mpshade passes: 1 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00\n"
      "  0 clear   stencil=0x100  @compiler\n");
  EXPECT_EQ(error.line, 2);
  EXPECT_EQ(error.column, 21);  // "  0 clear   stencil=" is 20 characters: the value starts at column 21
  EXPECT_NE(error.message.find("at most 0xff"), std::string::npos) << error.message;
}

TEST(PassListReader, TextBeforeTheHeaderAndEmptyInputAreErrors) {
  EXPECT_NE(error_of("  0 clear   stencil=0x01  @compiler\n").message.find("header"), std::string::npos);
  EXPECT_NE(error_of("").message.find("no pass program"), std::string::npos);
}

}  // namespace
}  // namespace mpshade::pass
