// corpus/language/: one construct of the language per test — every FB operator, statement, data-class
// conversion, channel mask, built-in and relation — each in several value regimes (inside [0,1], exactly
// 0 and 1, beyond 1 for isl+) and on several geometries.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

namespace {

// The regimes a constant is tried in: inside, at the ends, beyond them (isl clamps on conversion).
const std::vector<double> value_regimes = {0, 0.25, 0.5, 1, 1.5, 3};
const std::vector<std::string> all_geometries = {"quad", "sphere", "torus", "cube", "cylinder", "plane"};
// Built-in textures with their value intervals (core/scene/README.md): sky's sun is 3.
struct BuiltinTexture {
  const char* name;
  double high;
};
const std::vector<BuiltinTexture> builtin_textures = {{"ramp", 1},   {"checker", 1}, {"grid", 1},  {"noise", 1},
                                                      {"bricks", 1}, {"sky", 3},     {"white", 1}, {"black", 1}};

const char* dialect_slug(bool isl_plus) { return isl_plus ? "islp" : "isl"; }

// A constant as isl sees it after the conversion to a varying colour: clamped to [0,1].
double converted(double value, bool isl_plus) { return isl_plus ? value : std::fmin(std::fmax(value, 0.0), 1.0); }

// A colour matrix (row vectors, core/scene/README.md) spelled as matrix(...).
Expression matrix_of(const std::array<double, 16>& rows) {
  return embedded::call("matrix", std::vector<Expression>(rows.begin(), rows.end()));
}
// Copies R into A (and keeps R, G, B): a texture's constant A of 1 becomes a channel that varies.
const std::array<double, 16> red_to_alpha = {1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};

// The start of most tests: FB = texture("ramp") — on the quad R = G = B = s, A = 1.
Operand ramp() { return drawn(embedded::texture("ramp")); }

// FB = c for a uniform colour c whose channels are `channels`. An isl+ constant with a channel outside [0,1]
// would draw one colour, and reading it again would spread rgba8's clamp; there the ramp is scaled by it instead
// (FB = texture("ramp"); FB *= c): the value still reaches FB, at s → 1 whole, the image varies, and rgba8's
// clamp of the operand is bounded (TrackedShader::note_operand). Returns the words the purpose gains.
std::string assign_constant(TrackedShader& shader, const Expression& constant, const std::vector<double>& channels,
                            bool isl_plus, double low, double high) {
  const bool outside = std::any_of(channels.begin(), channels.end(), [](double v) { return v < 0 || v > 1; });
  if (!isl_plus || !outside) {
    shader.assign(leaf(constant, low, high));
    return "";
  }
  shader.assign(drawn(embedded::texture("ramp")));
  Operand factor = leaf(constant, *std::min_element(channels.begin(), channels.end()),
                        *std::max_element(channels.begin(), channels.end()));
  factor.constant_channels = channels;
  shader.combine(AssignOp::multiply, factor);
  return " (as a factor of texture(\"ramp\"), so that the isl+ value varies over the image)";
}

void constants(Category& category) {
  for (bool isl_plus : {false, true}) {
    for (double value : value_regimes) {
      for (const char* form : {"float", "colour"}) {
        TrackedShader shader("constant", isl_plus);
        double shown = converted(value, isl_plus);
        bool replicated = std::string(form) == "float";
        Expression written = replicated ? Expression(value) : constant_colour(value, value / 2, 0, 1);
        // The colour form's alpha is 1 whatever the value.
        std::string how = assign_constant(
            shader, written,
            replicated ? std::vector<double>{shown, shown, shown, shown} : std::vector<double>{shown, shown / 2, 0, 1},
            isl_plus, 0, replicated ? shown : std::fmax(shown, 1.0));
        std::string purpose =
            std::string("FB = ") + (replicated ? "a float" : "a colour") + " constant " +
            std::to_string(value).substr(0, 4) +
            (isl_plus ? ": isl+ keeps it unclamped" : ": isl converts it to a varying colour, clamped to [0,1]") + how;
        category.add(
            make_case(std::string("constant_") + form + "_" + number_slug(value) + "_" + dialect_slug(isl_plus),
                      purpose, shader, isl_plus));
      }
    }
  }
  // The same constants on the other geometries: covered pixels only, the background stays (0,0,0,0).
  for (const std::string& geometry : all_geometries) {
    if (geometry == "quad") continue;
    for (double value : value_regimes) {
      bool isl_plus = value > 1;
      TrackedShader shader("constant_on", isl_plus);
      std::string how = assign_constant(shader, constant_colour(value, 0.5, 1 - std::fmin(value, 1.0), 1),
                                        {value, 0.5, 1 - std::fmin(value, 1.0), 1}, isl_plus, 0,
                                        std::fmax(value, 1.0));  // G 0.5, A 1
      category.add(
          make_case("constant_" + number_slug(value) + "_on_" + geometry + "_" + dialect_slug(isl_plus),
                    "FB = a constant colour on the " + geometry + ": written where the object covers the pixel" + how,
                    shader, isl_plus, geometry));
    }
  }
}

// FB op= constant for each operator, from each start value, with each operand regime.
void operators(Category& category) {
  struct Start {
    const char* slug;
    Operand value;
  };
  const std::vector<Start> starts = {{"ramp", ramp()},
                                     // R, G, B zero; A 1/2, so that no result is the background itself
                                     {"zero", leaf(constant_colour(0, 0, 0, 0.5), 0, 0.5)},
                                     {"one", leaf(constant_colour(1, 1, 1, 1), 1, 1)},
                                     {"checker", drawn(embedded::texture("checker"))}};
  const std::vector<std::pair<AssignOp, const char*>> ops = {{AssignOp::add, "add"},
                                                             {AssignOp::subtract, "subtract"},
                                                             {AssignOp::multiply, "multiply"},
                                                             {AssignOp::divide, "divide"}};
  for (bool isl_plus : {false, true}) {
    for (const auto& [op, op_name] : ops) {
      for (const Start& start : starts) {
        for (double operand : {0.0, 0.25, 1.0, 2.0}) {
          if (op == AssignOp::divide && operand == 0) continue;  // division by zero is an extremes test
          if (op == AssignOp::divide && !isl_plus) continue;     // FB /= is an isl+ extension
          TrackedShader shader("op", isl_plus);
          shader.assign(start.value);
          double shown = converted(operand, isl_plus);
          // /= d is × 1/d (the lowering's own rule); isl converts d first, so d = 2 is clamped to 1.
          double factor = op == AssignOp::divide ? 1 / (isl_plus ? operand : shown) : shown;
          Operand constant = leaf(Expression(operand), std::fmin(factor, shown), std::fmax(factor, shown));
          constant.constant_channels = {factor};  // what multiplies FB (rgba8 may clamp it)
          shader.combine(op, constant);
          std::string purpose = std::string("FB ") + lang::ast::assign_op_spelling(op) + " " +
                                std::to_string(operand).substr(0, 4) + " from FB = " + start.slug +
                                (isl_plus ? " (isl+: no clamp)" : " (isl: operand and result clamped to [0,1])");
          category.add(make_case(std::string("op_") + op_name + "_" + start.slug + "_" + number_slug(operand) + "_" +
                                     dialect_slug(isl_plus),
                                 purpose, shader, isl_plus));
        }
      }
    }
  }
  // The operators on every geometry, with textures that vary across the surface.
  for (const std::string& geometry : all_geometries) {
    for (const auto& [op, op_name] : ops) {
      for (const char* texture : {"noise", "bricks"}) {
        const bool isl_plus = op == AssignOp::divide;  // FB /= is an isl+ extension
        TrackedShader shader("op_on", isl_plus);
        shader.assign(drawn(embedded::texture(texture)));
        shader.combine(op, isl_plus ? leaf(Expression(2), 0.5, 0.5) : leaf(constant_colour(0.5, 0.25, 0.75, 1)));
        category.add(make_case(std::string("op_") + op_name + "_" + texture + "_on_" + geometry,
                               std::string("FB ") + lang::ast::assign_op_spelling(op) + " a constant over texture(\"" +
                                   texture + "\") on the " + geometry + ": per-channel arithmetic off the quad",
                               shader, isl_plus, geometry));
      }
    }
  }
}

void channel_masks(Category& category) {
  const std::vector<std::string> masks = {"r", "g", "b", "a", "rg", "gb", "ba", "ra", "rgb", "gba", "rba"};
  const std::vector<std::pair<AssignOp, const char*>> ops = {{AssignOp::assign, "assign"},
                                                             {AssignOp::add, "add"},
                                                             {AssignOp::subtract, "subtract"},
                                                             {AssignOp::multiply, "multiply"}};
  for (const std::string& mask : masks) {
    for (const auto& [op, op_name] : ops) {
      for (const char* start : {"ramp", "checker"}) {
        TrackedShader shader("mask", false);
        shader.assign(drawn(embedded::texture(start)));
        // FB.rgb = c over a texture whose A is 1 would leave one colour: copy R into A first, so the kept channel
        // varies.
        if (mask == "rgb" && op == AssignOp::assign) shader.transform(matrix_of(red_to_alpha), red_to_alpha);
        Operand value = leaf(constant_colour(0.75, 0.5, 0.25, 0.125), 0.125, 0.75);
        if (op == AssignOp::assign) {
          shader.assign(value, mask);
        } else {
          shader.combine(op, value, mask);
        }
        category.add(make_case("mask_" + mask + "_" + op_name + "_" + start,
                               std::string("FB.") + mask + " " + lang::ast::assign_op_spelling(op) +
                                   " a colour over texture(\"" + start + "\"): only the masked channels change",
                               shader, false));
      }
    }
  }
}

// Uniform and parameter values used as varying colours: the conversion and isl's clamp.
void conversions(Category& category) {
  for (bool isl_plus : {false, true}) {
    for (double value : {-1.0, -0.25, 0.0, 0.5, 1.0, 1.25, 8.0}) {
      // uniform float variable → varying colour
      {
        TrackedShader shader("uniform_to_varying", isl_plus);
        Expression u = shader.builder().declare(DataClass::uniform, BaseType::float_, "u", Expression(value));
        double shown = converted(value, isl_plus);
        std::string how = assign_constant(shader, u, {shown, shown, shown, shown}, isl_plus, shown, shown);
        category.add(make_case("convert_uniform_float_" + number_slug(value) + "_" + dialect_slug(isl_plus),
                               "a uniform float variable assigned to FB: replicated to four channels" +
                                   std::string(isl_plus ? ", unclamped (isl+)" : ", clamped to [0,1] (isl)") + how,
                               shader, isl_plus));
      }
      // parameter float set from the scene → varying colour, multiplied into a texture
      {
        TrackedShader shader("parameter_to_varying", isl_plus);
        Expression p = shader.parameter(BaseType::float_, "p", Expression(0.5));
        double shown = converted(value, isl_plus);
        shader.assign(ramp());
        shader.combine(AssignOp::multiply, leaf(p, shown, shown));  // the scene sets p (below)
        Case test = make_case("convert_parameter_float_" + number_slug(value) + "_" + dialect_slug(isl_plus),
                              "FB *= a parameter float set by the scene: parameter to varying conversion" +
                                  std::string(isl_plus ? " (isl+)" : " with isl's clamp"),
                              shader, isl_plus);
        char setting[48];
        std::snprintf(setting, sizeof setting, "p=%g", value);
        test.file.parameters.emplace_back(setting);
        category.add(std::move(test));
      }
      // parameter colour → FB += it
      {
        TrackedShader shader("parameter_colour", isl_plus);
        Expression p = shader.parameter(BaseType::color, "c", constant_colour(value, value / 2, value / 4, 1));
        double shown = converted(value, isl_plus);
        shader.assign(leaf(constant_colour(0.125, 0.125, 0.125, 0.125), 0.125, 0.125));
        Operand colour = leaf(p, std::fmin(shown / 4, 0.0), std::fmax(std::fmax(shown, 1.0), 0.0));
        colour.constant_channels = {shown, converted(value / 2, isl_plus), converted(value / 4, isl_plus), 1};
        shader.combine(AssignOp::add, colour);
        category.add(make_case("convert_parameter_colour_" + number_slug(value) + "_" + dialect_slug(isl_plus),
                               "FB += a parameter colour (its default): per-channel conversion" +
                                   std::string(isl_plus ? " (isl+)" : ", each channel clamped (isl)"),
                               shader, isl_plus));
      }
      // uniform float in a colour expression: float → colour replicated inside uniform arithmetic
      {
        TrackedShader shader("float_to_colour", isl_plus);
        Expression c = shader.builder().declare(DataClass::uniform, BaseType::color, "c",
                                                constant_colour(0.25, 0.5, 0.75, 1) * Expression(value));
        double shown = converted(value, isl_plus);
        std::string how = assign_constant(shader, c, {0.25 * shown, 0.5 * shown, 0.75 * shown, shown}, isl_plus,
                                          std::fmin(shown * 0.25, 0.0), std::fmax(shown, 0.0));
        category.add(make_case("convert_float_times_colour_" + number_slug(value) + "_" + dialect_slug(isl_plus),
                               "a uniform colour times a float (float → colour, replicated) assigned to FB" + how,
                               shader, isl_plus));
      }
    }
  }
}

// The math built-ins on uniform arguments: folded at compile time, the result converted to a colour.
void uniform_math(Category& category) {
  struct Math {
    const char* name;
    int arity;
    std::vector<std::vector<double>> regimes;  // argument lists: inside [0,1], at the ends, beyond
  };
  const std::vector<Math> functions = {
      {"abs", 1, {{0.25}, {0}, {-1}, {-3}}},
      {"acos", 1, {{0.5}, {1}, {0}, {-1}}},
      {"asin", 1, {{0.5}, {1}, {0}, {-0.5}}},
      {"atan", 1, {{0.5}, {0}, {4}, {-4}}},
      {"atan", 2, {{0.5, 1}, {1, 0}, {0, 1}, {-1, -1}}},
      {"ceil", 1, {{0.25}, {0}, {1}, {2.5}}},
      {"clamp", 3, {{0.5, 0, 1}, {-1, 0, 1}, {2, 0, 1}, {0.75, 0.25, 0.5}}},
      {"cos", 1, {{0.5}, {0}, {3.14159}, {10}}},
      {"exp", 1, {{0.5}, {0}, {-1}, {2}}},
      {"floor", 1, {{0.75}, {1}, {0}, {2.5}}},
      {"log", 1, {{0.5}, {1}, {2.718281828}, {100}}},
      {"max", 2, {{0.25, 0.75}, {0, 1}, {1, 0}, {2, 3}}},
      {"min", 2, {{0.25, 0.75}, {0, 1}, {1, 0}, {2, 3}}},
      {"mod", 2, {{0.75, 0.5}, {1, 1}, {0, 1}, {5.5, 2}}},
      {"pow", 2, {{0.5, 2}, {0, 1}, {1, 8}, {2, 3}}},
      {"round", 1, {{0.5}, {0.25}, {1}, {2.5}}},
      {"sign", 1, {{0.5}, {0}, {-2}, {3}}},
      {"sin", 1, {{0.5}, {0}, {1.5708}, {-1}}},
      {"smoothstep", 3, {{0, 1, 0.5}, {0, 1, 0}, {0, 1, 1}, {0.25, 0.75, 2}}},
      {"sqrt", 1, {{0.25}, {0}, {1}, {9}}},
      {"step", 2, {{0.5, 0.75}, {0.5, 0.25}, {0, 0}, {1, 2}}},
      {"tan", 1, {{0.5}, {0}, {1}, {-0.5}}},
  };
  for (const Math& function : functions) {
    int regime_index = 0;
    for (const std::vector<double>& arguments : function.regimes) {
      for (bool isl_plus : {false, true}) {
        if (isl_plus && regime_index != 3) continue;  // isl+ only where values may leave [0,1]
        TrackedShader shader("uniform_math", isl_plus);
        std::vector<Expression> call_arguments(arguments.begin(), arguments.end());
        Expression value = embedded::call(function.name, call_arguments);
        Expression u = shader.builder().declare(DataClass::uniform, BaseType::float_, "u", value);
        // The channels are (v, v/2, v/4, 0.5) for the function's value v, clamped in isl (A = 0.5: neither the
        // background nor opaque black).
        double v = spec_math(function.name, arguments);
        double low = std::fmin(v, 0.0), high = std::fmax(v, 1.0);
        std::string how =
            assign_constant(shader, constant_colour(0, 0, 0, 0.5) + u * constant_colour(1, 0.5, 0.25, 0),
                            {converted(v, isl_plus), converted(v / 2, isl_plus), converted(v / 4, isl_plus), 0.5},
                            isl_plus, isl_plus ? low : 0, isl_plus ? high : 1);
        std::string argument_slug;
        for (double argument : arguments) argument_slug += "_" + number_slug(argument);
        category.add(make_case(std::string("math_") + function.name + std::to_string(function.arity) + argument_slug +
                                   "_" + dialect_slug(isl_plus),
                               std::string(function.name) +
                                   "() on uniform arguments (folded at compile time) as a colour" +
                                   (regime_index == 0  ? ", arguments inside [0,1]"
                                    : regime_index < 3 ? ", arguments at the ends of [0,1]"
                                                       : ", arguments beyond [0,1]") +
                                   how,
                               shader, isl_plus));
      }
      ++regime_index;
    }
  }
}

// Uniform arithmetic of floats, colours and matrices, indexing, and uniform relations.
void uniform_arithmetic(Category& category) {
  struct Expr {
    const char* slug;
    const char* meaning;
    Expression value;  // a uniform colour expression with channels in [0,1]
  };
  Expression c = constant_colour(0.25, 0.5, 0.75, 1);
  Expression m = embedded::call("scale", {0.5, 0.25, 2});
  const std::vector<Expr> expressions = {
      {"float_sum", "uniform float +", Expression(0.25) + 0.5},
      {"float_difference", "uniform float −", Expression(0.75) - 0.5},
      {"float_product", "uniform float *", Expression(0.5) * 0.5},
      {"float_quotient", "uniform float /", Expression(0.75) / 3},
      {"float_negation", "unary − of a uniform float", -(-Expression(0.5))},
      {"precedence", "precedence: a + b * c − d / e", Expression(0.125) + Expression(0.25) * 2 - Expression(0.5) / 4},
      {"parentheses", "parentheses: (a + b) * c", (Expression(0.125) + 0.25) * 2},
      {"colour_sum", "uniform colour +", c + constant_colour(0.25, 0.25, 0, 0)},
      {"colour_difference", "uniform colour −", c - constant_colour(0.25, 0.25, 0.25, 0)},
      {"colour_product", "uniform colour * colour", c * c},
      {"colour_quotient", "uniform colour / float", c / 2},
      {"colour_channel", "a colour channel c[i] as a float", Expression(c[Expression(2)])},
      {"colour_channel_fraction", "a colour channel index is floor(i): c[1.75] is c[1]",
       Expression(c[Expression(1.75)])},
      {"matrix_row", "a matrix row m[i] as a colour", Expression(m[Expression(1)])},
      {"matrix_element", "a matrix element m[i][j] is element floor(4i + j)",
       Expression(m[Expression(0)][Expression(0)])},
      {"matrix_element_fraction",
       "m[1.25][0] is element floor(4 * 1.25 + 0) = m[1][1] = 0.25, not m[1][0] = 0 (spec V.A)",
       Expression(m[Expression(1.25)][Expression(0)])},
      {"matrix_product_row", "a row of a matrix product", Expression((m * m)[Expression(0)])},
      {"matrix_sum_row", "a row of a matrix sum", Expression((m + m)[Expression(1)] * 0.5)},
      {"matrix_difference_row", "a row of a matrix difference", Expression((m - m * 0.5)[Expression(2)] * 0.5)},
      {"time_and_frame", "the predefined frame and time (frame 0: both 0)",
       Expression(embedded::variable("time")) + 0.5},
      {"pi", "the predefined pi", Expression(embedded::variable("pi")) / 4},
  };
  for (const Expr& entry : expressions) {
    for (const std::string& geometry : {std::string("quad"), std::string("sphere")}) {
      TrackedShader shader("uniform_arithmetic", false);
      Expression u = entry.value;
      shader.assign(ramp());
      shader.combine(AssignOp::multiply, leaf(u));
      category.add(make_case(std::string("uniform_") + entry.slug + "_" + geometry,
                             std::string(entry.meaning) + " multiplied into texture(\"ramp\") on the " + geometry,
                             shader, false, geometry));
    }
  }
  // Uniform relations, each true and false, as the condition of a uniform if.
  struct Relation {
    const char* slug;
    Expression condition;
    bool holds;
  };
  Expression a(0.25), b(0.75);
  const std::vector<Relation> relations = {
      {"less_true", a < b, true},
      {"less_false", b < a, false},
      {"less_equal_true", a <= a, true},
      {"less_equal_false", b <= a, false},
      {"greater_true", b > a, true},
      {"greater_false", a > b, false},
      {"greater_equal_true", b >= b, true},
      {"greater_equal_false", a >= b, false},
      {"equal_true", a == a, true},
      {"equal_false", a == b, false},
      {"not_equal_true", a != b, true},
      {"not_equal_false", a != a, false},
      {"and_true", a < b && b > a, true},
      {"and_false", a < b && a > b, false},
      {"or_true", a > b || a < b, true},
      {"or_false", a > b || b < a, false},
      {"not_true", !(a > b), true},
      {"not_false", !(a < b), false},
      {"colour_equal_all", constant_colour(1, 2, 3, 4) == constant_colour(1, 2, 3, 4), true},
      {"colour_equal_one_differs", constant_colour(1, 2, 3, 4) == constant_colour(1, 2, 3, 5), false},
      {"colour_not_equal_any", constant_colour(1, 2, 3, 4) != constant_colour(1, 2, 3, 5), true},
      {"string_equal", embedded::string_literal("a") == embedded::string_literal("a"), true},
      {"string_not_equal", embedded::string_literal("a") != embedded::string_literal("a"), false},
  };
  for (const Relation& relation : relations) {
    TrackedShader shader("uniform_relation", false);
    shader.assign(leaf(constant_colour(0.25, 0.25, 0.25, 1)));
    shader.begin_if(relation.condition);
    shader.assign(ramp());
    shader.begin_else();
    shader.assign(drawn(embedded::texture("checker")));
    shader.end_if();
    category.add(make_case(std::string("relation_") + relation.slug,
                           std::string("uniform if on a relation that is ") + (relation.holds ? "true" : "false") +
                               ": the compiler takes one branch, the reference tests it per pixel",
                           shader, false));
  }
}

// Varying if on each relation, channel and a threshold between pixel values of the ramp.
void varying_relations(Category& category) {
  // On the 16-pixel quad the ramp's pixel values are (x + 0.5)/16: a threshold k/16 is 1/32 from every
  // one, far more than the error of the one store before the test (≤ 2⁻¹⁰ at fp16, 0.5/255 at rgba8), and
  // exact in binary16, so no pixel can take the other branch at any precision.
  const std::vector<std::pair<const char*, int>> relations = {
      {"greater", 0}, {"greater_equal", 1}, {"less", 2}, {"less_equal", 3}};
  for (const auto& [slug, which] : relations) {
    for (int channel = 0; channel < 3; ++channel) {
      for (int k : {0, 4, 8, 12, 16}) {
        TrackedShader shader("varying_relation", false);
        shader.assign(ramp());  // R = G = B = s: every colour channel can be the tested one
        double threshold = k / 16.0;
        Expression fb = fb_channel(channel);
        Expression condition = which == 0   ? fb > threshold
                               : which == 1 ? fb >= threshold
                               : which == 2 ? fb < threshold
                                            : fb <= threshold;
        shader.begin_if(condition);
        // Both paths scale the ramp (by colours that differ in R and B), so the image varies even at k = 0 and
        // k = 16, where every pixel takes one path.
        shader.combine(AssignOp::multiply, leaf(constant_colour(1, 0.5, 0, 1)));
        shader.begin_else();
        shader.combine(AssignOp::multiply, leaf(constant_colour(0.5, 0.5, 1, 1)));
        shader.end_if();
        category.add(make_case(std::string("varying_if_") + slug + "_channel" + std::to_string(channel) + "_at_" +
                                   std::to_string(k) + "_16",
                               std::string("varying if (FB[") + std::to_string(channel) + "] " + slug +
                                   " k/16) on the ramp: threshold between pixel values, at 0 and at 1 too",
                               shader, false));
      }
    }
  }
  // The alpha channel: ramp's alpha is 1, so a colour matrix copies red into alpha to give a channel to test.
  for (int k : {2, 7, 9, 14}) {
    TrackedShader shader("alpha_relation", false);
    shader.assign(ramp());
    shader.transform(matrix_of(red_to_alpha), red_to_alpha);
    shader.begin_if(fb_channel(3) > k / 16.0);
    shader.assign(leaf(constant_colour(0, 0, 1, 1)), "rgb");
    shader.end_if();
    category.add(make_case("varying_if_alpha_at_" + std::to_string(k) + "_16",
                           "varying if on FB[3] (alpha) after FB.a = texture: the alpha channel as the tested one",
                           shader, false));
  }
  // A parameter threshold (a hidden parameter in the compiler).
  for (double threshold : {0.25, 0.5, 0.75}) {
    TrackedShader shader("parameter_relation", false);
    Expression p = shader.parameter(BaseType::float_, "t", Expression(threshold));
    shader.assign(ramp());
    shader.begin_if(fb_channel(0) > p);
    shader.assign(leaf(constant_colour(1, 1, 0, 1)));
    shader.end_if();
    category.add(make_case("varying_if_parameter_threshold_" + number_slug(threshold),
                           "varying if (FB[0] > parameter t): the threshold is a parameter", shader, false));
  }
}

void textures(Category& category) {
  for (const BuiltinTexture& texture : builtin_textures) {
    for (const std::string& geometry : all_geometries) {
      for (bool isl_plus : {false, true}) {
        if (isl_plus && texture.high <= 1) continue;  // only sky differs between the dialects
        TrackedShader shader("texture", isl_plus);
        const std::string name = texture.name;
        std::string how;
        if (name == "white" || name == "black") {
          // One texel everywhere: read into the ramp (× white, + black), so that the image varies and a wrong
          // texel (or texture) changes it.
          shader.assign(ramp());
          shader.combine(name == "white" ? AssignOp::multiply : AssignOp::add, drawn(embedded::texture(name)));
          how = name == "white" ? ": FB = texture(\"ramp\"); FB *= it (1)"
                                : ": FB = texture(\"ramp\"); FB += it (0, A 1)";
        } else {
          shader.assign(drawn(embedded::texture(texture.name), 0, isl_plus ? texture.high : 1));
        }
        category.add(make_case(
            std::string("texture_") + texture.name + "_on_" + geometry + "_" + dialect_slug(isl_plus),
            std::string("texture(\"") + texture.name + "\") with the " + geometry + "'s texture coordinates" +
                (texture.high > 1 ? (isl_plus ? ", sun above 1 kept (isl+)" : ", sun clamped to 1 (isl)") : "") + how,
            shader, isl_plus, geometry));
      }
    }
  }
  // Texture coordinate matrices (the spec's xform).
  struct Xform {
    const char* slug;
    Expression matrix;
  };
  const std::vector<Xform> xforms = {
      {"scale2", embedded::call("scale", {2, 2, 1})},
      {"scale_half", embedded::call("scale", {0.5, 0.5, 1})},
      {"translate", embedded::call("translate", {0.25, 0.5, 0})},
      {"rotate", embedded::call("rotate", {0, 0, 1, 0.5})},
      {"product", embedded::call("scale", {2, 1, 1}) * embedded::call("translate", {0.125, 0, 0})},
      {"inverse", embedded::call("inverse", {embedded::call("scale", {0.5, 0.5, 1})})},
  };
  for (const Xform& xform : xforms) {
    for (const char* texture : {"checker", "noise", "bricks"}) {
      for (const std::string& geometry : {std::string("quad"), std::string("sphere")}) {
        TrackedShader shader("texture_xform", false);
        shader.assign(drawn(embedded::texture(texture, xform.matrix)));
        category.add(make_case(std::string("texture_") + texture + "_xform_" + xform.slug + "_on_" + geometry,
                               std::string("texture(\"") + texture + "\", " + xform.slug +
                                   " matrix): coordinates transformed before the lookup, on the " + geometry,
                               shader, false, geometry));
      }
    }
  }
}

// blend, over and under with operands of several alphas.
void compositing(Category& category) {
  struct Operands {
    const char* slug;
    Operand value;
  };
  const std::vector<Operands> operands = {{"opaque", leaf(constant_colour(0.75, 0.5, 0.25, 1))},
                                          {"half_alpha", leaf(constant_colour(0.75, 0.5, 0.25, 0.5))},
                                          {"clear", leaf(constant_colour(0.75, 0.5, 0.25, 0))},
                                          {"texture", drawn(embedded::texture("bricks"))}};
  for (const char* function : {"blend", "over", "under"}) {
    for (const Operands& given : operands) {
      for (const char* start : {"ramp", "half", "checker"}) {
        TrackedShader shader("composite", false);
        // isl takes FB, a variable or a uniform value as the operand: a texture goes through a variable.
        Operand operand = given.value;
        if (operand.drawn) {
          shader.assign(operand);
          operand = shader.save("layer");
        }
        if (std::string(start) == "half") {
          shader.assign(leaf(constant_colour(0.5, 0.5, 0.5, 0.5)));
        } else {
          shader.assign(drawn(embedded::texture(start)));
        }
        shader.fb_function(function, operand);
        Case test = make_case(std::string(function) + "_" + given.slug + "_over_" + start,
                              std::string("FB = ") + function + "(FB, " + given.slug + " colour) from " + start +
                                  ": the compositing built-in's formula",
                              shader, false);
        // (From the constant start "half" the ramp is mixed in afterwards, so that one varies.)
        if (std::string(function) == "under" && std::string(given.slug) == "opaque" && std::string(start) != "half")
          test.file.constant =
              "under() of an opaque colour is that colour (FB·(1 − 1) + v·1): the test is that FB "
              "contributes nothing";
        category.add(std::move(test));
      }
    }
  }
}

// transform(FB, m) with matrices of several norms, in isl (clamped) and isl+.
void transforms(Category& category) {
  struct ColourMatrix {
    const char* slug;
    const char* meaning;
    Expression matrix;
    std::array<double, 16> rows;  // its value (core/scene/README.md: row vectors, translation in the last row)
  };
  auto m = matrix_of;
  const std::array<double, 16> grey = {0.25, 0.25, 0.25, 0, 0.5, 0.5, 0.5, 0, 0.25, 0.25, 0.25, 0, 0, 0, 0, 1};
  const std::array<double, 16> swap = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  const std::array<double, 16> alpha = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
  // (r, g, b, a) → (r, g/2 + a/2, b/4, b/2 + a/4): the ramp's (s, s, s, 1) becomes (s, s/2 + 1/2, s/4, s/2 + 1/4),
  // every channel in [0,1] and different; no negative entry, so the tracked interval stays [0,1] (gain 1).
  const std::array<double, 16> spread = {1, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.25, 0.5, 0, 0.5, 0, 0.25};
  const double c = std::cos(0.5), s = std::sin(0.5);
  const std::vector<ColourMatrix> matrices = {
      {"identity",
       "identity",
       m({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}),
       {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}},
      {"grey", "luminance to every colour channel", m(grey), grey},
      {"swap", "channel swap r↔b", m(swap), swap},
      {"alpha_to_rgb", "alpha into every channel", m(alpha), alpha},
      {"scale_half",
       "scale(0.5, 0.5, 0.5)",
       embedded::call("scale", {0.5, 0.5, 0.5}),
       {0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1}},
      {"scale_two",
       "scale(2, 2, 2): beyond 1",
       embedded::call("scale", {2, 2, 2}),
       {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1}},
      {"translate",
       "translate: adds the last row (alpha = 1)",
       embedded::call("translate", {0.25, -0.25, 0.5}),
       {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.25, -0.25, 0.5, 1}},
      // rotate(x, y, z, r) for row vectors (core/lang/README.md decision 19): about z, (1,0,0) → (c, s, 0).
      {"rotate",
       "rotate about z by 0.5 rad",
       embedded::call("rotate", {0, 0, 1, 0.5}),
       {c, s, 0, 0, -s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}},
      {"negate",
       "negation (isl: clamps to 0)",
       embedded::call("scale", {-1, -1, -1}),
       {-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}},
  };
  for (const ColourMatrix& matrix : matrices) {
    for (bool isl_plus : {false, true}) {
      for (const char* start : {"ramp", "bricks"}) {
        TrackedShader shader("transform", isl_plus);
        shader.assign(drawn(embedded::texture(start)));
        // The textures have R = G = B (ramp) or A = 1 (both): spread them first so that every channel differs and
        // A varies, or a channel swap, alpha_to_rgb or negation (A kept) would draw one colour.
        shader.transform(m(spread), spread);
        shader.transform(matrix.matrix, matrix.rows);
        category.add(make_case(std::string("transform_") + matrix.slug + "_" + start + "_" + dialect_slug(isl_plus),
                               std::string("FB = transform(FB, ") + matrix.meaning + ") on texture(\"" + start +
                                   "\") spread over the channels by a first transform" +
                                   (isl_plus ? " (isl+: unclamped)" : " (isl: clamped)"),
                               shader, isl_plus));
      }
    }
  }
}

// lookup(FB, table) with float and colour tables of several sizes and shapes, at the table's edges.
void lookups(Category& category) {
  struct Shape {
    const char* slug;
    double (*f)(double);
  };
  const std::vector<Shape> shapes = {{"identity", [](double x) { return x; }},
                                     {"invert", [](double x) { return 1 - x; }},
                                     {"square", [](double x) { return x * x; }},
                                     {"step", [](double x) { return x < 0.5 ? 0.0 : 1.0; }}};
  for (const Shape& shape : shapes) {
    for (int size : {2, 3, 16, 256}) {
      for (const char* start : {"ramp", "checker"}) {
        TrackedShader shader("lookup", false);
        std::vector<Expression> entries;
        // The checker's A of 1 would go through a table that ends at 0 (invert) to the background's 0 wherever
        // its R is 1 too: A = 1/2 first keeps those pixels drawn. The step's transition lies at 1/2 (between
        // the two middle entries), so there A = 3/4, on its flat upper part, keeps them drawn instead.
        const bool checker = std::string(start) == "checker";
        const double checker_alpha = std::string(shape.slug) == "step" ? 0.75 : 0.5;
        // The values the lookup can see: the 16×16 quad's ramp is s = (i + 0.5)/16 at its pixel centres (A = 1),
        // the checker is 0 or 1 (its samples fall inside the 8-texel squares) with A as above. Each is one
        // stored texture read, off by at most 1/255 at rgba8 (a half-level rounding and the read-back) and
        // 2⁻¹⁰ at fp16: `margin` covers both. The slope that amplifies that error is the steepest table segment
        // those inputs can reach, not the whole table's (the 256-entry step rises by 255 between entries 127 and
        // 128, which the ramp's pixel centres miss by 0.029 and the checker by 1/2: its lookups read flat parts).
        std::vector<double> inputs = checker ? std::vector<double>{0, 1, checker_alpha} : std::vector<double>{1};
        if (!checker)
          for (int i = 0; i < 16; ++i) inputs.push_back((i + 0.5) / 16);
        const double margin = 2.0 / 255;
        double slope = 0, previous = shape.f(0);
        for (int i = 0; i < size; ++i) {
          double value = shape.f(static_cast<double>(i) / (size - 1));
          entries.emplace_back(value);
          const double segment_low = static_cast<double>(i - 1) / (size - 1),
                       segment_high = segment_low + 1.0 / (size - 1);
          const bool reached = std::any_of(inputs.begin(), inputs.end(), [&](double x) {
            return x + margin >= segment_low && x - margin <= segment_high;
          });
          if (i > 0 && reached) slope = std::fmax(slope, std::fabs(value - previous) * (size - 1));
          previous = value;
        }
        Expression table = shader.declare_table(BaseType::float_, "lut", entries);
        shader.assign(drawn(embedded::texture(start)));
        if (checker) shader.assign(leaf(Expression(checker_alpha), checker_alpha, checker_alpha), "a");
        shader.lookup(table, slope, 1);
        category.add(make_case(std::string("lookup_") + shape.slug + "_" + std::to_string(size) + "_" + start,
                               std::string("FB = lookup(FB, a ") + std::to_string(size) + "-entry " + shape.slug +
                                   " float table) from " + start + ": linear between entries, 0 and 1 at the ends",
                               shader, false));
      }
    }
  }
  // Colour tables: each channel looks up its own channel of the entries.
  for (int size : {2, 4, 8}) {
    TrackedShader shader("lookup_colour", false);
    std::vector<Expression> entries;
    for (int i = 0; i < size; ++i) {
      double t = static_cast<double>(i) / (size - 1);
      entries.push_back(constant_colour(t, 1 - t, t * t, 1));
    }
    Expression table = shader.declare_table(BaseType::color, "lut", entries);
    shader.assign(ramp());
    shader.lookup(table, 2, 1);  // the steepest channel, t², rises by at most 2·Δt per entry step
    category.add(make_case("lookup_colour_table_" + std::to_string(size),
                           "FB = lookup(FB, a colour table): each channel indexes its own channel of the entries",
                           shader, false));
  }
}

// Statements and declarations that are not FB operators: blocks, several names, functions, tables.
void statements(Category& category) {
  {
    TrackedShader shader("block", false);
    shader.builder().declare(DataClass::uniform, BaseType::float_, "k", Expression(0.5));
    shader.assign(ramp());
    shader.combine(AssignOp::multiply, leaf(embedded::variable("k")));
    category.add(make_case("statement_uniform_declaration",
                           "a uniform local declared with a value and used in FB *=", shader, false));
  }
  for (int uses = 1; uses <= 4; ++uses) {
    TrackedShader shader("user_function", false);
    embedded::ShaderBuilder& builder = shader.builder();
    Expression k = builder.declare(DataClass::uniform, BaseType::float_, "k", Expression(1));
    for (int i = 0; i < uses; ++i) builder.assign(k, k * 0.5);
    shader.assign(ramp());
    shader.combine(AssignOp::add, leaf(k, 0, 0.5));
    category.add(make_case("statement_uniform_assignment_" + std::to_string(uses),
                           "a uniform variable assigned " + std::to_string(uses) + " times (k = k * 0.5) before use",
                           shader, false));
  }
  for (double value : {0.0, 0.25, 1.0}) {
    TrackedShader shader("saved", false);
    shader.assign(ramp());
    Operand saved = shader.save("saved");
    shader.assign(leaf(Expression(value), value, value));
    shader.combine(AssignOp::add, saved);
    category.add(make_case("statement_varying_variable_" + number_slug(value),
                           "varying color v = FB saved, FB overwritten, FB += v: a varying variable is restored",
                           shader, false));
  }
  for (int count = 0; count <= 4; ++count) {
    TrackedShader shader("repeat", false);
    shader.assign(leaf(constant_colour(1, 1, 1, 1), 1, 1));
    shader.repeat(count, [&] { shader.combine(AssignOp::multiply, leaf(Expression(0.75), 0.75, 0.75)); });
    category.add(make_case(
        "statement_repeat_" + std::to_string(count),
        "repeat (" + std::to_string(count) + ") FB *= 0.75: a uniform repeat unrolled, zero runs none", shader, false));
  }
}

}  // namespace

void generate_language(Category& category) {
  constants(category);
  operators(category);
  channel_masks(category);
  conversions(category);
  uniform_math(category);
  uniform_arithmetic(category);
  varying_relations(category);
  textures(category);
  compositing(category);
  transforms(category);
  lookups(category);
  statements(category);
}

}  // namespace mpshade::corpus
