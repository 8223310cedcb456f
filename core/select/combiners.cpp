// Target combiners: folds runs of gl12's blend passes into chains of texture-environment stages.
//
// The folding is a peephole over gl12's pass list, so combiners never draws more passes than gl12 (the pass-count
// gate checks it on every corpus test). Two kinds of run fold:
//   replace run:  FB = s₀; FB = FB ∘₁ s₁; …        → one pass drawing stages(s₀ ∘₁ s₁ …), blending off
//   blend run:    FB = FB ∘ s₀; FB = FB ∘ s₁; …    → one pass drawing stages(s₀ • s₁ …) blended ∘ once
// where each ∘ is a blend the stages can compute with the framebuffer's value as "previous", and • is the
// operation that collects a blend run's sources (FB·a·b = FB·(a·b); (FB + a) + b = FB + (a + b); (FB − a) − b =
// FB − (a + b)). Every stage clamps to [0, 1]; gl12's passes clamp at the same places wherever a run is folded:
// in isl every fragment colour is clamped and every add or subtract is followed by a clamp pass, and at rgba8
// the stores and the blend inputs clamp. With every value in [0, 1], clamp(clamp(F + a) + b) = clamp(F +
// clamp(a + b)) and clamp(clamp(F − a) − b) = clamp(F − clamp(a + b)) (if a + b > 1 both sides are 1, resp. 0),
// so the blend run's collected clamp changes nothing. Elsewhere (isl+ at fp16 and fp32, whose values leave
// [0, 1]) nothing folds and combiners is gl12.
//
// Lighting does not enter the stages: fixed-function lighting is per vertex, the reference lights per pixel.
// A lighting term stays gl12's fragment-lighting pass, and the stages reach it through the next pass's blend
// (a blend run after it folds). Environment maps stay gl12's too (the sphere-map coordinate is per fragment).
#include "core/select/combiners.h"

#include <algorithm>
#include <optional>
#include <set>

#include "core/select/gl12.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

using pass::BlendEquation;
using pass::BlendFactor;
using pass::CombineArgument;
using pass::CombineFunction;
using pass::CombineOperand;
using pass::CombinerStage;
using pass::CombineSource;

// What a stage argument reads of a geometry pass's source: a constant (the stage's environment colour or the
// primary colour) or a texture unit's texel, with a texture lookup's GL_MODULATE colour still to apply.
struct StageOperand {
  bool is_texture = false;
  pass::ConstantColour constant;
  pass::StageTexture texture;
  pass::Colour modulate{1, 1, 1, 1};
};

// Whether every channel of `colour` lies in [0, 1].
bool in_unit_range(const pass::Colour& colour) {
  return std::all_of(colour.begin(), colour.end(), [](double c) { return c >= 0 && c <= 1; });
}

// The operand of a geometry pass's source, where the stages compute with it what gl12's pass does: every argument
// of a stage must lie in [0, 1]. The GL clamps only where a function can leave the range (llvmpipe does not clamp
// replace, modulate or interpolate, and clamps the environment colour only under fragment clamping; measured,
// core/select/README.md "combiners"), so a texture is folded only when its texels are known to lie in [0, 1], a
// constant only when it does, and a hidden parameter only under isl's fragment clamping.
std::optional<StageOperand> stage_operand(const pass::FragmentSource& source, const pass::PassProgram& program,
                                          const SelectionOptions& options) {
  StageOperand operand;
  auto texels_in_unit_range = [&](const std::string& texture) {
    auto found = options.texture_ranges.find(texture);
    if (found == options.texture_ranges.end()) return false;
    return std::all_of(found->second.begin(), found->second.end(),
                       [](const ir::Interval& channel) { return channel.low >= 0 && channel.high <= 1; });
  };
  if (const auto* constant = std::get_if<pass::ConstantColour>(&source)) {
    const bool known = constant->parameter_slot < 0 ? in_unit_range(constant->value) : program.clamp_fragment_colours;
    if (!known) return std::nullopt;
    operand.constant = *constant;
    return operand;
  }
  operand.is_texture = true;
  if (const auto* lookup = std::get_if<pass::TextureLookup>(&source)) {
    if (!texels_in_unit_range(lookup->texture)) return std::nullopt;
    pass::TextureLookup unmodulated = *lookup;
    unmodulated.modulate = {1, 1, 1, 1};
    operand.texture = unmodulated;
    operand.modulate = lookup->modulate;
  } else if (const auto* projective = std::get_if<pass::ProjectiveLookup>(&source)) {
    if (!texels_in_unit_range(projective->texture)) return std::nullopt;
    operand.texture = *projective;
  } else if (const auto* restore = std::get_if<pass::RestoreVariable>(&source)) {
    operand.texture = *restore;  // a saved framebuffer: in [0, 1] wherever a run folds
  } else {
    return std::nullopt;  // lighting and environment maps: per-fragment values the stages cannot compute
  }
  return operand;
}

