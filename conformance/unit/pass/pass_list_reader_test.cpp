// The pass-list reader on lists written by hand from the format (core/pass/pass_text.h): every field is read
// into the value the line spells, and each kind of malformed line is an error at the line and column of
// the offending token (columns counted by hand from the strings below, 1-based).
#include "core/pass/pass_list_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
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
      "mask=rgba stencil=off alpha=off depth=equal  @x:3\n"
      "  3 geom    cover=geometry source=environment(\"sky\") blend=off mask=rgba stencil=off alpha=off "
      "depth=equal  @x:4\n"
      "  4 copy    op=matrix(identity bias(0 0 0 0.5)) blend=subtract(one,one) mask=rgba stencil=off alpha=off "
      "depth=off  @x:5\n"
      "  5 copy    op=scale_bias(scale(2 2 2 1) bias(-1 -1 -1 0)) blend=off mask=rgba stencil=off alpha=off "
      "depth=off  @x:6\n"
      "  6 copy    op=dependent_read(\"ramp\") blend=off mask=rgba stencil=off alpha=off depth=off  @x:7\n"
      "  7 query   blend=off mask=---- stencil=notequal(ref=0x00,read=0x02,write=0x00;keep,keep,keep) alpha=off "
      "depth=less,write jump=1 max_iterations=64  @x:8\n"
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
  EXPECT_FALSE(std::get<GeomPass>(program.passes[2]).state.depth.write);
  EXPECT_EQ(std::get<ColourMatrix>(std::get<CopyPass>(program.passes[4]).operation).bias, (Colour{0, 0, 0, 0.5}));
  EXPECT_EQ(std::get<ScaleBias>(std::get<CopyPass>(program.passes[5]).operation).bias, (Colour{-1, -1, -1, 0}));
  const auto& query = std::get<QueryPass>(program.passes[7]);
  EXPECT_EQ(query.jump_to, 1);
  EXPECT_EQ(query.max_iterations, 64);
  EXPECT_EQ(query.state.stencil.comparison, Comparison::not_equal);
  // A query's depth test is read as written (the executor and the simulator count by the stencil alone).
  EXPECT_EQ(query.state.depth, (DepthTest{true, Comparison::less, true}));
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
  EXPECT_EQ(error.column, 29);  // the index: "  0 copy    op=lookup(table " is 28 characters (hand count)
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

// ---- Target glsl's shader passes and target combiners' stages passes ----

const std::string glsl_header =
    "# mpshade passes: 2 passes, 1 texture variables, 1 lookup tables, stencil bits 0x00, clamped, binary32 tables\n"
    "table 0 size=2 sqrt\n"
    "  red 0 1\n  green 0 1\n  blue 0 1\n  alpha 1 1\n"
    "parameter 0 (0.25 0.5 0.75 0.125)\n";
const std::string shader_pass =
    "  0 shader  nodes=12 registers=2 blend=off mask=rgba stencil=off alpha=off depth=equal  @s.isl:2\n"
    "      n0 = texture(\"noise\" [2 0 0 0; 0 2 0 0; 0 0 1 0; 0 0 0 1] modulate(0.5 0.5 0.5 1))\n"
    "      n1 = framebuffer\n"
    "      n2 = multiply(n0, n1)\n"
    "      n3 = clamp(n2)\n"
    "      n4 = register(1)\n"
    "      n5 = lookup(n4 table 0)\n"
    "      n6 = masked(n3, n5 mask=0x05)\n"
    "      n7 = transform(n6 [1 0 0 0; 0 1 0 0; 0 0 1 0; 0.5 0 0 1] bias(0 0 0 0.25))\n"
    "      n8 = scale_bias(n7 scale(2 2 2 1) bias(-1 -1 -1 0))\n"
    "      n9 = specular(20) lights=[0 2] light_colour(1 0.5 0 1)\n"
    "      n10 = dependent_read(n9 \"ramp \\\"x\\\"\")\n"
    "      n11 = constant(parameter 0)\n"
    "      FB = n3  @s.isl:2\n"
    "      register(1) = FB  @s.isl:3\n"
    "      if FB[g] greater 0.5 && FB[a] less parameter 0 || FB[r] equal 1 {  @s.isl:4\n"
    "        FB = n8  @s.isl:5\n"
    "      } else {\n"
    "        while FB[b] lequal 0.25 max_iterations=7 {  @s.isl:7\n"
    "          FB = n10  @s.isl:8\n"
    "        }\n"
    "      }\n"
    "      FB = n11  @s.isl:9\n";
