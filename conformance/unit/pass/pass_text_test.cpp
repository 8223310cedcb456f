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

}  // namespace
}  // namespace mpshade::pass
