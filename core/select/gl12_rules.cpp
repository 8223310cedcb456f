// The gl12 rule table: one rule per way of computing a value with one OpenGL pass, written as a
// machine description (pattern ← cost, action). Patterns are over IR kinds (core/ir/ir_nodes.def). Each rule
// is written in one operand order; the table gets every commuted variant of it (ir::commutes), named
// "… (commuted)", right after it.
#include "core/select/gl12_rules.h"

#include "core/ir/ir.h"
#include "core/select/rule_mutation.h"
#include "core/support/internal_error.h"

namespace mpshade::select::gl12 {

namespace {

using ir::Kind;

Pattern op(Kind kind, std::vector<Pattern> children = {}) {
  return Pattern::op(static_cast<int>(kind), std::move(children));
}
Pattern nt(Nonterminal symbol) { return Pattern::nonterminal(symbol); }

pass::Blend blending(pass::BlendEquation equation, pass::BlendFactor source, pass::BlendFactor destination) {
  return {true, equation, source, destination};
}

// What each kind of pass costs under a cost model. A geometry pass costs `draw`, plus the extra of its source
// (the source's leaf rule pays it, so a cover's cost is the sum over its passes); a copy pass costs its pixel
// operation's figure.
struct PassCosts {
  double draw;            // a geometry pass drawing a constant colour, blended or not
  double texture;         // extra for a texture source (texture, project, environment, modulated texture)
  double lighting;        // extra for a diffuse or specular source (fragment lighting)
  double restore;         // extra for restoring a texture variable
  double save;            // copying the framebuffer into a texture variable
  double colour_matrix;   // copy through the colour matrix
  double lookup;          // copy through per-channel lookup tables
  double scale_bias;      // copy with scale and bias (also isl's clamp copy)
  double dependent_read;  // copy through a dependent texture read
};

// estimated_time: the marginal wall time, in microseconds, that one pass of the kind over 256 × 256 pixels
// adds to a frame on this machine's llvmpipe — `marginal_us_per_pass` of perf/pass_kind_benchmark, the median
// over 5 repetitions and the three precisions (which differed by less than the run-to-run spread), rounded
// to two figures. What matters to a cover are the ratios: lighting ≈ 15 constant draws, a restore ≈ 1.5,
// a save ≈ 0.7 (core/select/README.md, "Cost models", has the measurement and its conditions).
constexpr PassCosts measured_time{
    300,   // draw: a constant colour
    750,   // texture: 1050 for a texture pass
    4300,  // lighting: 4600 for a diffuse or specular pass
    150,   // restore: 450 for a restore pass
    200,   // save: glCopyTexSubImage2D
    900,   // colour matrix copy
    1700,  // lookup-table copy
    600,   // scale-and-bias copy
    650,   // dependent-read copy
};

PassCosts pass_costs(CostModel model) {
  switch (model) {
    case CostModel::passes: return {1, 0, 0, 0, 1, 1, 1, 1, 1};
    case CostModel::estimated_time: return measured_time;
  }
  MPSHADE_UNREACHABLE("CostModel");
}

}  // namespace

Gl12Machine gl12_machine(Precision precision, CostModel cost_model) {
  using pass::BlendEquation;
  using pass::BlendFactor;
  const PassCosts cost = pass_costs(cost_model);
  // isl's clamp after an add or subtract: an identity copy clamped by fragment clamping, or nothing at
  // rgba8, whose stores clamp anyway.
  const double clamp_cost = precision == Precision::rgba8 ? 0 : cost.scale_bias;
  const Action clamp_action = precision == Precision::rgba8 ? Action::nothing : Action::copy_clamp;

  struct Entry {
    const char* name;
    Nonterminal result;
    Pattern pattern;
    double cost;
    RuleAction action;
  };
  auto draw = [](pass::Blend b) { return RuleAction{Action::draw_blend, b}; };
  const pass::Blend modulate = blending(BlendEquation::add, BlendFactor::destination_colour, BlendFactor::zero);
  const pass::Blend add = blending(BlendEquation::add, BlendFactor::one, BlendFactor::one);
  const pass::Blend subtract_drawn = blending(BlendEquation::reverse_subtract, BlendFactor::one, BlendFactor::one);
  const pass::Blend subtract_from_drawn = blending(BlendEquation::subtract, BlendFactor::one, BlendFactor::one);
  const pass::Blend minimum = blending(BlendEquation::min, BlendFactor::one, BlendFactor::one);
  const pass::Blend maximum = blending(BlendEquation::max, BlendFactor::one, BlendFactor::one);

  // clang-format off
  const std::vector<Entry> entries = {
    // ---- what one geometry pass can draw (the pass that draws it pays) ----
    {"geom: Constant",                       geom, op(Kind::Constant),    0, {Action::source_constant, {}}},
    {"geom: Parameter",                      geom, op(Kind::Parameter),   0, {Action::source_parameter, {}}},
    {"geom: Texture",                        geom, op(Kind::Texture),     cost.texture, {Action::source_texture, {}}},
    {"geom: Multiply(Texture, Constant) — GL_MODULATE", geom, op(Kind::Multiply, {op(Kind::Texture), op(Kind::Constant)}), cost.texture, {Action::source_modulated_texture, {}}},
    {"geom: Project",                        geom, op(Kind::Project),     cost.texture, {Action::source_project, {}}},
    {"geom: Environment",                    geom, op(Kind::Environment), cost.texture, {Action::source_environment, {}}},
    {"geom: Ambient",                        geom, op(Kind::Ambient),     0, {Action::source_ambient, {}}},
    {"geom: Diffuse",                        geom, op(Kind::Diffuse),     cost.lighting, {Action::source_diffuse, {}}},
    {"geom: Specular",                       geom, op(Kind::Specular),    cost.lighting, {Action::source_specular, {}}},
    {"geom: Variable — restore a saved variable", geom, op(Kind::Variable), cost.restore, {Action::source_variable, {}}},
    {"geom: tex — restore a temporary",      geom, nt(tex),               cost.restore, {Action::source_temporary, {}}},
    // ---- saving ----
    {"tex: fb — copy the framebuffer to a texture", tex, nt(fb),          cost.save, {Action::save_temporary, {}}},
    // ---- the framebuffer ----
    {"fb: Framebuffer",                      fb, op(Kind::Framebuffer),   0, {Action::incoming, {}}},
    {"fb: geom — draw",                      fb, nt(geom),                cost.draw, {Action::draw_replace, {}}},
    {"fb: Multiply(fb, geom) — blend dst·src", fb, op(Kind::Multiply, {nt(fb), nt(geom)}), cost.draw, draw(modulate)},
    {"fb: Add(fb, geom) — blend src + dst",  fb, op(Kind::Add, {nt(fb), nt(geom)}),      cost.draw, draw(add)},
    {"fb: Subtract(fb, geom) — blend dst − src", fb, op(Kind::Subtract, {nt(fb), nt(geom)}), cost.draw, draw(subtract_drawn)},
    {"fb: Subtract(geom, fb) — blend src − dst", fb, op(Kind::Subtract, {nt(geom), nt(fb)}), cost.draw, draw(subtract_from_drawn)},
    {"fb: Minimum(fb, geom) — blend min",    fb, op(Kind::Minimum, {nt(fb), nt(geom)}),  cost.draw, draw(minimum)},
    {"fb: Maximum(fb, geom) — blend max",    fb, op(Kind::Maximum, {nt(fb), nt(geom)}),  cost.draw, draw(maximum)},
    {"fb: Blend(fb, geom) — src + dst·(1 − src)", fb, op(Kind::Blend, {nt(fb), nt(geom)}), cost.draw,
     draw(blending(BlendEquation::add, BlendFactor::one, BlendFactor::one_minus_source_colour))},
    {"fb: Over(fb, geom) — src·(1 − dst.a) + dst·dst.a", fb, op(Kind::Over, {nt(fb), nt(geom)}), cost.draw,
     draw(blending(BlendEquation::add, BlendFactor::one_minus_destination_alpha, BlendFactor::destination_alpha))},
    {"fb: Under(fb, geom) — src·src.a + dst·(1 − src.a)", fb, op(Kind::Under, {nt(fb), nt(geom)}), cost.draw,
     draw(blending(BlendEquation::add, BlendFactor::source_alpha, BlendFactor::one_minus_source_alpha))},
    {"fb: Masked(fb, geom) — draw under a colour mask", fb, op(Kind::Masked, {nt(fb), nt(geom)}), cost.draw, {Action::draw_masked, {}}},
    // (FB · t) · c = FB · (t · c): one GL_MODULATE texture pass blended dst·src instead of two blends. Exact in
    // real arithmetic; in the formats it rounds once where the two blends round twice.
    {"fb: Multiply(Multiply(fb, Texture), Constant) — blend dst·(texture·constant)", fb,
     op(Kind::Multiply, {op(Kind::Multiply, {nt(fb), op(Kind::Texture)}), op(Kind::Constant)}), cost.draw + cost.texture,
     {Action::draw_modulated_blend, modulate}},
    // ---- pixel operations: one copy pass each ----
    {"fb: Lookup(fb) — copy through a lookup table", fb, op(Kind::Lookup, {nt(fb)}),    cost.lookup, {Action::copy_lookup, {}}},
    {"fb: Transform(fb) — copy through the colour matrix", fb, op(Kind::Transform, {nt(fb)}), cost.colour_matrix, {Action::copy_transform, {}}},
    {"fb: ScaleBias(fb) — copy with scale and bias", fb, op(Kind::ScaleBias, {nt(fb)}), cost.scale_bias, {Action::copy_scale_bias, {}}},
    {"fb: Clamp(fb) — clamp to [0, 1]",     fb, op(Kind::Clamp, {nt(fb)}),              clamp_cost, {clamp_action, {}}},
    {"fb: DependentRead(fb) — pixel texture", fb, op(Kind::DependentRead, {nt(fb)}),    cost.dependent_read, {Action::copy_dependent_read, {}}},
  };
  // clang-format on

  Gl12Machine machine;
  for (int k = 0; k < ir::kind_count; ++k)
    machine.table.operator_names.emplace_back(ir::kind_name(static_cast<Kind>(k)));
  machine.table.nonterminal_names = {"fb", "geom", "tex"};
  const auto commutes = [](int kind) { return ir::commutes(static_cast<Kind>(kind)); };
  for (const Entry& entry : entries) {
    const std::vector<Pattern> variants = commuted_variants(entry.pattern, commutes);
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const std::string name = v == 0 ? std::string(entry.name) : std::string(entry.name) + " (commuted)";
      machine.table.rules.push_back({name, entry.result, variants[v], entry.cost, {}});
      machine.actions.push_back(entry.action);  // every action finds its operands by kind, not by position
    }
  }
  mutate_rule_table(machine.table);  // the mutation-score harness only (rule_mutation.h)
  return machine;
}

}  // namespace mpshade::select::gl12