bool unmodulated(const StageOperand& operand) { return operand.modulate == pass::Colour{1, 1, 1, 1}; }

// A colour c ≥ 0 as (c / scale, scale) with scale ∈ {1, 2, 4} the smallest for which c / scale ≤ 1 (GL clamps
// the primary and constant colours to [0, 1], and a stage's scale restores what lies above); RGB and alpha take
// their own scale. nullopt when a channel is negative or above 4.
struct ScaledColour {
  pass::Colour colour;
  int rgb_scale = 1, alpha_scale = 1;
};
std::optional<ScaledColour> scaled(const pass::Colour& c) {
  auto scale_for = [](double largest) -> int {
    for (int scale : {1, 2, 4})
      if (largest <= scale) return scale;
    return 0;
  };
  for (double channel : c)
    if (!(channel >= 0)) return std::nullopt;
  const int rgb = scale_for(std::max({c[0], c[1], c[2]})), alpha = scale_for(c[3]);
  if (rgb == 0 || alpha == 0) return std::nullopt;
  return ScaledColour{{c[0] / rgb, c[1] / rgb, c[2] / rgb, c[3] / alpha}, rgb, alpha};
}

CombineArgument argument(CombineSource source, CombineOperand operand = CombineOperand::colour) {
  return {source, operand};
}
const CombineArgument previous = argument(CombineSource::previous);

// A stage `function` of `arguments`, reading `operand` where an argument's source is the texture or the constant.
CombinerStage stage(CombineFunction function, std::array<CombineArgument, 3> arguments, const StageOperand& operand) {
  CombinerStage made;
  made.function = function;
  made.arguments = arguments;
  if (operand.is_texture) {
    made.texture = operand.texture;
  } else {
    made.constant = operand.constant;
  }
  return made;
}
CombineArgument read(const StageOperand& operand, CombineOperand how = CombineOperand::colour) {
  return argument(operand.is_texture ? CombineSource::texture : CombineSource::constant, how);
}

// The stages that multiply "previous" by a texture lookup's GL_MODULATE colour (none when it is 1).
std::optional<std::vector<CombinerStage>> modulate_stages(const StageOperand& operand) {
  if (unmodulated(operand)) return std::vector<CombinerStage>{};
  const std::optional<ScaledColour> colour = scaled(operand.modulate);
  if (!colour) return std::nullopt;
  StageOperand constant;
  constant.constant.value = colour->colour;
  CombinerStage times = stage(CombineFunction::modulate, {previous, read(constant)}, constant);
  times.rgb_scale = colour->rgb_scale;
  times.alpha_scale = colour->alpha_scale;
  return std::vector<CombinerStage>{times};
}

// The blends a stage can compute with the framebuffer as "previous": the rule table's blends (gl12_rules.cpp).
enum class StageBlend { modulate, add, subtract_drawn, subtract_from_drawn, blend, over, under };

