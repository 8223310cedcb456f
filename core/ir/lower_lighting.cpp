// The lowering's lighting terms, and the lights the light shaders configure (lowering.h).
#include "core/ir/lowering.h"

namespace mpshade::ir::lowering {

int Lowerer::light_number(const Expr& argument) {
  double n = fixed(evaluate(argument), argument.range, "parameter light number").current.scalar();
  // NaN and numbers far outside int's range name no light; -1 stands for all of them.
  if (!(n >= 0 && n < 1e6)) return -1;
  return static_cast<int>(std::floor(n));
}

void Lowerer::setup_light(const Call& call) {
  if (varying_depth_ > 0)
    fail(call.range,
         "setupLight() under a varying condition is not lowered by mpshade: the configured light would differ "
         "between pixels; call it before the varying if or while");
  configured_light_ = light_number(*call.arguments[0]);
}

void Lowerer::require_configured_light_vector(const Call& call, const Expr& vector) {
  const Expr* inner = &vector;
  while (inner->kind == NodeKind::Convert) inner = static_cast<const Convert*>(inner)->operand.get();
  bool is_light_vector = inner->kind == NodeKind::VariableRef &&
                         static_cast<const VariableRef*>(inner)->name == "lightVector" &&
                         static_cast<const VariableRef*>(inner)->symbol &&
                         static_cast<const VariableRef*>(inner)->symbol->kind == Symbol::Kind::predefined;
  if (!is_light_vector)
    fail(vector.range, std::string(call.builtin->name) +
                           "() along a computed light vector is not lowered by mpshade: its lighting pass takes the "
                           "direction from the light configured by setupLight(); pass lightVector itself");
}

std::optional<double> Lowerer::light_count(pass::LightingTerm term) const {
  return term == pass::LightingTerm::ambient ? inputs_.uniforms.numambientlights : inputs_.uniforms.numdirectlights;
}

NodeId Lowerer::lighting_leaf(pass::LightingTerm term, double exponent, const pass::LightSelection& lights) {
  switch (term) {
    case pass::LightingTerm::ambient: return builder_.ambient(lights);
    case pass::LightingTerm::diffuse: return builder_.diffuse(lights);
    case pass::LightingTerm::specular: return builder_.specular(exponent, lights);
  }
  MPSHADE_UNREACHABLE("LightingTerm");
}

NodeId Lowerer::lighting(const lang::SourceRange& range, pass::LightingTerm term, double exponent,
                         std::optional<int> number) {
  const Colour black{0, 0, 0, 1};
  std::optional<double> count = light_count(term);
  if (number && (*number < 0 || (count && *number >= *count))) return builder_.constant(black);
  bool ambient = term == pass::LightingTerm::ambient;
  std::vector<const ShadedLight*> shaded;
  for (const ShadedLight& light : inputs_.shaded_lights)
    if (light.ambient == ambient && (!number || light.number == *number)) shaded.push_back(&light);
  if (shaded.empty()) {
    pass::LightSelection all;
    if (number) all.lights = std::vector<int>{*number};
    return lighting_leaf(term, exponent, all);
  }
  MPSHADE_ASSERT(count.has_value(), "light shaders given without the scene's light counts");
  std::vector<int> plain;  // the lights summed at their own colour
  for (int i = 0; i < static_cast<int>(*count); ++i) {
    bool is_shaded = std::any_of(inputs_.shaded_lights.begin(), inputs_.shaded_lights.end(),
                                 [&](const ShadedLight& l) { return l.ambient == ambient && l.number == i; });
    if (!is_shaded && (!number || *number == i)) plain.push_back(i);
  }
  // Varying terms first, then what one pass draws, so that each sum is a blend onto the framebuffer.
  std::vector<NodeId> varying_terms, drawn_terms;
  for (const ShadedLight* light : shaded) {
    // isl clamps every varying value of the light shader and isl+ none: the light's colour must be
    // computed under the rules of the program it is drawn in.
    if (light->shader->shader.clamp_to_unit_range != builder_clamps_)
      fail(range, std::string("mpshade draws a light shader's colour inside the surface shader's passes, so both must "
                              "be in one dialect; this surface shader is ") +
                      (builder_clamps_ ? "isl" : "isl+") + " and the light shader of light " +
                      std::to_string(light->number) + " is not");
    pass::LightSelection one{std::vector<int>{light->number}, std::nullopt};
    const Shader& colour_shader = light->shader->shader;
    std::optional<NodeId> tree;
    if (!colour_shader.body.empty()) tree = std::get<FramebufferWrite>(colour_shader.body.front()).tree;
    if (!tree || colour_shader.expressions[*tree].kind == Kind::Constant) {
      // A uniform colour: the lighting pass draws the light in it (isl: clamped, as the light's result is).
      Colour c = tree ? colour_shader.expressions[*tree].colour : light->start;
      if (builder_clamps_)
        for (double& channel : c) channel = std::clamp(channel, 0.0, 1.0);
      one.colour = c;
      drawn_terms.push_back(lighting_leaf(term, exponent, one));
      continue;
    }
    NodeId colour = builder_.import_tree(colour_shader, *tree, light->start, light->shader->hidden_parameter_values());
    if (ambient) {
      varying_terms.push_back(colour);
    } else {
      one.colour = Colour{1, 1, 1, 1};
      varying_terms.push_back(builder_.multiply(colour, lighting_leaf(term, exponent, one)));
    }
  }
  if (!plain.empty()) drawn_terms.push_back(lighting_leaf(term, exponent, {plain, std::nullopt}));
  std::vector<NodeId> terms = varying_terms;
  terms.insert(terms.end(), drawn_terms.begin(), drawn_terms.end());
  NodeId sum = terms.front();
  for (std::size_t i = 1; i < terms.size(); ++i) sum = builder_.add(sum, terms[i]);
  // A lighting term's alpha is 1; a light shader's colour carries its own alpha, which the sum drops.
  if (!varying_terms.empty()) sum = builder_.masked(sum, builder_.constant(Colour{1, 1, 1, 1}), 0x8);
  return sum;
}

}  // namespace mpshade::ir::lowering