const std::string stages_pass =
    "  1 stages  cover=geometry primary=constant(parameter 0) blend=add(one,one) mask=rgba stencil=off alpha=off "
    "depth=equal  @s.isl:10\n"
    "      unit 0: modulate(texture, 1-primary.a) scale=2,4 texture=texture(\"noise\" identity)\n"
    "      unit 1: interpolate(constant, previous, texture.a) constant=constant(0.25 0.5 0.75 1) "
    "texture=project(\"sky\" identity)\n"
    "      unit 2: dot3_rgb(previous, 1-texture) texture=variable(0)\n"
    "      unit 3: replace(previous) texture=none\n";

TEST(PassListReader, ReadsEveryFieldOfAShaderAndAStagesPass) {
  auto result = read(glsl_header + shader_pass + stages_pass);
  ASSERT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(result))
      << std::get<PassListError>(result).line << ":" << std::get<PassListError>(result).column << " "
      << std::get<PassListError>(result).message;
  const auto& programs = std::get<std::vector<RunnableProgram>>(result);
  const PassProgram& program = programs[0].program;
  EXPECT_TRUE(program.tables_in_binary32);
  EXPECT_TRUE(program.clamp_fragment_colours);
  ASSERT_EQ(program.passes.size(), 2u);

  const auto& shader = std::get<ShaderPass>(program.passes[0]);
  EXPECT_EQ(shader.origin, (SourceOrigin{"s.isl", 2}));
  EXPECT_EQ(shader.state.depth, (DepthTest{true, Comparison::equal, false}));
  const FragmentProgram& fragment = shader.program;
  EXPECT_EQ(fragment.registers, 2);
  ASSERT_EQ(fragment.nodes.size(), 12u);
  const auto& texture = std::get<TextureLookup>(fragment.nodes[0].source);
  EXPECT_EQ(texture.coordinate_matrix[0][0], 2);
  EXPECT_EQ(texture.modulate, (Colour{0.5, 0.5, 0.5, 1}));
  EXPECT_EQ(fragment.nodes[1].operation, FragmentOperation::framebuffer);
  EXPECT_EQ(fragment.nodes[2].operation, FragmentOperation::multiply);
  EXPECT_EQ(fragment.nodes[2].operands, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(fragment.nodes[3].operands, (std::array<int, 2>{2, -1}));
  EXPECT_EQ(fragment.nodes[4].operation, FragmentOperation::variable);
  EXPECT_EQ(fragment.nodes[4].index, 1);
  EXPECT_EQ(fragment.nodes[5].index, 0);
  EXPECT_EQ(fragment.nodes[6].mask, 0x5u);
  EXPECT_EQ(fragment.nodes[7].matrix[3][0], 0.5);
  EXPECT_EQ(fragment.nodes[7].bias, (Colour{0, 0, 0, 0.25}));
  EXPECT_EQ(fragment.nodes[8].colour, (Colour{2, 2, 2, 1}));
  EXPECT_EQ(fragment.nodes[8].bias, (Colour{-1, -1, -1, 0}));
  const auto& specular = std::get<Lighting>(fragment.nodes[9].source);
  EXPECT_EQ(specular.specular_exponent, 20);
  EXPECT_EQ(specular.selection.lights, (std::vector<int>{0, 2}));
  EXPECT_EQ(fragment.nodes[10].texture, "ramp \"x\"");  // the writer's escapes undone
  EXPECT_EQ(std::get<ConstantColour>(fragment.nodes[11].source).parameter_slot, 0);

  ASSERT_EQ(fragment.body.size(), 4u);
  EXPECT_EQ(std::get<FragmentAssign>(fragment.body[0]), (FragmentAssign{3, {"s.isl", 2}}));
  EXPECT_EQ(std::get<FragmentSave>(fragment.body[1]), (FragmentSave{1, {"s.isl", 3}}));
  const auto& branch = std::get<FragmentIf>(fragment.body[2]);
  EXPECT_EQ(branch.relation.first, (FragmentComparison{1, Comparison::greater, 0.5, -1}));
  ASSERT_EQ(branch.relation.combined.size(), 2u);
  EXPECT_TRUE(branch.relation.combined[0].first);  // &&
  EXPECT_EQ(branch.relation.combined[0].second, (FragmentComparison{3, Comparison::less, 0, 0}));
  EXPECT_FALSE(branch.relation.combined[1].first);  // ||
  EXPECT_EQ(branch.then_branch, (std::vector<FragmentStatement>{FragmentAssign{8, {"s.isl", 5}}}));
  ASSERT_EQ(branch.else_branch.size(), 1u);
  const auto& loop = std::get<FragmentLoop>(branch.else_branch[0]);
  EXPECT_EQ(loop.max_iterations, 7);
  EXPECT_EQ(loop.relation.first, (FragmentComparison{2, Comparison::less_equal, 0.25, -1}));
  EXPECT_EQ(loop.body, (std::vector<FragmentStatement>{FragmentAssign{10, {"s.isl", 8}}}));
  EXPECT_EQ(loop.origin, (SourceOrigin{"s.isl", 7}));

  const auto& stages = std::get<CombinerPass>(program.passes[1]);
  EXPECT_EQ(stages.primary_colour.parameter_slot, 0);
  EXPECT_EQ(stages.coverage, Coverage::object_geometry);
  ASSERT_EQ(stages.stages.size(), 4u);
  EXPECT_EQ(stages.stages[0].function, CombineFunction::modulate);
  EXPECT_EQ(stages.stages[0].arguments[0], (CombineArgument{CombineSource::texture, CombineOperand::colour}));
  EXPECT_EQ(stages.stages[0].arguments[1],
            (CombineArgument{CombineSource::primary_colour, CombineOperand::one_minus_alpha}));
  EXPECT_EQ(stages.stages[0].rgb_scale, 2);
  EXPECT_EQ(stages.stages[0].alpha_scale, 4);
  EXPECT_EQ(std::get<TextureLookup>(stages.stages[0].texture).texture, "noise");
  EXPECT_EQ(stages.stages[1].arguments[2], (CombineArgument{CombineSource::texture, CombineOperand::alpha}));
  EXPECT_EQ(stages.stages[1].constant.value, (Colour{0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(std::get<ProjectiveLookup>(stages.stages[1].texture).texture, "sky");
  EXPECT_EQ(stages.stages[2].function, CombineFunction::dot3_rgb);
  EXPECT_EQ(stages.stages[2].arguments[1], (CombineArgument{CombineSource::texture, CombineOperand::one_minus_colour}));
  EXPECT_EQ(std::get<RestoreVariable>(stages.stages[2].texture).texture_variable, 0);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(stages.stages[3].texture));

  // Written again, it is the text it was read from.
  EXPECT_EQ(format_pass_list(programs), glsl_header + shader_pass + stages_pass);
}

TEST(PassListReader, AnEmptyShaderBodyAndAStagesPassWithoutStagesRoundTrip) {
  // The writer ends a shader pass without statements with an empty line (its nodes' lines are followed by none).
  const std::string text =
      "# mpshade passes: 2 passes, 0 texture variables, 0 lookup tables, stencil bits 0x01\n"
      "  0 shader  nodes=1 registers=0 blend=off mask=rgba stencil=off alpha=off depth=equal  @compiler\n"
      "      n0 = framebuffer\n"
      "\n"
      "  1 stages  cover=bbox primary=constant(0.5 0.5 0.5 1) blend=off mask=rgba "
      "stencil=equal(ref=0x01,read=0x01,write=0x00;keep,keep,keep) alpha=off depth=off  @x:1\n";
  auto result = read(text);
  ASSERT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(result)) << std::get<PassListError>(result).message;
  const auto& programs = std::get<std::vector<RunnableProgram>>(result);
  EXPECT_TRUE(std::get<ShaderPass>(programs[0].program.passes[0]).program.body.empty());
  EXPECT_TRUE(std::get<CombinerPass>(programs[0].program.passes[1]).stages.empty());
  EXPECT_EQ(format_pass_list(programs), text);
}

// Numbers in a pass-list file are exact: 0.1 + 0.2 is not 0.3 in binary64, and %.9g would print both as 0.3.
TEST(PassListReader, FileNumbersReadBackAsTheSameDouble) {
  PassProgram program;
  ShaderPass shader;
  FragmentNode constant;
  constant.source = ConstantColour{{0.1 + 0.2, 1.0 / 3, 1e-300, 1}, -1};
  shader.program.nodes.push_back(constant);
  shader.program.body.emplace_back(FragmentAssign{0, {"x.isl", 1}});
  shader.state.depth = {true, Comparison::equal, false};
  program.passes.emplace_back(shader);
  const std::string text = format_pass_list({{program, {}}});
  // std::to_chars' shortest forms (hand-checked: 0.1 + 0.2 = 0.30000000000000004 in binary64).
  EXPECT_NE(text.find("n0 = constant(0.30000000000000004 0.3333333333333333 1e-300 1)"), std::string::npos) << text;
  auto result = read(text);
  ASSERT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(result)) << std::get<PassListError>(result).message;
  const auto& node = std::get<ShaderPass>(std::get<std::vector<RunnableProgram>>(result)[0].program.passes[0]);
  EXPECT_EQ(std::get<ConstantColour>(node.program.nodes[0].source).value, (Colour{0.1 + 0.2, 1.0 / 3, 1e-300, 1}));
  // The listing keeps its %.9g.
  EXPECT_NE(format_pass_program(program).find("n0 = constant(0.3 0.333333333 1e-300 1)"), std::string::npos);
}