std::optional<StageBlend> stage_blend(const pass::Blend& blend) {
  auto is = [&](BlendEquation equation, BlendFactor source, BlendFactor destination) {
    return blend.enabled && blend.equation == equation && blend.source == source && blend.destination == destination;
  };
  if (is(BlendEquation::add, BlendFactor::destination_colour, BlendFactor::zero) ||
      is(BlendEquation::add, BlendFactor::zero, BlendFactor::source_colour))
    return StageBlend::modulate;
  if (is(BlendEquation::add, BlendFactor::one, BlendFactor::one)) return StageBlend::add;
  if (is(BlendEquation::reverse_subtract, BlendFactor::one, BlendFactor::one)) return StageBlend::subtract_drawn;
  if (is(BlendEquation::subtract, BlendFactor::one, BlendFactor::one)) return StageBlend::subtract_from_drawn;
  if (is(BlendEquation::add, BlendFactor::one, BlendFactor::one_minus_source_colour)) return StageBlend::blend;
  if (is(BlendEquation::add, BlendFactor::one_minus_destination_alpha, BlendFactor::destination_alpha))
    return StageBlend::over;
  if (is(BlendEquation::add, BlendFactor::source_alpha, BlendFactor::one_minus_source_alpha)) return StageBlend::under;
  return std::nullopt;
}

// The stages computing `previous ∘ s` for blend ∘ (previous standing for the framebuffer): the table of the
// folding, one line per blend. nullopt where no stage sequence computes it.
std::optional<std::vector<CombinerStage>> blend_stages(StageBlend blend, const StageOperand& s) {
  using F = CombineFunction;
  using O = CombineOperand;
  if (blend == StageBlend::modulate) {  // FB · (t · m) = (FB · t) · m
    std::optional<std::vector<CombinerStage>> after = modulate_stages(s);
    if (!after) return std::nullopt;
    std::vector<CombinerStage> stages{stage(F::modulate, {previous, read(s)}, s)};
    stages.insert(stages.end(), after->begin(), after->end());
    return stages;
  }
  if (!unmodulated(s)) return std::nullopt;  // one stage cannot both modulate a texel and combine it
  switch (blend) {
    case StageBlend::add: return std::vector{stage(F::add, {previous, read(s)}, s)};
    case StageBlend::subtract_drawn: return std::vector{stage(F::subtract, {previous, read(s)}, s)};
    case StageBlend::subtract_from_drawn: return std::vector{stage(F::subtract, {read(s), previous}, s)};
    case StageBlend::blend:  // s + FB·(1 − s)
      if (s.is_texture) {
        CombinerStage mix = stage(F::interpolate, {argument(CombineSource::constant), previous, read(s)}, s);
        mix.constant.value = {1, 1, 1, 1};
        return std::vector{mix};
      }
      return std::vector{stage(F::modulate, {previous, read(s, O::one_minus_colour)}, s),
                         stage(F::add, {previous, read(s)}, s)};
    case StageBlend::over:  // s·(1 − FB.a) + FB·FB.a
      return std::vector{stage(F::interpolate, {previous, read(s), argument(CombineSource::previous, O::alpha)}, s)};
    case StageBlend::under:  // s·s.a + FB·(1 − s.a)
      return std::vector{stage(F::interpolate, {read(s), previous, read(s, O::alpha)}, s)};
    case StageBlend::modulate: break;
  }
  MPSHADE_UNREACHABLE("StageBlend");
}

// The chain that starts with `s` alone: the primary colour, and the stages that make "previous" equal s.
std::optional<pass::CombinerPass> chain_from(const StageOperand& s) {
  pass::CombinerPass chain;
  if (!s.is_texture) {
    chain.primary_colour = s.constant;
    return chain;
  }
  if (unmodulated(s)) {
    chain.stages.push_back(stage(CombineFunction::replace, {read(s)}, s));
    return chain;
  }
  const std::optional<ScaledColour> colour = scaled(s.modulate);
  if (!colour) return std::nullopt;
  chain.primary_colour.value = colour->colour;
  CombinerStage times = stage(CombineFunction::modulate, {read(s), argument(CombineSource::primary_colour)}, s);
  times.rgb_scale = colour->rgb_scale;
  times.alpha_scale = colour->alpha_scale;
  chain.stages.push_back(times);
  return chain;
}

