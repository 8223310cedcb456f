// The gl12 machine description: nonterminals, and what each rule emits (internal to core/select).
#pragma once

#include <vector>

#include "core/select/gl12.h"

namespace mpshade::select::gl12 {

// The nonterminals: a value in the framebuffer; a value a geometry pass can draw as its source; a
// value saved in a temporary texture variable.
enum Nonterminal : int { fb = 0, geom = 1, tex = 2 };

// What the emitter does when it reduces a rule.
enum class Action {
  source_constant,
  source_parameter,
  source_texture,
  source_modulated_texture,  // Multiply(Texture, Constant) or Multiply(Constant, Texture)
  source_project,
  source_environment,
  source_ambient,
  source_diffuse,
  source_specular,
  source_variable,
  source_temporary,      // geom ← tex: restore a temporary
  save_temporary,        // tex ← fb: copy the framebuffer into a temporary
  incoming,              // fb: Framebuffer — the value is already there
  draw_replace,          // fb ← geom
  draw_blend,            // fb: Op(fb, geom) or Op(geom, fb), blended as the rule's blend state says
  draw_masked,           // fb: Masked(fb, geom)
  draw_modulated_blend,  // fb: Multiply(Multiply(fb, Texture), Constant) — one blend of texture · constant
  copy_lookup,
  copy_transform,
  copy_scale_bias,
  copy_clamp,  // an identity copy whose output isl's fragment clamping clamps
  nothing,     // e.g. Clamp at rgba8, where the format clamps every store
  copy_dependent_read,
};

struct RuleAction {
  Action action = Action::nothing;
  pass::Blend blend;  // for draw_blend
};

// The table and, index for index, the action of each rule.
struct Gl12Machine {
  RuleTable table;
  std::vector<RuleAction> actions;
};

Gl12Machine gl12_machine(Precision precision, CostModel cost_model);

}  // namespace mpshade::select::gl12