// The list of glsl_header and shader_pass with `from` replaced by `to` in shader_pass (the first occurrence).
std::string edited_shader(const std::string& from, const std::string& to, std::string header = glsl_header) {
  std::string pass = shader_pass;
  std::size_t at = pass.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  pass.replace(at, from.size(), to);
  header.replace(header.find("2 passes"), 8, "1 passes");
  return header + pass;
}

// Line and column of `token` in `text` (1-based): where an error about it is expected.
std::pair<int, int> position_of(const std::string& text, const std::string& token) {
  std::size_t at = text.find(token);
  EXPECT_NE(at, std::string::npos) << token;
  std::size_t line_start = text.rfind('\n', at);
  line_start = line_start == std::string::npos ? 0 : line_start + 1;
  int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  return {line, static_cast<int>(at - line_start) + 1};
}

void expect_error_at(const std::string& text, const std::string& token, const std::string& message) {
  PassListError error = error_of(text);
  auto [line, column] = position_of(text, token);
  EXPECT_EQ(error.line, line) << error.message;
  EXPECT_EQ(error.column, column) << error.message;
  EXPECT_NE(error.message.find(message), std::string::npos) << error.message;
}

TEST(PassListReader, AnOperandThatIsNotAnEarlierNodeIsAnErrorAtIt) {
  // Line 11 (the header, the table and its 4 entry lines, the parameter, the pass line, n0, n1), column 25:
  // "      n2 = multiply(n0, " is 24 characters (hand count).
  std::string text = edited_shader("n2 = multiply(n0, n1)", "n2 = multiply(n0, n2)");
  PassListError error = error_of(text);
  EXPECT_EQ(error.line, 11);
  EXPECT_EQ(error.column, 25);
  EXPECT_NE(error.message.find("operand n2 of n2 is not an earlier node"), std::string::npos) << error.message;
}

