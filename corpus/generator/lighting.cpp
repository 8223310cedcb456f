// corpus/lighting/: the lighting built-ins ambient(), diffuse(), specular(e) over every light kind
// (ambient, distant, point) and count 1–8, with colours, and the texture built-ins texture(),
// project(), environment() with matrices, on sphere, torus, cube, cylinder, plane and quad (48×48).
//
// Lighting terms are computed per fragment in binary32 (refrender/README.md, "Lighting") and stored
// once: 0 units of their own plus the statement's store, so the error model treats them as leaves. The
// sums are clamped to [0,1] by isl; their interval before that is [0, Σ light colours].
#include <cmath>
#include <string>
#include <vector>

#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

namespace {

const std::vector<std::string> geometries = {"sphere", "torus", "cube", "cylinder", "plane", "quad"};
const char* const lighting_size = "48x48";

// ambient(): the ambient lights' sum, the same at every pixel (it has no direction).
Operand ambient_term() {
  Operand ambient = drawn(embedded::call("ambient"));
  ambient.varies = false;
  return ambient;
}

// A deterministic light of a kind, its colour summing with the others to at most `share` per channel.
std::string light_setting(const std::string& kind, Random& random, double share, bool above_plane = false,
                          bool before_cube = false) {
  char text[128];
  double r = share * random.dyadic(0.25, 1), g = share * random.dyadic(0.25, 1), b = share * random.dyadic(0.25, 1);
  if (kind == "ambient") {
    std::snprintf(text, sizeof text, "ambient:%g,%g,%g", r, g, b);
  } else {
    // Directions and positions in front of the objects (the camera is at +z), never behind them all.
    double x = random.dyadic(-2, 2), y = random.dyadic(-2, 2), z = random.dyadic(0.5, 3);
    // The plane (y = 0, facing +y) is lit only from above: a light below it would leave it black.
    if (above_plane) y = std::fabs(y) + 0.5;
    // The camera on +z sees one face of the cube, z = 1, and a point light behind that face's plane leaves it
    // unlit whole (N·L < 0 at every point of a flat face): such a light moves 1 toward the camera.
    if (before_cube && kind == "point" && z <= 1) z += 1;
    std::snprintf(text, sizeof text, "%s:%g,%g,%g:%g,%g,%g", kind.c_str(), x, y, z, r, g, b);
  }
  return text;
}

// The surface colour a lighting test multiplies by. Distant and ambient light is the same at every pixel of a
// flat face (the quad, the plane, the cube's face toward the camera), so there a constant colour would draw one
// colour: the ramp seen through scale(0.5)·translate(0.5) instead, a colour from 1/2 to 1 across the face, so
// the image varies and a wrong light sum still shows at every pixel.
bool is_flat(const std::string& geometry) { return geometry == "quad" || geometry == "plane" || geometry == "cube"; }
Operand surface_colour(const std::string& geometry, Expression constant) {
  if (!is_flat(geometry)) return leaf(constant);
  return drawn(
      embedded::texture("ramp", embedded::call("scale", {0.5, 1, 1}) * embedded::call("translate", {0.5, 0, 0})));
}
std::string surface_colour_words(const std::string& geometry) {
  return is_flat(geometry) ? ", times a half ramp (the face is flat)" : "";
}

void light_kinds_and_counts(Category& category) {
  Random random(0x11'6447);
  struct Mix {
    const char* slug;
    std::vector<std::string> kinds;  // cycled through for the count
  };
  const std::vector<Mix> mixes = {{"distant", {"distant"}},
                                  {"point", {"point"}},
                                  {"ambient_distant", {"ambient", "distant"}},
                                  {"mixed", {"distant", "point", "ambient"}}};
  for (int count = 1; count <= 8; ++count) {
    for (const Mix& mix : mixes) {
      for (size_t g = 0; g < geometries.size(); ++g) {
        // Not every combination: two geometries per (count, mix), rotating, so every geometry meets every count.
        if ((static_cast<size_t>(count) + g) % 3 != 0) continue;
        const std::string& geometry = geometries[g];
        std::vector<std::string> lights;
        lights.reserve(static_cast<size_t>(count));
        for (int i = 0; i < count; ++i) {
          lights.push_back(light_setting(mix.kinds[static_cast<size_t>(i) % mix.kinds.size()], random, 1.5 / count,
                                         geometry == "plane", geometry == "cube"));
        }
        TrackedShader shader("lit", false);
        shader.assign(drawn(embedded::diffuse()));
        shader.combine(AssignOp::add, ambient_term());
        shader.combine(AssignOp::multiply, surface_colour(geometry, constant_colour(0.9, 0.8, 0.7, 1)));
        Case test =
            make_case("lights_" + std::to_string(count) + "_" + mix.slug + "_on_" + geometry,
                      "diffuse() + ambient() with " + std::to_string(count) + " " + mix.slug + " light(s) on the " +
                          geometry + ": each kind summed, isl clamps the sum" + surface_colour_words(geometry),
                      shader, false, geometry, lighting_size);
        test.file.lights = lights;
        category.add(std::move(test));
      }
    }
  }
}

void lighting_terms(Category& category) {
  Random random(0x7E'4315);
  for (const std::string& geometry : geometries) {
    // specular(e) for several exponents, alone and added to a diffuse base.
    for (double exponent : {0.0, 1.0, 2.0, 8.0, 20.0, 64.0, 128.0}) {
      for (bool with_diffuse : {false, true}) {
        TrackedShader shader("specular", false);
        if (with_diffuse) {
          shader.assign(drawn(embedded::diffuse()));
          shader.combine(AssignOp::multiply, surface_colour(geometry, constant_colour(0.5, 0.4, 0.3, 1)));
          shader.combine(AssignOp::add, drawn(embedded::specular(exponent)));
        } else {
          shader.assign(drawn(embedded::specular(exponent)));
          if (is_flat(geometry)) shader.combine(AssignOp::multiply, surface_colour(geometry, Expression(1)));
        }
        Case test =
            make_case("specular_" + number_slug(exponent) + (with_diffuse ? "_plus_diffuse" : "") + "_on_" + geometry,
                      "specular(" + number_slug(exponent) + ")" + (with_diffuse ? " over a diffuse base" : "") +
                          " on the " + geometry + ": Blinn-Phong highlight, 0^0 = 1" + surface_colour_words(geometry),
                      shader, false, geometry, lighting_size);
        // On a flat face the diffuse base times the half ramp plus a wide highlight (specular(1) on the quad)
        // exceeds 1 at every pixel with lights of up to 0.8 and 0.5, and isl's clamp leaves one colour: there the
        // lights are half as bright, so the sum stays inside [0,1] where the highlight is weak.
        const double dimmed = with_diffuse && is_flat(geometry) ? 0.5 : 1;
        test.file.lights = {light_setting("distant", random, 0.8 * dimmed, geometry == "plane", geometry == "cube"),
                            light_setting("point", random, 0.5 * dimmed, geometry == "plane", geometry == "cube")};
        category.add(std::move(test));
      }
    }
    // ambient() alone with one to three ambient lights (constant over the object).
    for (int count = 1; count <= 3; ++count) {
      TrackedShader shader("ambient", false);
      shader.assign(ambient_term());
      Case test = make_case("ambient_" + std::to_string(count) + "_on_" + geometry,
                            "ambient() with " + std::to_string(count) + " ambient lights on the " + geometry +
                                ": their colours summed, no direction",
                            shader, false, geometry, lighting_size);
      for (int i = 0; i < count; ++i) test.file.lights.push_back(light_setting("ambient", random, 1.0 / count));
      category.add(std::move(test));
    }
    // Coloured diffuse: a light colour times a surface colour, and a light behind the object.
    for (int variant = 0; variant < 3; ++variant) {
      // A flat face is lit or unlit as a whole: the light from behind draws nothing on the quad or the plane.
      if (variant == 2 && (geometry == "quad" || geometry == "plane")) continue;
      TrackedShader shader("coloured", false);
      shader.assign(drawn(embedded::diffuse()));
      shader.combine(AssignOp::multiply, surface_colour(geometry, constant_colour(0.25 * (variant + 1), 0.9, 0.5, 1)));
      Case test = make_case(
          "diffuse_coloured_" + std::to_string(variant) + "_on_" + geometry,
          "diffuse() from a coloured light times a surface colour on the " + geometry + surface_colour_words(geometry),
          shader, false, geometry, lighting_size);
      // Variant 2: from behind and to the side, so the image has both the lit rim and the unlit rest. The cube
      // shows the camera one flat face, which such a light leaves unlit whole: there a point light beside the
      // face and just in front of its plane z = 1, so N·L = 0.5/|L − P| falls from 0.45 to 0.16 across it.
      const bool cube = geometry == "cube";
      test.file.lights = {variant != 2 ? light_setting("distant", random, 1, geometry == "plane")
                          : cube       ? std::string("point:2,0,1.5:1,1,1")
                                       : std::string("distant:2,0,-1:1,1,1")};
      if (variant == 2)
        test.file.purpose =
            cube
                ? "diffuse() from a point light beside the cube, just in front of its visible face: N·L at grazing "
                  "angles, falling across the face (a light behind it would leave that face unlit whole)"
                : "diffuse() from a light behind and beside the " + geometry + ": max(0, N·L) is 0 where it faces away";
      category.add(std::move(test));
    }
  }
}

void texture_mapping(Category& category) {
  Random random(0x7E'C5);
  struct Xform {
    const char* slug;
    Expression matrix;
  };
  const std::vector<Xform> xforms = {
      {"identity", embedded::call("scale", {1, 1, 1})},
      {"scale", embedded::call("scale", {0.5, 0.5, 0.5})},
      {"translate", embedded::call("translate", {0.5, 0.5, 0})},
      {"rotate", embedded::call("rotate", {0, 0, 1, 0.7})},
      {"scale_translate", embedded::call("scale", {0.25, 0.25, 1}) * embedded::call("translate", {0.5, 0.5, 0})},
  };
  const std::vector<std::string> textures = {"checker", "grid", "noise", "bricks", "ramp"};
  for (const std::string& geometry : geometries) {
    // texture(name, xform) lit by one distant light.
    for (size_t i = 0; i < xforms.size(); ++i) {
      const std::string& texture = textures[i % textures.size()];
      TrackedShader shader("textured", false);
      shader.assign(drawn(embedded::texture(texture, xforms[i].matrix)));
      shader.combine(AssignOp::multiply, drawn(embedded::diffuse()));
      Case test = make_case(joined({"texture_", texture, "_", xforms[i].slug, "_lit_on_", geometry}),
                            joined({"texture(\"", texture, "\", ", xforms[i].slug, ") * diffuse() on the ", geometry}),
                            shader, false, geometry, lighting_size);
      test.file.lights = {light_setting("distant", random, 1, geometry == "plane")};
      category.add(std::move(test));
    }
    // project(name, xform): parallel projection of the world position down z.
    for (size_t i = 0; i < xforms.size(); ++i) {
      const std::string& texture = textures[(i + 2) % textures.size()];
      TrackedShader shader("projected", false);
      shader.assign(drawn(embedded::call("project", {embedded::string_literal(texture), xforms[i].matrix})));
      // project("bricks", scale(0.5)) on the quad at 48×48 samples texel 128x at x = -1 + (k + 0.5)/24, so
      // 2.67 + 5.33k (mod 32) across and (mod 16) up: always between two brick texels, never on the mortar
      // (texels 0 and 1 of each 32-wide brick and 16-high course), one colour. At 40×40 the samples fall at
      // 3.2 + 6.4k: texel 16 (mortar on the odd courses, shifted by 16) across and row 0 (mod 16) up.
      const bool bricks_alias = geometry == "quad" && texture == "bricks" && std::string(xforms[i].slug) == "scale";
      category.add(make_case(joined({"project_", texture, "_", xforms[i].slug, "_on_", geometry}),
                             joined({"project(\"", texture, "\", ", xforms[i].slug, ") on the ", geometry,
                                     ": texture coordinates from the position"}),
                             shader, false, geometry, bricks_alias ? "40x40" : lighting_size));
    }
    {
      // Without a matrix project() samples at the world (x, y): on the plane y = 0 that is the line t = 0, where
      // the repeating checker's bilinear filter mixes rows 63 and 0 (opposite squares) to 1/2 everywhere. The
      // clamped ramp there is R = x: the plain form still shows on the plane.
      const std::string texture = geometry == "plane" ? "ramp" : "checker";
      TrackedShader shader("projected_plain", false);
      shader.assign(drawn(embedded::call("project", {embedded::string_literal(texture)})));
      category.add(
          make_case("project_" + texture + "_plain_on_" + geometry,
                    "project(\"" + texture + "\") without a matrix on the " + geometry +
                        (geometry == "plane" ? ": the plane y = 0 projects to t = 0, where the ramp is R = x" : ""),
                    shader, false, geometry, lighting_size));
    }
    // environment(name): a sphere map of the reflected view vector; sky's sun above 1 in isl+.
    for (bool isl_plus : {false, true}) {
      for (const char* texture : {"sky", "checker"}) {
        TrackedShader shader("environment", isl_plus);
        double high = std::string(texture) == "sky" && isl_plus ? 3 : 1;
        shader.assign(drawn(embedded::call("environment", {embedded::string_literal(texture)}), 0, high));
        Case test = make_case(std::string("environment_") + texture + "_on_" + geometry + (isl_plus ? "_islp" : "_isl"),
                              std::string("environment(\"") + texture + "\") on the " + geometry +
                                  (high > 1 ? ": the sun's 3 kept by isl+" : ": sphere-map coordinates per pixel"),
                              shader, isl_plus, geometry, lighting_size);
        if (geometry == "quad")
          test.file.constant =
              "the quad is flat and seen orthographically: the reflected view vector, so the environment lookup, is "
              "the same at every pixel; the test is that one texel";
        category.add(std::move(test));
      }
    }
    // A lit, textured, highlighted material: the paper's typical shader.
    for (int variant = 0; variant < 2; ++variant) {
      TrackedShader shader("material", false);
      shader.assign(drawn(embedded::diffuse()));
      shader.combine(AssignOp::add, ambient_term());
      shader.combine(AssignOp::multiply, drawn(embedded::texture(variant == 0 ? "bricks" : "noise")));
      shader.combine(AssignOp::add, drawn(embedded::specular(variant == 0 ? 16 : 40)));
      Case test = make_case(
          "material_" + std::to_string(variant) + "_on_" + geometry,
          "(diffuse() + ambient()) * texture + specular(e) on the " + geometry + ": the paper's plastic material",
          shader, false, geometry, lighting_size);
      test.file.lights = {light_setting("distant", random, 0.8), light_setting("point", random, 0.6),
                          light_setting("ambient", random, 0.2)};
      category.add(std::move(test));
    }
  }
}

// Lighting sums above 1 used as a factor: FB *= diffuse() where the lights add up to more than 1. isl
// limits every varying result to [0,1] ("results outside this range are clamped", spec I.B), so the
// lighting term is 1 and the product the ramp's s; a side that multiplies by the unclamped 1.5 gets 1.5·s and fails.
// (The interval tracked for the term stays [0, 1.5]: a conservative gain for the bound.)
void sums_above_one(Category& category) {
  struct Term {
    const char* slug;
    Operand value;
  };
  const std::vector<Term> terms = {{"diffuse", drawn(embedded::diffuse(), 0, 1.5)},
                                   {"specular", drawn(embedded::specular(4), 0, 1.5)},
                                   {"ambient", drawn(embedded::call("ambient"), 0, 1.5)}};
  for (const Term& term : terms) {
    for (const std::string& geometry : {std::string("quad"), std::string("sphere")}) {
      TrackedShader shader("sum_factor", false);
      shader.assign(drawn(embedded::texture("ramp")));
      shader.combine(AssignOp::multiply, term.value);
      Case test = make_case(std::string("factor_") + term.slug + "_sum_1p5_on_" + geometry,
                            std::string("FB = texture(\"ramp\"); FB *= ") + term.slug +
                                "() with lights summing to 1.5: isl clamps the lighting term to 1 (spec I.B), so "
                                "the product is the ramp's s, not 1.5·s",
                            shader, false, geometry, lighting_size);
      test.file.lights = {"distant:0,0,1:1,1,1", "distant:0,0,1:0.5,0.5,0.5", "ambient:1,1,1", "ambient:0.5,0.5,0.5"};
      category.add(std::move(test));
    }
  }
}

}  // namespace

void generate_lighting(Category& category) {
  light_kinds_and_counts(category);
  lighting_terms(category);
  texture_mapping(category);
  sums_above_one(category);
}

}  // namespace mpshade::corpus
