// corpus/stress/: the compiler and executor under load — shaders of 100 to 400 passes, varying ifs
// nested to the stencil limit (7) with work at every level, many live varying variables, eight lights,
// and three 1024×1024 images (the only large ones in the corpus: the time budget).
//
// Long chains alternate contracting operations (blend with an operand whose values are ≥ 1/4, × a
// factor ≤ 3/4) with the others, so the error model's bound stays far from vacuous: a contraction by q
// keeps at most stores/(1 − q) units however long the chain (corpus_case.h).
#include <string>
#include <vector>

#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

namespace {

void long_chains(Category& category) {
  Random random(0x57'2E55);
  for (int length : {100, 150, 200, 300, 400}) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      TrackedShader shader("chain", false);
      shader.assign(drawn(embedded::texture("noise")));
      for (int i = 0; i < length; ++i) {
        switch ((i + pattern) % 4) {
          case 0:
            shader.fb_function("blend", leaf(constant_colour(random.dyadic(0.25, 1), random.dyadic(0.25, 1),
                                                             random.dyadic(0.25, 1), 0.5),
                                             0.25, 1));
            break;
          case 1: shader.combine(AssignOp::multiply, leaf(Expression(random.dyadic(0.5, 0.75)), 0.5, 0.75)); break;
          case 2:
            shader.combine(AssignOp::add,
                           pattern == 2 ? drawn(embedded::texture("bricks")) : leaf(Expression(0.125), 0.125, 0.125));
            break;
          default:
            shader.combine(AssignOp::multiply, drawn(embedded::texture("checker", embedded::call("scale", {2, 2, 1}))));
            break;
        }
      }
      category.add(make_case("chain_" + std::to_string(length) + "_pattern" + std::to_string(pattern),
                             std::to_string(length) +
                                 " FB statements in a row (blend, ×, +, × texture): a pass list of " +
                                 std::to_string(length) + "+ passes",
                             shader, false, "quad", "32x32"));
    }
  }
}

void deep_nesting(Category& category) {
  Random random(0xDEE9);
  for (int variant = 0; variant < 6; ++variant) {
    TrackedShader shader("deep", false);
    // s in r, t in g (through a variable: isl writes a texture only to all of FB).
    shader.assign(
        drawn(embedded::texture("ramp", embedded::call("matrix", {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}))));
    Operand t_ramp = shader.save("t_ramp");
    shader.assign(drawn(embedded::texture("ramp")));
    shader.assign(t_ramp, "g");
    shader.assign(leaf(constant_colour(0, 0, 0.5, 1)), "ba");
    Operand s_ramp = shader.save("s_ramp");
    // Seven levels, each with work before and after the inner if and an else of its own; tests on s
    // and t (never written) against k/16: no pixel can change branch (control.cpp explains the margin).
    for (int level = 0; level < 7; ++level) {
      shader.begin_if(level % 2 == 0 ? fb_channel(0) > random.between(1, 15) / 16.0
                                     : fb_channel(1) <= random.between(1, 15) / 16.0);
      shader.combine(AssignOp::multiply, leaf(constant_colour(1, 1, 0.875, 1), 0.875, 1), "b");
    }
    for (int level = 6; level >= 0; --level) {
      shader.combine(AssignOp::add, leaf(constant_colour(0, 0, 0.03125, 0), 0, 0.03125), "b");
      if ((variant + level) % 2 == 0) {
        shader.begin_else();
        shader.fb_function("blend", leaf(constant_colour(0.5, 0.5, 0.25, 1)));
        shader.assign(s_ramp, "r");
      }
      shader.end_if();
    }
    category.add(make_case("nesting_7_levels_" + std::to_string(variant),
                           "varying ifs nested to the stencil limit (7) with work and elses at every level", shader,
                           false, "quad", "32x32"));
  }
}