TEST(PassListReader, AnUnknownOperationIsAnErrorListingTheOperations) {
  std::string text = edited_shader("n3 = clamp(n2)", "n3 = saturate(n2)");
  expect_error_at(text, "saturate", "expected an operation (framebuffer, register, add");
  // An operation with one operand too few.
  text = edited_shader("n2 = multiply(n0, n1)", "n2 = multiply(n0)");
  expect_error_at(text, ")\n      n3", "multiply takes two operands");
}

TEST(PassListReader, RegistersNodesAndIndicesAreChecked) {
  expect_error_at(edited_shader("register(1) = FB", "register(2) = FB"), "2) = FB",
                  "register 2 does not exist (the shader pass has 2)");
  expect_error_at(edited_shader("n4 = register(1)", "n4 = register(9)"), "9)", "register 9 does not exist");
  expect_error_at(edited_shader("FB = n11", "FB = n12"), "n12",
                  "node n12 does not exist (the shader pass has 12 nodes)");
  expect_error_at(edited_shader("lookup(n4 table 0)", "lookup(n4 table 1)"), "1)\n      n6",
                  "lookup table 1 does not exist (the program has 1)");
  expect_error_at(edited_shader("constant(parameter 0)", "constant(parameter 1)"), "1)\n      FB",
                  "hidden parameter 1 does not exist (the program has 1)");
  expect_error_at(edited_shader("less parameter 0", "less parameter 4"), "4 ||", "hidden parameter 4 does not exist");
  expect_error_at(edited_shader("mask=0x05", "mask=0x15"), "0x15", "a channel mask has 4 bits");
  expect_error_at(edited_shader("FB[g]", "FB[x]"), "x]", "expected a channel (r, g, b or a)");
}

