// corpus/control/: control flow — varying if/else nested from 1 to the stencil limit (7 levels), empty
// branches, uniform and parameter if, uniform repeat, and isl+ varying while loops that end at
// different pixels.
//
// Every varying condition tests a channel whose value the generator knows at every pixel of the quad:
// texture("ramp") gives R = s = (x + 0.5)/W (core/scene/README.md), and a coordinate-swapping matrix
// gives the same in t. Thresholds are k/16 (W = 16 or 32), at least 1/64 from every pixel value and
// exact in binary16, and the tested channels are never written before a test, so each pixel takes the
// same path at every precision: the error model's bounds then hold without a branch flip.
#include <cmath>
#include <string>
#include <vector>

#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

namespace {

// s and t as texture coordinates swapped: texture("ramp", swap_st) gives R = G = B = t.
Expression swap_st() { return embedded::call("matrix", {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}); }

// FB.r = s, FB.g = t (both ramps), FB.b = 0.5, FB.a = 1. isl writes a texture only to all of FB, so t
// goes through a varying variable: two stores before any test, far below the 1/64 margin.
void two_ramps(TrackedShader& shader) {
  shader.assign(drawn(embedded::texture("ramp", swap_st())));
  Operand t_ramp = shader.save("t_ramp");
  shader.assign(drawn(embedded::texture("ramp")));
  shader.assign(t_ramp, "g");
  shader.assign(leaf(constant_colour(0.5, 0.5, 0.5, 1)), "b");
}

// One varying if per level, nested `depth` deep down the then-branches (and, with `else_depth`, down
// the else-branches too); tests alternate between s (FB[0]) and t (FB[1]); bodies write only b and a.
struct NestOptions {
  int depth = 1;
  bool with_else = true;
  bool empty_then = false;  // the innermost then-branch is empty
  bool nest_in_else = false;
};

void nest(TrackedShader& shader, Random& random, const NestOptions& options, int level) {
  if (level == options.depth) return;
  int channel = level % 2;
  double threshold = random.between(1, 15) / 16.0;
  bool greater = random.chance(0.5);
  Expression fb = fb_channel(channel);
  shader.begin_if(greater ? fb > threshold : fb <= threshold);
  bool innermost = level + 1 == options.depth;
  if (!(innermost && options.empty_then)) {
    shader.combine(AssignOp::multiply, leaf(constant_colour(1, 1, 0.75, 1), 0.75, 1), "b");
  }
  if (!options.nest_in_else) nest(shader, random, options, level + 1);
  if (options.with_else) {
    shader.begin_else();
    shader.combine(AssignOp::add, leaf(constant_colour(0, 0, 0.0625, 0), 0, 0.0625), "b");
    if (options.nest_in_else) nest(shader, random, options, level + 1);
  }
  shader.end_if();
}

void nested_ifs(Category& category) {
  Random random(0xC0'7201);
  for (int depth = 1; depth <= 7; ++depth) {
    struct Variant {
      const char* slug;
      const char* meaning;
      NestOptions options;
    };
    const std::vector<Variant> variants = {
        {"then_only", "then-branches only", {depth, false, false, false}},
        {"with_else", "an else at every level", {depth, true, false, false}},
        {"empty_innermost", "the innermost then-branch empty, with else", {depth, true, true, false}},
        {"nested_in_else", "nesting down the else-branches", {depth, true, false, true}},
    };
    for (const Variant& variant : variants) {
      for (int seed_variant = 0; seed_variant < 3; ++seed_variant) {
        TrackedShader shader("nested", false);
        two_ramps(shader);
        nest(shader, random, variant.options, 0);
        category.add(make_case(
            "varying_if_depth" + std::to_string(depth) + "_" + variant.slug + "_" + std::to_string(seed_variant),
            "varying if nested " + std::to_string(depth) + " deep (stencil limit 7), " + variant.meaning +
                ", alternating tests on s and t",
            shader, false, "quad", seed_variant == 2 ? "32x32" : "16x16"));
      }
    }
  }
  // Sequences of ifs at the same level (stencil bits reused), with and without else.
  for (int count = 2; count <= 6; ++count) {
    for (bool with_else : {false, true}) {
      TrackedShader shader("sequence", false);
      two_ramps(shader);
      for (int i = 0; i < count; ++i) nest(shader, random, NestOptions{1, with_else, false, false}, 0);
      category.add(make_case("varying_if_sequence" + std::to_string(count) + (with_else ? "_with_else" : ""),
                             std::to_string(count) + " varying ifs one after the other: one stencil level reused",
                             shader, false));
    }
  }
  // Empty branches: an empty then, an empty else, both empty.
  for (int which = 0; which < 3; ++which) {
    for (int channel = 0; channel < 2; ++channel) {
      TrackedShader shader("empty_branch", false);
      two_ramps(shader);
      shader.begin_if(fb_channel(channel) > 0.5);
      if (which == 1) shader.assign(leaf(constant_colour(1, 0, 0, 1)), "b");
      shader.begin_else();
      if (which == 0) shader.assign(leaf(constant_colour(0, 0, 1, 1)), "b");
      shader.end_if();
      const char* slugs[] = {"empty_then", "empty_else", "both_empty"};
      category.add(make_case(std::string("varying_if_") + slugs[which] + "_channel" + std::to_string(channel),
                             std::string("a varying if with ") + slugs[which] + " branches: nothing drawn for them",
                             shader, false));
    }
  }
  // A varying variable saved before and restored inside the branches.
  for (int depth = 1; depth <= 4; ++depth) {
    TrackedShader shader("restore", false);
    two_ramps(shader);
    Operand saved = shader.save("saved");
    for (int level = 0; level < depth; ++level) {
      shader.begin_if(fb_channel(level % 2) > (level + 4) / 16.0);
      shader.assign(leaf(constant_colour(0.25, 0.25, 0.25, 1)), "b");
    }
    shader.combine(AssignOp::add, saved, "b");
    for (int level = 0; level < depth; ++level) shader.end_if();
    category.add(make_case("varying_if_restores_variable_depth" + std::to_string(depth),
                           "a varying variable read inside " + std::to_string(depth) + " nested varying ifs", shader,
                           false));
  }
}

void uniform_control(Category& category) {
  // Uniform and parameter ifs: the compiler takes one branch (a parameter's from its current value).
  for (double value : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (bool parameter : {false, true}) {
      TrackedShader shader("uniform_if", false);
      Expression u = parameter ? shader.parameter(BaseType::float_, "u", Expression(0.5))
                               : shader.builder().declare(DataClass::uniform, BaseType::float_, "u", Expression(value));
      shader.assign(drawn(embedded::texture("ramp")));
      shader.begin_if(u > 0.5);
      shader.combine(AssignOp::multiply, leaf(constant_colour(1, 0.5, 0.5, 1), 0.5, 1));
      shader.begin_else();
      shader.combine(AssignOp::add, leaf(constant_colour(0, 0, 0.25, 0), 0, 0.25));
      shader.end_if();
      Case test = make_case(std::string(parameter ? "parameter" : "uniform") + "_if_" + number_slug(value),
                            std::string("if (") + (parameter ? "parameter" : "uniform") + " u > 0.5) with u = " +
                                std::to_string(value).substr(0, 4) + ": one branch for every pixel",
                            shader, false);
      if (parameter) {
        char setting[32];
        std::snprintf(setting, sizeof setting, "u=%g", value);
        test.file.parameters.emplace_back(setting);
      }
      category.add(std::move(test));
    }
  }
  // Nested uniform ifs around a varying one.
  for (int depth = 1; depth <= 4; ++depth) {
    TrackedShader shader("uniform_nest", false);
    two_ramps(shader);
    for (int level = 0; level < depth; ++level) shader.begin_if(Expression(level) < 10);
    shader.begin_if(fb_channel(0) > 0.5);
    shader.assign(leaf(constant_colour(1, 1, 1, 1)), "b");
    shader.end_if();
    for (int level = 0; level < depth; ++level) shader.end_if();
    category.add(
        make_case("uniform_if_around_varying_depth" + std::to_string(depth),
                  std::to_string(depth) + " true uniform ifs around a varying if: no stencil level spent on them",
                  shader, false));
  }
  // Uniform ifs inside a varying one: decided at compile time, drawn under the varying mask.
  for (int depth = 1; depth <= 4; ++depth) {
    TrackedShader shader("uniform_inside", false);
    two_ramps(shader);
    shader.begin_if(fb_channel(1) <= 0.5);
    for (int level = 0; level < depth; ++level) shader.begin_if(Expression(level) >= (level % 2 ? 10 : 0));
    shader.assign(leaf(constant_colour(1, 1, 0.25, 1)), "b");
    for (int level = 0; level < depth; ++level) shader.end_if();
    shader.end_if();
    category.add(make_case("uniform_if_inside_varying_depth" + std::to_string(depth),
                           std::to_string(depth) + " uniform ifs (true and false) inside a varying if", shader, false));
  }
  // Uniform repeat: counts 0 to 12, nested, around a varying if.
  for (int count = 0; count <= 12; ++count) {
    TrackedShader shader("repeat", false);
    shader.assign(drawn(embedded::texture("ramp")));
    shader.repeat(count, [&] { shader.combine(AssignOp::add, leaf(Expression(0.0625), 0.0625, 0.0625)); });
    category.add(make_case("repeat_add_" + std::to_string(count),
                           "repeat (" + std::to_string(count) + ") FB += 1/16 from the ramp: unrolled, clamped at 1",
                           shader, false));
  }
  for (int outer = 1; outer <= 4; ++outer) {
    for (int inner = 1; inner <= 3; ++inner) {
      TrackedShader shader("repeat_nest", false);
      shader.assign(leaf(constant_colour(1, 1, 1, 1), 1, 1));
      shader.repeat(outer, [&] {
        shader.combine(AssignOp::multiply, leaf(Expression(0.875), 0.875, 0.875));
        shader.repeat(inner, [&] { shader.combine(AssignOp::add, leaf(Expression(0.03125), 0.03125, 0.03125)); });
      });
      category.add(make_case("repeat_nested_" + std::to_string(outer) + "x" + std::to_string(inner),
                             "repeat nested in repeat (" + std::to_string(outer) + " × " + std::to_string(inner) + ")",
                             shader, false));
    }
  }
  for (int count = 1; count <= 4; ++count) {
    TrackedShader shader("repeat_if", false);
    two_ramps(shader);
    shader.repeat(count, [&] {
      shader.begin_if(fb_channel(0) > 0.5);
      shader.combine(AssignOp::multiply, leaf(constant_colour(1, 1, 0.5, 1), 0.5, 1), "b");
      shader.begin_else();
      shader.combine(AssignOp::add, leaf(constant_colour(0, 0, 0.125, 0), 0, 0.125), "b");
      shader.end_if();
    });
    category.add(
        make_case("repeat_around_varying_if_" + std::to_string(count),
                  "a varying if inside repeat (" + std::to_string(count) + "): the same test drawn again each time",
                  shader, false));
  }
}

// Pixel values of the ramp on a W-wide quad.
std::vector<double> ramp_values(int width) {
  std::vector<double> values;
  values.reserve(static_cast<size_t>(width));
  for (int x = 0; x < width; ++x) values.push_back((x + 0.5) / width);
  return values;
}

// The most iterations `while (v > threshold) v *= factor` takes over `values`, and the smallest
// distance between the threshold and any value a pixel tests: the margin against a branch flip.
struct LoopShape {
  int max_iterations = 0;
  double margin = 1;
};
LoopShape shrinking_loop(const std::vector<double>& values, double factor, double threshold) {
  LoopShape shape;
  for (double value : values) {
    int iterations = 0;
    for (double v = value;; v *= factor) {
      shape.margin = std::fmin(shape.margin, std::fabs(v - threshold));
      if (!(v > threshold)) break;
      ++iterations;
    }
    shape.max_iterations = std::max(shape.max_iterations, iterations);
  }
  return shape;
}

void varying_loops(Category& category) {
  for (int width : {16, 32}) {
    for (double factor : {0.5, 0.75}) {
      // The margin a loop's tests need: each iteration's value carries the errors of all stores so far.
      // At rgba8, per iteration: the store's 0.5 level and the factor quantised to k/255 as a blend
      // source (0.75 → 191/255: ≤ 0.26 level on a value ≤ 1), shrunk by q each time after:
      // e ← q·e + 0.76, at most 0.76/(1 − q) levels, plus one level of read-back. fp16 loses far less
      // (q = 0.5, 0.75 are exact in binary16; one 2⁻¹⁰ store per iteration).
      const double needed_margin = (0.76 / (1 - factor) + 1) / 255;
      int written = 0;
      for (int k = 1; k <= 40 && written < 8; ++k) {
        double threshold = k / 64.0;
        LoopShape shape = shrinking_loop(ramp_values(width), factor, threshold);
        if (shape.margin < needed_margin) continue;
        TrackedShader shader("shrink_loop", true);
        shader.assign(drawn(embedded::texture("ramp")));
        shader.begin_while(fb_channel(0) > threshold, shape.max_iterations);
        shader.combine(AssignOp::multiply, leaf(constant_colour(factor, factor, factor, 1), factor, 1), "");
        shader.end_while();
        std::string size = std::to_string(width) + "x" + std::to_string(width);
        category.add(make_case(
            "while_shrink_" + number_slug(factor) + "_above_" + std::to_string(k) + "_64_w" + std::to_string(width),
            "while (FB[0] > " + std::to_string(k) + "/64) FB *= " + number_slug(factor) + ": ends after 0 to " +
                std::to_string(shape.max_iterations) + " iterations depending on the pixel",
            shader, true, "quad", size));
        ++written;
      }
    }
  }
  // Growing loops: while (FB[0] < k/16) FB += 1/16 — values odd/32, thresholds even/32: margin 1/32.
  // At most k iterations (from 0.5/16); k ≤ 15 keeps every value below 1, inside rgba8's range, and
  // 15 · 0.5/255 < 1/32 keeps rgba8's accumulated rounding inside the margin.
  for (int k = 1; k <= 15; ++k) {
    TrackedShader shader("grow_loop", true);
    shader.assign(drawn(embedded::texture("ramp")));
    shader.begin_while(fb_channel(0) < k / 16.0, k, (k + 1) / 16.0);
    shader.combine(AssignOp::add, leaf(constant_colour(0.0625, 0, 0, 0), 0, 0.0625), "r");
    shader.end_while();
    category.add(make_case("while_grow_below_" + std::to_string(k) + "_16",
                           "while (FB[0] < " + std::to_string(k) + "/16) FB.r += 1/16: counts up to the threshold",
                           shader, true));
  }
  // Shrinking by steps: while (FB[0] > k/16) FB.r -= 1/16 — at most 16 − k ≤ 14 iterations, each
  // adding ≤ 0.5 level at rgba8: 14 · 0.5/255 < 1/32, the margin between odd/32 values and k/16.
  for (int k = 2; k <= 15; ++k) {
    TrackedShader shader("step_down_loop", true);
    shader.assign(drawn(embedded::texture("ramp")));
    shader.begin_while(fb_channel(0) > k / 16.0, 16 - k, 1, (k - 1) / 16.0);  // never below (k − 1)/16
    shader.combine(AssignOp::subtract, leaf(constant_colour(0.0625, 0, 0, 0), 0, 0.0625), "r");
    shader.end_while();
    category.add(make_case("while_step_down_above_" + std::to_string(k) + "_16",
                           "while (FB[0] > " + std::to_string(k) + "/16) FB.r -= 1/16: counts down to the threshold",
                           shader, true));
  }
  // A varying if inside a loop, and two loops in sequence.
  for (int k = 2; k <= 6; ++k) {
    TrackedShader shader("loop_if", true);
    two_ramps(shader);
    shader.begin_while(fb_channel(0) < k / 8.0, 2 * k, k / 8.0 + 0.0625);
    shader.combine(AssignOp::add, leaf(constant_colour(0.0625, 0, 0, 0), 0, 0.0625), "r");
    shader.begin_if(fb_channel(1) > 0.5);
    shader.combine(AssignOp::add, leaf(constant_colour(0, 0, 0.03125, 0), 0, 0.03125), "b");
    shader.end_if();
    shader.end_while();
    category.add(make_case("while_with_if_inside_" + std::to_string(k) + "_8",
                           "a varying if on t inside a while on s: stencil levels of the loop and the if together",
                           shader, true));
    TrackedShader sequence("two_loops", true);
    two_ramps(sequence);
    sequence.begin_while(fb_channel(0) < k / 8.0, 2 * k, k / 8.0 + 0.0625);
    sequence.combine(AssignOp::add, leaf(constant_colour(0.0625, 0, 0, 0), 0, 0.0625), "r");
    sequence.end_while();
    sequence.begin_while(fb_channel(1) < k / 8.0, 2 * k, k / 8.0 + 0.0625);
    sequence.combine(AssignOp::add, leaf(constant_colour(0, 0.0625, 0, 0), 0, 0.0625), "g");
    sequence.end_while();
    category.add(make_case("while_two_in_sequence_" + std::to_string(k) + "_8",
                           "two varying while loops in turn, on s then on t: each ends at its own pixels", sequence,
                           true));
  }
}

}  // namespace

void generate_control(Category& category) {
  nested_ifs(category);
  uniform_control(category);
  varying_loops(category);
}

}  // namespace mpshade::corpus
