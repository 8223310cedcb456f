// isl+ math on varying values (core/select/math_tables.h, core/ir/value_ranges.h): the pass shapes and
// tables of small shaders, derived by hand; table contents against std:: math; deduplication; --lut-size;
// what the range analysis concludes through conditionals, loops, colour matrices and lighting; and every
// user error, which names the line and says what to do.
#include "core/select/math_tables.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/unit/select/compile_source.h"
#include "core/pass/pass_text.h"

namespace mpshade::select {
namespace {

using testing::Compiled;
using testing::program_of;

Compiled compile(const std::string& body, Precision precision = Precision::fp32, SelectionOptions options = {}) {
  options.precision = precision;
  return testing::compile_source(body, options, {}, "m.islp");
}

template <class T>
bool is(const pass::Pass& p) {
  return std::holds_alternative<T>(p);
}
template <class Operation>
bool is_copy(const pass::Pass& p) {
  const auto* copy = std::get_if<pass::CopyPass>(&p);
  return copy && std::holds_alternative<Operation>(copy->operation);
}

TEST(MathTables, SqrtOfATextureIsADrawAndALookup) {
  // texture() is in [0, 1], the table's own domain: no range reduction, one lookup.
  for (Precision precision : all_precisions) {
    Compiled c = compile("surface s() { FB = sqrt(texture(\"ramp\")); }", precision);
    const pass::PassProgram& p = program_of(c);
    ASSERT_EQ(p.passes.size(), 2u) << precision << "\n" << pass::format_pass_program(p);
    EXPECT_TRUE(is<pass::GeomPass>(p.passes[0]));
    ASSERT_TRUE(is_copy<pass::ChannelLookup>(p.passes[1]));
    ASSERT_EQ(p.lookup_tables.size(), 1u);
    const pass::LookupTable& table = p.lookup_tables[0];
    EXPECT_EQ(table.function, "sqrt(x) on [0, 1]");
    const int size = precision == Precision::rgba8 ? 256 : 1024;  // the documented defaults
    ASSERT_EQ(table.size, size);
    for (int i : {0, 1, size / 3, size - 1})
      EXPECT_DOUBLE_EQ(table.entries[0][static_cast<std::size_t>(i)], std::sqrt(i / double(size - 1))) << i;
  }
}

TEST(MathTables, RangeReductionMapsTheArgumentsIntervalOntoTheTable) {
  // ramp − noise is in [−1, 1]: draw, subtract blend, ScaleBias(½, ½) onto [0, 1], the lookup.
  Compiled c = compile("surface s() { FB = exp(texture(\"ramp\") - texture(\"noise\")); }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.passes.size(), 4u) << pass::format_pass_program(p);
  ASSERT_TRUE(is_copy<pass::ScaleBias>(p.passes[2]));
  const auto& reduce = std::get<pass::ScaleBias>(std::get<pass::CopyPass>(p.passes[2]).operation);
  EXPECT_EQ(reduce.scale, (pass::Colour{0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(reduce.bias, (pass::Colour{0.5, 0.5, 0.5, 0.5}));
  EXPECT_TRUE(is_copy<pass::ChannelLookup>(p.passes[3]));
  ASSERT_EQ(p.lookup_tables.size(), 1u);
  EXPECT_EQ(p.lookup_tables[0].function, "exp(x) on [-1, 1]");
  EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[1].front(), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[1].back(), std::exp(1.0));
}

TEST(MathTables, AffineArgumentFoldsIntoTheRangeReduction) {
  // texture·2 − 1 is in [−1, 1] (alpha too: the float converts to a colour by replication); the reduction
  // (x + 1)/2 undoes it, so the table reads the texture itself: a draw and a lookup, no ScaleBias.
  Compiled fp32 = compile("surface s() { FB = exp(texture(\"ramp\") * 2 - 1); }");
  const pass::PassProgram& p = program_of(fp32);
  ASSERT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  EXPECT_TRUE(is_copy<pass::ChannelLookup>(p.passes[1]));
  EXPECT_EQ(p.lookup_tables[0].function, "exp(x) on [-1, 1]");
  // texture·4 + 1 in [1, 5]: the reduction (x − 1)/4 composes with it into the identity as well.
  Compiled shifted = compile("surface s() { FB = sqrt(texture(\"ramp\") * 4 + 1); }");
  EXPECT_EQ(program_of(shifted).passes.size(), 2u) << pass::format_pass_program(program_of(shifted));
  // At rgba8 each intermediate store clamps, so clamp(2t) − 1 is computed as written: draw (with GL_MODULATE),
  // subtract, lookup over [0, 1] (no reduction).
  Compiled rgba8 = compile("surface s() { FB = exp(texture(\"ramp\") * 2 - 1); }", Precision::rgba8);
  EXPECT_EQ(program_of(rgba8).passes.size(), 3u) << pass::format_pass_program(program_of(rgba8));
}

TEST(MathTables, TablesAreBuiltOncePerFunctionDomainAndSize) {
  // Two square roots over [0, 1]: one table. sqrt(noise) is computed and saved (2 + 1), sqrt(ramp) computed
  // (2), then an add blend restores the saved one: 6 passes.
  Compiled same = compile("surface s() { FB = sqrt(texture(\"ramp\")) + sqrt(texture(\"noise\")); }");
  const pass::PassProgram& p = program_of(same);
  EXPECT_EQ(p.lookup_tables.size(), 1u) << pass::format_pass_program(p);
  EXPECT_EQ(p.passes.size(), 6u) << pass::format_pass_program(p);
  // Another domain, another table; another function on the same domain, another table.
  Compiled domains = compile("surface s() { FB = sqrt(texture(\"ramp\")) + sqrt(texture(\"ramp\") * .5); }");
  EXPECT_EQ(program_of(domains).lookup_tables.size(), 2u);
  Compiled functions = compile("surface s() { FB = sqrt(texture(\"ramp\")) + sin(texture(\"ramp\")); }");
  EXPECT_EQ(program_of(functions).lookup_tables.size(), 2u);
  // Nothing allocated that the shader does not use: no math, no table.
  Compiled none = compile("surface s() { FB = texture(\"ramp\") * 2; }");
  EXPECT_TRUE(program_of(none).lookup_tables.empty());
}

TEST(MathTables, LutSizeSetsEveryTablesSize) {
  for (Precision precision : all_precisions) {
    SelectionOptions options;
    options.lut_size = 64;
    Compiled c =
        compile("surface s() { FB = pow(texture(\"ramp\"), 2.2) + cos(texture(\"noise\")); }", precision, options);
    const pass::PassProgram& p = program_of(c);
    ASSERT_EQ(p.lookup_tables.size(), 2u) << precision;
    for (const pass::LookupTable& table : p.lookup_tables) {
      EXPECT_EQ(table.size, 64) << table.function;
      EXPECT_EQ(table.entries[0].size(), 64u) << table.function;
    }
    EXPECT_EQ(p.lookup_tables[0].function, "pow(x, 2.2) on [0, 1]");
    EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[2][21], std::pow(21 / 63.0, 2.2));
  }
}

TEST(MathTables, UnboundedArgumentIsAnErrorNamingTheLineAndTheRemedy) {
  // A parameter can change without recompiling, so texture·k has no bound at fp32 (at rgba8 the store clamps).
  const char* unbounded = "surface s(parameter color k = 1) {\n  FB = texture(\"ramp\") * k;\n  FB = sqrt(FB);\n}";
  Compiled c = compile(unbounded);
  EXPECT_FALSE(c.selection);
  EXPECT_NE(c.errors.find("m.islp:3: sqrt(x) of a varying value"), std::string::npos) << c.errors;
  EXPECT_NE(c.errors.find("unbounded (red channel: [-inf, inf]"), std::string::npos) << c.errors;
  EXPECT_NE(c.errors.find("clamp(x, 0, 4)"), std::string::npos) << c.errors;
  // Doing what the message says: clamp() is two blends (max, then min) and bounds the table's domain.
  Compiled bounded =
      compile("surface s(parameter color k = 1) {\n  FB = texture(\"ramp\") * k;\n  FB = sqrt(clamp(FB, 0, 4));\n}");
  ASSERT_EQ(program_of(bounded).lookup_tables.size(), 1u) << bounded.errors;
  EXPECT_EQ(program_of(bounded).lookup_tables[0].function, "sqrt(x) on [0, 4]");
}

TEST(MathTables, FunctionNotFiniteOverTheRangeIsAnError) {
  Compiled log_of_zero = compile("surface s() {\n  FB = log(texture(\"ramp\"));\n}");
  EXPECT_NE(log_of_zero.errors.find("m.islp:2: log(x) is infinite at x = 0, inside the argument's range [0, 1]"),
            std::string::npos)
      << log_of_zero.errors;
  Compiled asin_beyond_one = compile("surface s() {\n\n  FB = asin(texture(\"ramp\") * 2);\n}");
  EXPECT_NE(asin_beyond_one.errors.find("m.islp:3: asin(x) is undefined at x = "), std::string::npos)
      << asin_beyond_one.errors;
  // Kept away from 0, log is fine.
  EXPECT_TRUE(compile("surface s() { FB = log(max(texture(\"ramp\"), .01)); }").selection);
}

TEST(MathTables, RangesJoinAcrossBranchesAndWidenInGrowingLoops) {
  // then: [0, 2]; else: [0, .5]; after the if: [0, 2].
  Compiled joined =
      compile("surface s() { FB = texture(\"ramp\"); if (FB[0] > .5) FB *= 2; else FB *= .5; FB = sqrt(FB); }");
  ASSERT_EQ(program_of(joined).lookup_tables.size(), 1u) << joined.errors;
  EXPECT_EQ(program_of(joined).lookup_tables[0].function, "sqrt(x) on [0, 2]");
  // Halving stays in [0, 1] however often it runs; doubling has no bound.
  Compiled halving = compile("surface s() { FB = texture(\"ramp\"); while (FB[0] > .1) FB *= .5; FB = sqrt(FB); }");
  ASSERT_EQ(program_of(halving).lookup_tables.size(), 1u) << halving.errors;
  EXPECT_EQ(program_of(halving).lookup_tables[0].function, "sqrt(x) on [0, 1]");
  Compiled doubling =
      compile("surface s() {\n FB = texture(\"ramp\");\n while (FB[0] < .5) FB *= 2;\n FB = sqrt(FB);\n}");
  EXPECT_NE(doubling.errors.find("m.islp:4: sqrt(x) of a varying value"), std::string::npos) << doubling.errors;
  EXPECT_NE(doubling.errors.find("[0, inf]"), std::string::npos) << doubling.errors;
}

TEST(MathTables, ColourMatrixRangesArePerChannel) {
  // transform() negates red: red in [−1, 0], the others as the texture, [0, 1]. One table, per-channel domains.
  Compiled c = compile(
      "surface s() { FB = texture(\"ramp\"); FB = transform(matrix(-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1)); "
      "FB = exp(FB); }");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.lookup_tables.size(), 1u) << c.errors;
  EXPECT_EQ(p.lookup_tables[0].function, "exp(x) on r[-1, 0] g[0, 1] b[0, 1] a[0, 1]");
  EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[0].front(), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[1].front(), 1.0);
}

TEST(MathTables, LightingIsBoundedByTheLightsWhenTheSceneIsKnown) {
  Compiled unknown = compile("surface s() {\n  FB = sqrt(diffuse());\n}");
  EXPECT_NE(unknown.errors.find("m.islp:2: sqrt(x) of a varying value"), std::string::npos) << unknown.errors;
  SelectionOptions options;
  options.direct_light_sum = {1, 1, 1, 1};
  Compiled known = compile("surface s() {\n  FB = sqrt(diffuse());\n}", Precision::fp32, options);
  const pass::PassProgram& p = program_of(known);
  // diffuse() has alpha 1: that channel is one point and needs no range reduction; the others are [0, 1].
  EXPECT_EQ(p.passes.size(), 2u) << pass::format_pass_program(p);
  ASSERT_EQ(p.lookup_tables.size(), 1u);
  EXPECT_EQ(p.lookup_tables[0].function, "sqrt(x) on r[0, 1] g[0, 1] b[0, 1] a[1, 1]");
}

TEST(MathTables, AbsClampAndMixAreExactBlendArithmetic) {
  // abs(x) = max(x, 0 − x), x = texture − .5 (2 passes): x, saved (1), 0 − x (3), max blend (1) = 7 passes.
  Compiled absolute = compile("surface s() { FB = abs(texture(\"ramp\") - .5); }");
  EXPECT_TRUE(program_of(absolute).lookup_tables.empty());
  EXPECT_EQ(program_of(absolute).passes.size(), 7u) << pass::format_pass_program(program_of(absolute));
  // clamp(x, a, b) = min(max(x, a), b): the texture, a max blend, a min blend.
  Compiled clamped = compile("surface s() { FB = clamp(texture(\"ramp\"), .25, .75); }");
  EXPECT_EQ(program_of(clamped).passes.size(), 3u) << pass::format_pass_program(program_of(clamped));
  EXPECT_TRUE(
      compile("surface s() { FB = mix(texture(\"ramp\"), texture(\"noise\"), texture(\"checker\")); }").selection);
}

TEST(MathTables, VaryingDivisionIsAReciprocalTableAndANewtonStep) {
  // b = texture·½ + ½ in [½, 1]. fp32: a · (r · (2 − b · r)), r = Lookup(ScaleBias(b)), whose reduction
  // (b − ½)·2 folds with b into the texture itself: r is 2 passes (draw, lookup), b 2 (draw, add).
  // r saved: 2 + 1; 2 − b·r: r (2), b saved first (2 + 1), × (1), 2 − (1) = 7; × r (1); × a (1): 12 passes.
  const char* source = "surface s() { FB = texture(\"checker\") / (texture(\"ramp\") * .5 + .5); }";
  Compiled fp32 = compile(source);
  const pass::PassProgram& p = program_of(fp32);
  EXPECT_EQ(p.passes.size(), 12u) << pass::format_pass_program(p);
  ASSERT_EQ(p.lookup_tables.size(), 1u);
  EXPECT_EQ(p.lookup_tables[0].function, "1/x on [0.5, 1]");
  EXPECT_DOUBLE_EQ(p.lookup_tables[0].entries[0].front(), 2.0);
  // rgba8 stores [0, 1] only: the table holds ½/x, then × a and a scale by 2: b (2), ScaleBias, lookup, ×, scale.
  Compiled rgba8 = compile(source, Precision::rgba8);
  const pass::PassProgram& q = program_of(rgba8);
  EXPECT_EQ(q.passes.size(), 6u) << pass::format_pass_program(q);
  ASSERT_EQ(q.lookup_tables.size(), 1u);
  EXPECT_EQ(q.lookup_tables[0].function, "lo/x on [0.5, 1]");
  EXPECT_DOUBLE_EQ(q.lookup_tables[0].entries[0].back(), 0.5);
  ASSERT_TRUE(is_copy<pass::ScaleBias>(q.passes.back()));
  EXPECT_EQ(std::get<pass::ScaleBias>(std::get<pass::CopyPass>(q.passes.back()).operation).scale,
            (pass::Colour{2, 2, 2, 2}));
}

TEST(MathTables, DivisorWhoseRangeContainsZeroIsAnError) {
  Compiled c = compile("surface s() {\n  FB = texture(\"noise\");\n  FB /= texture(\"ramp\");\n}");
  EXPECT_NE(c.errors.find("m.islp:3: division by a value whose range [0, 1] (red channel) contains 0"),
            std::string::npos)
      << c.errors;
  EXPECT_NE(c.errors.find("max(b, 0.01)"), std::string::npos) << c.errors;
  EXPECT_TRUE(compile("surface s() { FB = texture(\"noise\"); FB /= max(texture(\"ramp\"), .01); }").selection);
}

TEST(MathTables, LengthIsTheSqrtTableOverTheSumOfSquares) {
  // a = ramp·2 − 1 in [−1, 1] per channel; a·a of two copies of a is a square, in [0, 1], so the sum of the
  // three squares is in [0, 3] and sqrt's table covers exactly that (no table of a negative argument).
  Compiled c = compile("surface s() {\n  FB = length(texture(\"ramp\") * 2 - 1);\n}");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.lookup_tables.size(), 1u) << c.errors;
  EXPECT_EQ(p.lookup_tables[0].function, "sqrt(x) on [0, 3]");
  // a twice (ramp×2 drawn, − 1: 2 passes each), the first saved (1), × the saved copy (1), the summing colour
  // matrix (1), the range reduction onto [0, 1] (1), the table (1): 9 passes.
  EXPECT_EQ(p.passes.size(), 9u) << pass::format_pass_program(p);
}

TEST(MathTables, NormalizeDividesByTheLengthRaisedToAnEighth) {
  // normalize(a) = a / sqrt(max(dot(a, a), 1/64)) with alpha 1 in the divisor: the sqrt table over [1/64, 3]
  // (alpha the single point 1), then the reciprocal table over the length's [1/8, √3] for the Newton division.
  Compiled c = compile("surface s() {\n  FB = normalize(texture(\"ramp\") * 2 - 1);\n}");
  const pass::PassProgram& p = program_of(c);
  ASSERT_EQ(p.lookup_tables.size(), 2u) << c.errors;
  EXPECT_EQ(p.lookup_tables[0].function, "sqrt(x) on r[0.015625, 3] g[0.015625, 3] b[0.015625, 3] a[1, 1]");
  EXPECT_EQ(p.lookup_tables[1].function,
            "1/x on r[0.125, 1.73205081] g[0.125, 1.73205081] b[0.125, 1.73205081] a[1, 1]");
  EXPECT_DOUBLE_EQ(p.lookup_tables[1].entries[0].front(), 8.0);
  // 43 passes: the Newton division copies its divisor (the length: 8 passes) and the table's result (IR trees).
  EXPECT_EQ(p.passes.size(), 43u);
}

TEST(MathTables, NoiseOfAVaryingColourIsAnError) {
  Compiled c = compile("surface s() {\n  FB = noise(texture(\"ramp\") * 2 - 1);\n}");
  EXPECT_FALSE(c.lowered);
  EXPECT_NE(c.errors.find("m.islp:2:8: error: noise() of a varying value is not lowered by mpshade yet: it "
                          "combines channels"),
            std::string::npos)
      << c.errors;
}

TEST(MathTables, TwoVaryingArgumentsOfATableFunctionAreAnError) {
  Compiled c = compile("surface s() {\n  FB = pow(texture(\"ramp\"), texture(\"noise\"));\n}");
  EXPECT_NE(c.errors.find("m.islp:2:8: error: pow() is computed by mpshade through a lookup table of one varying "
                          "argument; here 2 arguments vary per pixel"),
            std::string::npos)
      << c.errors;
}

}  // namespace
}  // namespace mpshade::select