TEST(PassListReader, AShaderPassHasEveryNodeItAnnouncesAndClosesEveryBlock) {
  // nodes=13 but 12 node lines: the first statement line is where node n12 was expected.
  std::string text = edited_shader("nodes=12", "nodes=13");
  PassListError error = error_of(text);
  EXPECT_EQ(error.line, position_of(text, "FB = n3").first);
  EXPECT_EQ(error.column, 7);  // the statement, after six spaces
  EXPECT_NE(error.message.find("expected node n12 (the shader pass of line 8 has nodes=13)"), std::string::npos)
      << error.message;
  // A missing '}': the next program's header ends the pass with its while still open.
  text = edited_shader("          FB = n10  @s.isl:8\n        }\n", "          FB = n10  @s.isl:8\n");
  text += "# mpshade passes: 0 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00\n";
  error = error_of(text);
  EXPECT_EQ(error.line, position_of(text, "# mpshade passes: 0").first);
  EXPECT_NE(error.message.find("is not closed: expected '}'"), std::string::npos) << error.message;
  // A '}' too many.
  text = edited_shader("      FB = n11", "      }\n      FB = n11");
  expect_error_at(text, "}\n      FB = n11", "'}' closes no if or while");
}

TEST(PassListReader, ATreeSharesNoNodeAndLoopsAndNestingAreBounded) {
  expect_error_at(edited_shader("n2 = multiply(n0, n1)", "n2 = multiply(n1, n1)"), "n3  @s.isl:2",
                  "node n1 is used twice in the tree of n3");
  // 1000 · 1001 iterations of the inner body, over the limit of a million.
  std::string text = edited_shader("        while FB[b] lequal 0.25 max_iterations=7 {",
                                   "        while FB[b] lequal 0.25 max_iterations=1000 {  @s.isl:6\n"
                                   "        while FB[b] lequal 0.25 max_iterations=1001 {");
  text.replace(text.find("        }\n      }\n"), 10, "        }\n        }\n");
  expect_error_at(
      text, "1001",
      "may run 1001000 times a fragment, the program's loop bodies 1002000 in all, over the limit of 1000000");
  // Loops one after another add up: 7 (the else branch's) + 999 992 + 1 is the limit, one more is over.
  const std::string loops =
      "      while FB[r] less 1 max_iterations=999992 {  @s.isl:20\n      }\n"
      "      while FB[r] less 1 max_iterations=1 {  @s.isl:21\n      }\n";
  EXPECT_TRUE(std::holds_alternative<std::vector<RunnableProgram>>(
      read(edited_shader("      FB = n11", loops + "      FB = n11"))));
  std::string over = loops;
  over.replace(over.find("max_iterations=1 "), 17, "max_iterations=2 ");
  expect_error_at(edited_shader("      FB = n11", over + "      FB = n11"), "2 {  @s.isl:21", "1000001 in all");
  // 65 nested ifs: the 65th is one too deep (pass.h, max_fragment_nesting).
  std::string nested;
  for (int depth = 0; depth < 65; ++depth) nested += "      if FB[r] less 1 {  @s.isl:" + std::to_string(depth) + "\n";
  for (int depth = 0; depth < 65; ++depth) nested += "      }\n";
  text =
      "# mpshade passes: 1 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00\n"
      "  0 shader  nodes=0 registers=0 blend=off mask=rgba stencil=off alpha=off depth=equal  @s.isl:1\n" +
      nested;
  PassListError error = error_of(text);
  EXPECT_EQ(error.line, 2 + 65);
  EXPECT_NE(error.message.find("nest at most 64 deep"), std::string::npos) << error.message;
}

