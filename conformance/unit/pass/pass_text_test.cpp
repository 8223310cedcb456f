// The pass-list text format is the golden-file format of the compiler, so every field is pinned here
// against lines written by hand from the format's definition in core/pass/pass_text.h.
#include "core/pass/pass_text.h"

#include <gtest/gtest.h>

namespace mpshade::pass {
namespace {

TEST(PassText, DefaultStateIsAllOff) {
  EXPECT_EQ(format_pass_state({}), "blend=off mask=rgba stencil=off alpha=off depth=off");
}

TEST(PassText, EveryStateFieldIsSpelledOut) {
  PassState state;
  state.blend = {true, BlendEquation::add, BlendFactor::destination_colour, BlendFactor::zero};
  state.mask = {true, false, true, false};
  state.stencil = {true,
                   Comparison::equal,
                   1,
                   0x01,
                   0x02,
                   StencilOperation::keep,
                   StencilOperation::keep,
                   StencilOperation::replace};
  state.alpha_test = {true, Comparison::greater, 0.5};
  state.depth = {true, Comparison::equal, false};
  EXPECT_EQ(format_pass_state(state),
            "blend=add(dst_colour,zero) mask=r-b- stencil=equal(ref=0x01,read=0x01,write=0x02;keep,keep,replace) "
            "alpha=greater(0.5) depth=equal");
}

TEST(PassText, MinAndMaxBlendsPrintNoFactors) {
  PassState state;
  state.blend = {true, BlendEquation::max, BlendFactor::one, BlendFactor::one};
  EXPECT_EQ(format_pass_state(state).substr(0, 10), "blend=max ");
}

TEST(PassText, ProgramListsTablesThenNumberedPasses) {
  PassProgram program;
  program.texture_variable_count = 1;
  program.stencil_bits_used = 0x01;
  program.lookup_tables.push_back({"user table greentable", 2, {}});

  GeomPass texture;
  texture.source = TextureLookup{"noise", scene::Matrix4::scale(0.5, 0.5, 0.5)};
  texture.state.depth = {true, Comparison::equal, false};
  texture.origin = {"marble.isl", 7};
  program.passes.emplace_back(texture);

  GeomPass add = texture;
  add.source = ConstantColour{{0.25, 0.5, 0.75, 1}, -1};
  add.state.blend = {true, BlendEquation::add, BlendFactor::one, BlendFactor::one};
  add.origin.line = 8;
  program.passes.emplace_back(add);

  program.passes.emplace_back(CopyPass{ChannelLookup{0}, {}, {"marble.isl", 9}});
  program.passes.emplace_back(CopyTexturePass{0, {"marble.isl", 10}});
  program.passes.emplace_back(ClearPass{0x01, {}});

  EXPECT_EQ(format_pass_program(program),
            "# mpshade passes: 5 passes, 1 texture variables, 1 lookup tables, stencil bits 0x01\n"
            "table 0 size=2 user table greentable\n"
            "  0 geom    cover=geometry source=texture(\"noise\" [0.5 0 0 0; 0 0.5 0 0; 0 0 0.5 0; 0 0 0 1]) "
            "blend=off mask=rgba stencil=off alpha=off depth=equal  @marble.isl:7\n"
            "  1 geom    cover=geometry source=constant(0.25 0.5 0.75 1) blend=add(one,one) mask=rgba stencil=off "
            "alpha=off depth=equal  @marble.isl:8\n"
            "  2 copy    op=lookup(table 0) blend=off mask=rgba stencil=off alpha=off depth=off  @marble.isl:9\n"
            "  3 copytex variable=0  @marble.isl:10\n"
            "  4 clear   stencil=0x01  @compiler\n");
}

TEST(PassText, SourcesAndOperations) {
  EXPECT_NE(
      format_pass(GeomPass{Lighting{LightingTerm::specular, 30, {}}, Coverage::bounding_box_under_stencil, {}, {}})
          .find("cover=bbox source=specular(30)"),
      std::string::npos);
  EXPECT_NE(format_pass(GeomPass{Lighting{LightingTerm::diffuse, 0, {std::vector<int>{0, 2}, Colour{1, 1, 1, 1}}},
                                 Coverage::object_geometry,
                                 {},
                                 {}})
                .find("source=diffuse lights=[0 2] light_colour(1 1 1 1) "),
            std::string::npos);
  EXPECT_NE(format_pass(GeomPass{ConstantColour{{}, 3}, {}, {}, {}}).find("source=constant(parameter 3)"),
            std::string::npos);
  EXPECT_NE(format_pass(GeomPass{TextureLookup{"t", scene::Matrix4::identity(), {0.5, 0.5, 0.5, 1}}, {}, {}, {}})
                .find("source=texture(\"t\" identity modulate(0.5 0.5 0.5 1))"),
            std::string::npos);
  EXPECT_NE(format_pass(CopyPass{ColourMatrix{scene::Matrix4::identity(), {0.1, 0, 0, 0}}, {}, {}})
                .find("op=matrix(identity bias(0.1 0 0 0))"),
            std::string::npos);
  EXPECT_NE(format_pass(QueryPass{{}, 2, 1000, {"loop.islp", 4}}).find("jump=2 max_iterations=1000  @loop.islp:4"),
            std::string::npos);
}

// A shader pass: its line, then each node and the statements (blocks two spaces deeper), as pass_text.h says.
TEST(PassText, ShaderPassPrintsItsNodesAndNestedStatements) {
  ShaderPass shader;
  shader.state.depth = {true, Comparison::equal, false};
  shader.origin = {"s.isl", 2};
  FragmentNode read;
  read.source = TextureLookup{"a \"b\"", scene::Matrix4::identity()};
  FragmentNode clamp;
  clamp.operation = FragmentOperation::clamp;
  clamp.operands = {0, -1};
  FragmentNode masked;
  masked.operation = FragmentOperation::masked;
  masked.operands = {1, 0};
  masked.mask = 0x9;
  shader.program.nodes = {read, clamp, masked};
  shader.program.registers = 1;
  FragmentLoop loop{{{2, Comparison::less, 0.5, -1}, {{false, {0, Comparison::greater_equal, 0, 1}}}},
                    {FragmentAssign{2, {"s.isl", 5}}},
                    12,
                    {"s.isl", 4}};
  shader.program.body = {FragmentAssign{1, {"s.isl", 2}}, FragmentSave{0, {}},
                         FragmentIf{{{0, Comparison::equal, 1, -1}, {}}, {}, {loop}, {"s.isl", 3}}};
  EXPECT_EQ(format_pass(shader),
            "shader  nodes=3 registers=1 blend=off mask=rgba stencil=off alpha=off depth=equal  @s.isl:2\n"
            "      n0 = texture(\"a \\\"b\\\"\" identity)\n"
            "      n1 = clamp(n0)\n"
            "      n2 = masked(n1, n0 mask=0x09)\n"
            "      FB = n1  @s.isl:2\n"
            "      register(0) = FB  @compiler\n"
            "      if FB[r] equal 1 {  @s.isl:3\n"
            "      } else {\n"
            "        while FB[b] less 0.5 || FB[r] gequal parameter 1 max_iterations=12 {  @s.isl:4\n"
            "          FB = n2  @s.isl:5\n"
            "        }\n"
            "      }");
}

// A stages pass: one line a unit, the arguments its function reads, the constant only when one of them reads it.
TEST(PassText, StagesPassPrintsOneLineAUnit) {
  CombinerPass stages;
  stages.coverage = Coverage::bounding_box_under_stencil;
  stages.primary_colour = ConstantColour{{0.25, 0.5, 1, 1}, -1};
  CombinerStage first;
  first.function = CombineFunction::add_signed;
  first.arguments = {CombineArgument{CombineSource::previous, CombineOperand::one_minus_alpha},
                     CombineArgument{CombineSource::constant, CombineOperand::colour},
                     CombineArgument{CombineSource::constant, CombineOperand::colour}};
  first.constant = ConstantColour{{}, 2};
  first.alpha_scale = 2;
  first.texture = RestoreVariable{3};
  CombinerStage second;  // replace(previous): its unused arguments read the constant, which is not printed
  second.arguments[1] = CombineArgument{CombineSource::constant, CombineOperand::alpha};
  stages.stages = {first, second};
  EXPECT_EQ(format_pass(stages),
            "stages  cover=bbox primary=constant(0.25 0.5 1 1) blend=off mask=rgba stencil=off alpha=off depth=off"
            "  @compiler\n"
            "      unit 0: add_signed(1-previous.a, constant) scale=1,2 constant=constant(parameter 2) "
            "texture=variable(3)\n"
            "      unit 1: replace(previous) texture=none");
}

// A glsl program's tables are binary32 whatever the framebuffer: the header says so.
TEST(PassText, TablesInBinary32AreInTheHeader) {
  PassProgram program;
  program.tables_in_binary32 = true;
  EXPECT_EQ(format_pass_program(program),
            "# mpshade passes: 0 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00, binary32 tables\n");
}

}  // namespace
}  // namespace mpshade::pass