void many_variables(Category& category) {
  for (int count : {4, 8, 12, 16, 24, 32}) {
    TrackedShader shader("live", false);
    std::vector<Operand> saved;
    const std::vector<std::string> textures = {"ramp", "checker", "noise", "bricks", "grid"};
    for (int i = 0; i < count; ++i) {
      // A product of two textures: no single pass draws it, so every variable lives in a texture. (A texture
      // times a constant is one GL_MODULATE pass, which the lowering redraws at each use instead of saving.)
      shader.assign(drawn(embedded::texture(textures[static_cast<size_t>(i) % textures.size()])));
      shader.combine(AssignOp::multiply,
                     drawn(embedded::texture(textures[static_cast<size_t>(i + 1) % textures.size()])));
      shader.combine(AssignOp::multiply, leaf(Expression(0.5 + 0.5 * i / count), 0.5, 1));
      saved.push_back(shader.save("v" + std::to_string(i)));
    }
    // Every variable is live until here: used in reverse order.
    shader.assign(leaf(constant_colour(0, 0, 0, 0), 0, 0));
    for (int i = count - 1; i >= 0; --i) {
      shader.fb_function("blend", saved[static_cast<size_t>(i)]);
    }
    category.add(make_case("live_variables_" + std::to_string(count),
                           std::to_string(count) + " varying variables live at once (texture allocation)", shader,
                           false, "quad", "32x32"));
  }
}

void heavy_lighting(Category& category) {
  for (int variant = 0; variant < 3; ++variant) {
    TrackedShader shader("lights8", false);
    shader.assign(drawn(embedded::diffuse()));
    for (int i = 0; i < 40; ++i) {
      shader.combine(AssignOp::multiply, leaf(constant_colour(0.9, 0.9, 0.9, 1), 0.9, 1));
      shader.combine(AssignOp::add, drawn(embedded::specular(4 + 4 * i)));
      shader.fb_function("blend", leaf(constant_colour(0.1, 0.1, 0.1, 0.25), 0.1, 0.25));
    }
    Case test =
        make_case("eight_lights_120_statements_" + std::to_string(variant),
                  "eight lights, 120 statements: diffuse, specular(e) of rising exponents and blends, again and again",
                  shader, false,
                  variant == 0   ? "sphere"
                  : variant == 1 ? "torus"
                                 : "cube",
                  "32x32");
    for (int i = 0; i < 8; ++i) {
      test.file.lights.push_back(i % 4 == 3 ? "ambient:0.05,0.05,0.05"
                                            : (i % 2 ? "point:" : "distant:") + std::to_string(i - 4) + ",2," +
                                                  std::to_string(1 + i % 3) + ":0.2,0.2,0.2");
    }
    category.add(std::move(test));
  }
}

// The three 1024×1024 images.
void large_images(Category& category) {
  {
    TrackedShader shader("large_lit", false);
    shader.assign(drawn(embedded::diffuse()));
    shader.combine(AssignOp::multiply, drawn(embedded::texture("bricks")));
    shader.combine(AssignOp::add, drawn(embedded::specular(30)));
    Case test = make_case("large_1024_lit_sphere", "a lit, textured sphere at 1024×1024: per-pixel work at scale",
                          shader, false, "sphere", "1024x1024");
    test.file.lights = {"distant:1,1,2:0.9,0.9,0.8", "ambient:0.1,0.1,0.1"};
    category.add(std::move(test));
  }
  {
    TrackedShader shader("large_nested", false);
    shader.assign(drawn(embedded::texture("ramp")));
    // Thresholds k/16 are at least 1/2048 from the pixel values (x + 0.5)/1024: far more than one store.
    for (int level = 0; level < 7; ++level) {
      shader.begin_if(fb_channel(0) > (level + 1) / 16.0);
      shader.combine(AssignOp::multiply, leaf(constant_colour(1, 0.875, 0.875, 1), 0.875, 1), "gb");
    }
    for (int level = 0; level < 7; ++level) shader.end_if();
    category.add(make_case("large_1024_nested_ifs", "seven nested varying ifs at 1024×1024", shader, false, "quad",
                           "1024x1024"));
  }
  {
    TrackedShader shader("large_lookup", false);
    std::vector<Expression> entries;
    // 16 entries: the reference builds the table at every pixel, and a 256-entry one at 1024×1024 took
    // 23 s there (measured), a tenth of the corpus's time budget.
    entries.reserve(16);
    for (int i = 0; i < 16; ++i) entries.emplace_back(static_cast<double>(15 - i) / 15);
    Expression table = shader.declare_table(BaseType::float_, "lut", entries);
    shader.assign(drawn(embedded::texture("noise")));
    shader.lookup(table, 1, 1);
    shader.combine(AssignOp::multiply, drawn(embedded::texture("grid")));
    category.add(make_case("large_1024_lookup", "a 16-entry lookup table and a texture product at 1024×1024", shader,
                           false, "quad", "1024x1024"));
  }
}

}  // namespace

void generate_stress(Category& category) {
  long_chains(category);
  deep_nesting(category);
  many_variables(category);
  heavy_lighting(category);
  large_images(category);
}

}  // namespace mpshade::corpus