const std::string stages_header =
    "# mpshade passes: 1 passes, 1 texture variables, 0 lookup tables, stencil bits 0x00\n"
    "  0 stages  cover=geometry primary=constant(1 1 1 1) blend=off mask=rgba stencil=off alpha=off depth=equal  "
    "@t.isl:1\n";

TEST(PassListReader, AStagesPassChainsAtMostEightUnits) {
  std::string text = stages_header;
  for (int unit = 0; unit < 9; ++unit)
    text += "      unit " + std::to_string(unit) + ": modulate(previous, texture) texture=none\n";
  expect_error_at(text, "8: modulate", "a stages pass chains at most 8 stages");
  text = stages_header + "      unit 1: replace(previous) texture=none\n";
  expect_error_at(text, "1: replace", "expected unit 0 (units are numbered in order)");
}

TEST(PassListReader, EveryFieldOfAStageIsChecked) {
  auto stage = [](const std::string& line) { return stages_header + "      unit 0: " + line + "\n"; };
  expect_error_at(stage("modulate(previous) texture=none"), ") texture", "modulate takes 2 arguments");
  expect_error_at(stage("replace(previous) scale=3,1 texture=none"), "3,1", "a stage's scale is 1, 2 or 4");
  // A missing field: the error is at the end of the line, "      unit 0: replace(previous)" being 31 characters.
  PassListError missing = error_of(stage("replace(previous)"));
  EXPECT_EQ(missing.line, 3);
  EXPECT_EQ(missing.column, 32);
  EXPECT_NE(missing.message.find("expected 'texture=', found the end of the line"), std::string::npos)
      << missing.message;
  expect_error_at(stage("replace(constant) texture=none"), "texture=none", "the stage gives constant=");
  expect_error_at(stage("replace(previous) constant=constant(1 1 1 1) texture=none"),
                  "constant=", "no argument of the stage reads the constant");
  expect_error_at(stage("replace(texture) texture=variable(1)"), "1)\n", "texture variable 1 does not exist");
  expect_error_at(stage("replace(texture) texture=texture(\"t\" identity modulate(0.5 0.5 0.5 1))"), "texture(",
                  "a stage's texture has no modulate colour");
  expect_error_at(stage("replace(texture) texture=diffuse"), "diffuse", "expected a stage's texture");
  expect_error_at(stage("blend(previous, texture) texture=none"), "blend(", "expected a texture-environment function");
  expect_error_at(stage("replace(fb) texture=none"), "fb", "expected a stage argument");
  std::string bbox = stage("replace(texture) texture=texture(\"t\" identity)");
  bbox.replace(bbox.find("cover=geometry"), 14, "cover=bbox");
  bbox.replace(bbox.find("depth=equal"), 11, "depth=off");
  expect_error_at(bbox, "texture(", "a bounding-box pass has no texture coordinates");
}

TEST(PassListReader, PassesDrawingTrianglesTestDepthEqualAndBoundingBoxesNone) {
  std::string text = edited_shader("alpha=off depth=equal  @s.isl:2", "alpha=off depth=off  @s.isl:2");
  expect_error_at(text, "depth=off", "tests depth=equal against the depth pre-pass");
  text = stages_header;
  text.replace(text.find("cover=geometry"), 14, "cover=bbox");
  expect_error_at(text, "depth=equal", "this pass covers the bounding box");
  // gl12's passes too: a geometry pass's depth write, a bounding box reading a texture.
  std::string line = geom_line;
  line.replace(line.find("depth=equal"), 11, "depth=equal,write");
  expect_error_at(header + table + "parameter 0 (0 0 0 1)\n" + line + copy_line + save_line, "depth=equal,write",
                  "without write");
  line = geom_line;
  line.replace(line.find("cover=geometry"), 14, "cover=bbox");
  expect_error_at(header + table + "parameter 0 (0 0 0 1)\n" + line + copy_line + save_line, "texture(",
                  "a bounding-box pass draws no triangles");
}

}  // namespace
}  // namespace mpshade::pass