// An identity copy: the clamp pass isl's adds and subtracts get at fp16 and fp32 (gl12_rules.cpp, copy_clamp).
bool is_clamp_pass(const pass::Pass& p) {
  const auto* copy = std::get_if<pass::CopyPass>(&p);
  if (!copy || copy->state.blend.enabled || copy->state.alpha_test.enabled) return false;
  if (copy->state.stencil.enabled && copy->state.stencil.write_mask != 0) return false;
  const auto* scale = std::get_if<pass::ScaleBias>(&copy->operation);
  return scale && scale->scale == pass::Colour{1, 1, 1, 1} && scale->bias == pass::Colour{0, 0, 0, 0};
}

// Whether geometry pass `next` draws exactly the pixels `first` draws and changes nothing but the colour.
bool same_pixels(const pass::GeomPass& first, const pass::GeomPass& next) {
  const pass::PassState &a = first.state, &b = next.state;
  auto writes_stencil = [](const pass::PassState& s) { return s.stencil.enabled && s.stencil.write_mask != 0; };
  return first.coverage == next.coverage && a.stencil == b.stencil && a.depth == b.depth && a.mask == b.mask &&
         !a.alpha_test.enabled && !b.alpha_test.enabled && !writes_stencil(a) && !writes_stencil(b);
}

class Folder {
 public:
  Folder(const pass::PassProgram& program, const SelectionOptions& options, int max_stages, std::string& explanation)
      : program_(program), options_(options), in_(program.passes), max_stages_(max_stages), explanation_(explanation) {
    for (const pass::Pass& p : in_)
      if (const auto* query = std::get_if<pass::QueryPass>(&p)) jump_targets_.insert(query->jump_to);
  }

  std::vector<pass::Pass> run() {
    std::vector<int> new_index(in_.size() + 1, -1);
    std::size_t index = 0;
    while (index < in_.size()) {
      new_index[index] = static_cast<int>(out_.size());
      const std::size_t end = fold_from(index);
      for (std::size_t k = index + 1; k < end; ++k) new_index[k] = new_index[index];
      index = end;
    }
    for (pass::Pass& p : out_)
      if (auto* query = std::get_if<pass::QueryPass>(&p)) {
        MPSHADE_ASSERT(new_index.at(static_cast<std::size_t>(query->jump_to)) >= 0, "a loop jumps into a folded run");
        query->jump_to = new_index[static_cast<std::size_t>(query->jump_to)];
      }
    return std::move(out_);
  }

 private:
  // Folds the longest run starting at pass `first` into out_ (or copies pass `first` alone); returns the index
  // after what it consumed.
  std::size_t fold_from(std::size_t first) {
    const auto* start = std::get_if<pass::GeomPass>(&in_[first]);
    std::optional<StageOperand> first_operand = start ? operand_of(start->source) : std::nullopt;
    std::optional<pass::CombinerPass> chain = first_operand ? chain_from(*first_operand) : std::nullopt;
    // A replace run starts with a pass that overwrites; a blend run with a blend whose sources collect.
    std::optional<StageBlend> collected;
    if (chain && start->state.blend.enabled) {
      collected = stage_blend(start->state.blend);
      if (collected != StageBlend::modulate && collected != StageBlend::add && collected != StageBlend::subtract_drawn)
        chain.reset();
    }
    if (!chain || static_cast<int>(chain->stages.size()) > max_stages_) {
      out_.push_back(in_[first]);
      return first + 1;
    }
    std::size_t next = first + 1, end = first + 1;
    int folded = 1;
    bool clamp_after_end = false;  // whether a clamp pass followed the last folded pass
    while (next < in_.size()) {
      std::size_t candidate = next;
      bool clamp_between = false;
      while (candidate < in_.size() && is_clamp_pass(in_[candidate]) && !jump_targets_.contains(candidate)) {
        clamp_between = true;
        ++candidate;
      }
      if (clamp_between && candidate > end) {
        // The clamps directly after the run so far belong to it whether or not the run goes on.
        end = candidate;
        clamp_after_end = true;
      }
      if (candidate >= in_.size() || jump_targets_.contains(candidate)) break;
      const auto* geom = std::get_if<pass::GeomPass>(&in_[candidate]);
      if (!geom || !same_pixels(*start, *geom)) break;
      std::optional<StageOperand> operand = operand_of(geom->source);
      std::optional<StageBlend> blend = stage_blend(geom->state.blend);
      if (!operand || !blend || (collected && blend != collected)) break;
      std::optional<std::vector<CombinerStage>> stages =
          collected
              ? blend_stages(*collected == StageBlend::modulate ? StageBlend::modulate : StageBlend::add, *operand)
              : blend_stages(*blend, *operand);
      if (!stages || static_cast<int>(chain->stages.size() + stages->size()) > max_stages_) break;
      chain->stages.insert(chain->stages.end(), stages->begin(), stages->end());
      ++folded;
      next = end = candidate + 1;
      clamp_after_end = false;
    }
    if (folded == 1) {
      out_.push_back(in_[first]);
      return first + 1;
    }
    chain->coverage = start->coverage;
    chain->state = start->state;
    chain->origin = start->origin;
    explanation_ += "passes " + std::to_string(first) + "–" + std::to_string(end - 1) + " (line " +
                    std::to_string(start->origin.line) + "): " + std::to_string(folded) + " blends folded into " +
                    std::to_string(chain->stages.size()) + " texture-environment stages\n";
    out_.emplace_back(std::move(*chain));
    // A replace run's stages clamp its result; a blend run's additive blend can leave [0, 1]: its clamp stays.
    if (collected && collected != StageBlend::modulate && clamp_after_end) out_.push_back(in_[end - 1]);
    return end;
  }

  std::optional<StageOperand> operand_of(const pass::FragmentSource& source) const {
    return stage_operand(source, program_, options_);
  }

  const pass::PassProgram& program_;
  const SelectionOptions& options_;
  const std::vector<pass::Pass>& in_;
  int max_stages_;
  std::string& explanation_;
  std::set<std::size_t> jump_targets_;
  std::vector<pass::Pass> out_;
};

class CombinersTarget final : public Target {
 public:
  std::string_view name() const override { return "combiners"; }
  std::string_view summary() const override {
    return "gl12 with texture-environment stages (ARB_texture_env_combine): runs of blends folded into one pass of "
           "up to 8 stages";
  }
  TargetCapabilities capabilities() const override {
    TargetCapabilities capabilities = gl12_target().capabilities();
    capabilities.never_more_passes_than_gl12 = true;
    return capabilities;
  }
  bool draws_in_one_pass(const ir::Expressions& expressions, ir::NodeId root) const override {
    return gl12_target().draws_in_one_pass(expressions, root);
  }
  std::set<int> variables_worth_saving(const ir::Shader& shader, const SelectionOptions& options) const override {
    return gl12_target().variables_worth_saving(shader, options);
  }
  SelectionResult select(const ir::Shader& shader, const SelectionOptions& options) const override {
    return select_combiners(shader, options);
  }
};

}  // namespace

pass::PassProgram fold_into_stages(const pass::PassProgram& gl12_program, const SelectionOptions& options,
                                   int max_stages, std::string& explanation) {
  pass::PassProgram folded = gl12_program;
  const Precision precision = options.precision;
  if (!gl12_program.clamp_fragment_colours && precision != Precision::rgba8) {
    explanation += "no run folds: isl+ values leave [0, 1] at " + std::string(precision_name(precision)) +
                   ", where every stage would clamp them\n";
    return folded;
  }
  folded.passes = Folder(gl12_program, options, max_stages, explanation).run();
  return folded;
}

SelectionResult select_combiners(const ir::Shader& shader, const SelectionOptions& options) {
  SelectionResult result = select_gl12(shader, options);
  std::string folding;
  result.program = fold_into_stages(result.program, options, combiners_max_stages, folding);
  result.explanation += "target combiners: " + std::to_string(result.program.passes.size()) + " passes\n" + folding;
  return result;
}

const Target& combiners_target() {
  static const CombinersTarget target;
  return target;
}

}  // namespace mpshade::select
