// Mutation points, their alternatives, and the hooks that record them or install one mutant (mutation.h).
#include "conformance/mutation/mutation.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <utility>

#include "core/gl/state_mutation.h"
#include "core/ir/ir.h"
#include "core/pass/pass_text.h"
#include "core/select/gl12.h"
#include "core/select/rule_mutation.h"
#include "core/support/internal_error.h"

namespace mpshade::conformance::mutation {

namespace {

struct FieldInfo {
  Field field;
  const char* pass_name;  // as the pass list names it
  const char* gl_name;    // the GL call the executor makes with it
  int enumerators;        // values 0 … enumerators − 1; 2 for a bool; 0 for the alpha reference; −1: no value
};
constexpr int equations = 5, factors = 10, comparisons = 8, stencil_operations = 6;
constexpr FieldInfo fields[] = {
    {Field::operands_swapped, "operands swapped", "", -1},
    {Field::pass_dropped, "pass dropped", "", -1},
    {Field::texel_offset, "texture coordinates + (1/64, 1/64)", "", -1},
    {Field::blend_enabled, "blend.enabled", "glEnable(GL_BLEND)", 2},
    {Field::blend_equation, "blend.equation", "glBlendEquation(mode)", equations},
    {Field::blend_source, "blend.source", "glBlendFunc(sfactor)", factors},
    {Field::blend_destination, "blend.destination", "glBlendFunc(dfactor)", factors},
    {Field::mask_red, "mask.red", "glColorMask(red)", 2},
    {Field::mask_green, "mask.green", "glColorMask(green)", 2},
    {Field::mask_blue, "mask.blue", "glColorMask(blue)", 2},
    {Field::mask_alpha, "mask.alpha", "glColorMask(alpha)", 2},
    {Field::stencil_comparison, "stencil.comparison", "glStencilFunc(func)", comparisons},
    {Field::stencil_fail, "stencil.on_stencil_fail", "glStencilOp(sfail)", stencil_operations},
    {Field::stencil_depth_fail, "stencil.on_depth_fail", "glStencilOp(dpfail)", stencil_operations},
    {Field::stencil_pass, "stencil.on_pass", "glStencilOp(dppass)", stencil_operations},
    {Field::alpha_comparison, "alpha_test.comparison", "glAlphaFunc(func)", comparisons},
    {Field::alpha_reference, "alpha_test.reference", "glAlphaFunc(ref)", 0},
    {Field::depth_comparison, "depth.comparison", "glDepthFunc(func)", comparisons},
    {Field::depth_write, "depth.write", "glDepthMask(flag)", 2},
    {Field::fragment_clamp, "clamp_fragment_colours", "glClampColor(GL_CLAMP_FRAGMENT_COLOR)", 2},
};
const FieldInfo& info(Field field) {
  for (const FieldInfo& entry : fields)
    if (entry.field == field) return entry;
  MPSHADE_UNREACHABLE("mutation::Field");
}

// The state fields each site mutates. A rule's pass: what its action chooses (blend, mask); a control-flow pass:
// also its stencil and alpha test; the executor: everything it sets.
constexpr Field blend_and_mask[] = {Field::blend_enabled,     Field::blend_equation, Field::blend_source,
                                    Field::blend_destination, Field::mask_red,       Field::mask_green,
                                    Field::mask_blue,         Field::mask_alpha};
constexpr Field stencil_and_alpha[] = {Field::stencil_comparison, Field::stencil_fail,     Field::stencil_depth_fail,
                                       Field::stencil_pass,       Field::alpha_comparison, Field::alpha_reference};
constexpr Field depth[] = {Field::depth_comparison, Field::depth_write};

// A field's value in a state; nullopt where GL ignores it (factors with blending off, stencil operations that
// write no bit, a disabled test's function).
std::optional<double> read_field(const pass::PassState& state, Field field) {
  const auto index = [](auto enumerator) { return static_cast<double>(static_cast<int>(enumerator)); };
  switch (field) {
    case Field::blend_enabled: return state.blend.enabled ? 1 : 0;
    case Field::blend_equation: return state.blend.enabled ? std::optional(index(state.blend.equation)) : std::nullopt;
    case Field::blend_source: return state.blend.enabled ? std::optional(index(state.blend.source)) : std::nullopt;
    case Field::blend_destination:
      return state.blend.enabled ? std::optional(index(state.blend.destination)) : std::nullopt;
    case Field::mask_red: return state.mask.red ? 1 : 0;
    case Field::mask_green: return state.mask.green ? 1 : 0;
    case Field::mask_blue: return state.mask.blue ? 1 : 0;
    case Field::mask_alpha: return state.mask.alpha ? 1 : 0;
    case Field::stencil_comparison:
      return state.stencil.enabled ? std::optional(index(state.stencil.comparison)) : std::nullopt;
    case Field::stencil_fail:
    case Field::stencil_depth_fail:
    case Field::stencil_pass: {
      if (!state.stencil.enabled || state.stencil.write_mask == 0) return std::nullopt;
      const pass::StencilOperation operation = field == Field::stencil_fail         ? state.stencil.on_stencil_fail
                                               : field == Field::stencil_depth_fail ? state.stencil.on_depth_fail
                                                                                    : state.stencil.on_pass;
      return index(operation);
    }
    case Field::alpha_comparison:
      return state.alpha_test.enabled ? std::optional(index(state.alpha_test.comparison)) : std::nullopt;
    case Field::alpha_reference:
      return state.alpha_test.enabled ? std::optional(state.alpha_test.reference) : std::nullopt;
    case Field::depth_comparison:
      return state.depth.enabled ? std::optional(index(state.depth.comparison)) : std::nullopt;
    case Field::depth_write:
      return state.depth.enabled ? std::optional<double>(state.depth.write ? 1 : 0) : std::nullopt;
    default: return std::nullopt;
  }
}

void write_field(pass::PassState& state, Field field, double value) {
  const int v = static_cast<int>(value);
  switch (field) {
    case Field::blend_enabled:
      // Switched on, a blend adds (GL's default factors one, zero would draw as if it were off).
      if (v != 0 && !state.blend.enabled)
        state.blend = {true, pass::BlendEquation::add, pass::BlendFactor::one, pass::BlendFactor::one};
      state.blend.enabled = v != 0;
      return;
    case Field::blend_equation: state.blend.equation = static_cast<pass::BlendEquation>(v); return;
    case Field::blend_source: state.blend.source = static_cast<pass::BlendFactor>(v); return;
    case Field::blend_destination: state.blend.destination = static_cast<pass::BlendFactor>(v); return;
    case Field::mask_red: state.mask.red = v != 0; return;
    case Field::mask_green: state.mask.green = v != 0; return;
    case Field::mask_blue: state.mask.blue = v != 0; return;
    case Field::mask_alpha: state.mask.alpha = v != 0; return;
    case Field::stencil_comparison: state.stencil.comparison = static_cast<pass::Comparison>(v); return;
    case Field::stencil_fail: state.stencil.on_stencil_fail = static_cast<pass::StencilOperation>(v); return;
    case Field::stencil_depth_fail: state.stencil.on_depth_fail = static_cast<pass::StencilOperation>(v); return;
    case Field::stencil_pass: state.stencil.on_pass = static_cast<pass::StencilOperation>(v); return;
    case Field::alpha_comparison: state.alpha_test.comparison = static_cast<pass::Comparison>(v); return;
    case Field::alpha_reference: state.alpha_test.reference = value; return;
    case Field::depth_comparison: state.depth.comparison = static_cast<pass::Comparison>(v); return;
    case Field::depth_write: state.depth.write = v != 0; return;
    default: MPSHADE_UNREACHABLE("not a state field");
  }
}

std::string value_name(Field field, double value) {
  const int v = static_cast<int>(value);
  switch (field) {
    case Field::blend_equation: return pass::name(static_cast<pass::BlendEquation>(v));
    case Field::blend_source:
    case Field::blend_destination: return pass::name(static_cast<pass::BlendFactor>(v));
    case Field::stencil_comparison:
    case Field::alpha_comparison:
    case Field::depth_comparison: return pass::name(static_cast<pass::Comparison>(v));
    case Field::stencil_fail:
    case Field::stencil_depth_fail:
    case Field::stencil_pass: return pass::name(static_cast<pass::StencilOperation>(v));
    case Field::alpha_reference: {
      char text[32];
      std::snprintf(text, sizeof text, "%g", value);
      return text;
    }
    default: return v != 0 ? "on" : "off";
  }
}

std::string kind_of(const pass::Pass& emitted) {
  if (std::holds_alternative<pass::GeomPass>(emitted)) return "geometry";
  if (const auto* copy = std::get_if<pass::CopyPass>(&emitted))
    return copy->state.alpha_test.enabled ? "relation" : "copy";
  if (std::holds_alternative<pass::QueryPass>(emitted)) return "query";
  if (std::holds_alternative<pass::ClearPass>(emitted)) return "clear";
  return "save";
}

pass::PassState* state_of(pass::Pass& emitted) {
  if (auto* geometry = std::get_if<pass::GeomPass>(&emitted)) return &geometry->state;
  if (auto* copy = std::get_if<pass::CopyPass>(&emitted)) return &copy->state;
  if (auto* query = std::get_if<pass::QueryPass>(&emitted)) return &query->state;
  return nullptr;
}

// The points of one emitted pass.
std::vector<Point> emitted_points(std::string_view rule, pass::Pass& emitted) {
  const std::string kind = kind_of(emitted);
  std::vector<Point> points;
  const auto add = [&](Field field, double from) {
    points.push_back({Site::emitted_pass, std::string(rule), kind, field, from});
  };
  add(Field::pass_dropped, 0);
  if (const auto* geometry = std::get_if<pass::GeomPass>(&emitted))
    if (std::holds_alternative<pass::TextureLookup>(geometry->source)) add(Field::texel_offset, 0);
  const pass::PassState* state = state_of(emitted);
  if (!state) return points;
  if (kind != "query")
    for (Field field : blend_and_mask)
      if (auto value = read_field(*state, field)) add(field, *value);
  if (rule == select::control_flow_emission)
    for (Field field : stencil_and_alpha)
      if (auto value = read_field(*state, field)) add(field, *value);
  return points;
}

std::vector<Point> executor_points(const pass::PassState& state) {
  std::vector<Point> points;
  const auto add_all = [&](const auto& list) {
    for (Field field : list)
      if (auto value = read_field(state, field)) points.push_back({Site::executor_state, "", "", field, *value});
  };
  add_all(blend_and_mask);
  add_all(stencil_and_alpha);
  add_all(depth);
  return points;
}

void apply_to_pass(const Mutant& mutant, pass::Pass& emitted) {
  const Field field = mutant.point.field;
  if (field == Field::pass_dropped) {
    const pass::SourceOrigin origin = std::visit([](const auto& p) { return p.origin; }, emitted);
    emitted = pass::ClearPass{0, origin};  // clears no stencil bit: a pass that does nothing
    return;
  }
  if (field == Field::texel_offset) {
    // Only the rule's passes that draw a texture (the same rule may draw other sources elsewhere).
    auto* geometry = std::get_if<pass::GeomPass>(&emitted);
    auto* lookup = geometry ? std::get_if<pass::TextureLookup>(&geometry->source) : nullptr;
    if (lookup) {
      lookup->coordinate_matrix[3][0] += 1.0 / 64;
      lookup->coordinate_matrix[3][1] += 1.0 / 64;
    }
    return;
  }
  pass::PassState* state = state_of(emitted);
  if (state && read_field(*state, field) == mutant.point.from) write_field(*state, field, mutant.to);
}

// The rule table's rule names with their pattern's root operator (−1 for a chain rule), for coverage.
struct TableIndex {
  std::map<std::string, int, std::less<>> root_of;
  std::vector<std::pair<int, Point>> swaps;  // root operator, point
};
const TableIndex& table_index() {
  static const TableIndex index = [] {
    TableIndex built;
    const select::RuleTable table = select::gl12_rule_table(Precision::fp32, select::CostModel::passes);
    for (const select::Rule& rule : table.rules)
      built.root_of[rule.name] = rule.pattern.is_nonterminal ? -1 : rule.pattern.symbol;
    for (const Point& point : rule_table_points(table)) built.swaps.emplace_back(built.root_of.at(point.rule), point);
    return built;
  }();
  return index;
}

}  // namespace

std::string_view site_name(Site site) {
  switch (site) {
    case Site::rule_table: return "rule table";
    case Site::emitted_pass: return "emitted pass";
    case Site::executor_state: return "executor state";
  }
  MPSHADE_UNREACHABLE("mutation::Site");
}

std::string Point::key() const {
  char from_text[32];
  std::snprintf(from_text, sizeof from_text, "%.9g", from);
  return std::string(site_name(site)) + "|" + rule + "|" + pass_kind + "|" + info(field).pass_name + "|" + from_text;
}

std::optional<Point> parse_point(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t bar = key.find('|'); bar != std::string_view::npos; bar = key.find('|', start)) {
    parts.emplace_back(key.substr(start, bar - start));
    start = bar + 1;
  }
  parts.emplace_back(key.substr(start));
  if (parts.size() != 5) return std::nullopt;
  Point point;
  bool site_known = false;
  for (Site site : {Site::rule_table, Site::emitted_pass, Site::executor_state})
    if (parts[0] == site_name(site)) point.site = site, site_known = true;
  bool field_known = false;
  for (const FieldInfo& entry : fields)
    if (parts[3] == entry.pass_name) point.field = entry.field, field_known = true;
  if (!site_known || !field_known) return std::nullopt;
  point.rule = parts[1];
  point.pass_kind = parts[2];
  char* end = nullptr;
  point.from = std::strtod(parts[4].c_str(), &end);
  if (end == parts[4].c_str() || *end != '\0') return std::nullopt;
  return point;
}

std::string Mutant::name() const {
  const FieldInfo& field = info(point.field);
  std::string text(site_name(point.site));
  if (point.site != Site::executor_state) text += " · " + point.rule;
  if (point.site == Site::emitted_pass) text += " · " + point.pass_kind;
  if (field.enumerators < 0) return text + " · " + field.pass_name;
  text += " · ";
  text += point.site == Site::executor_state ? field.gl_name : field.pass_name;
  return text + " " + value_name(point.field, point.from) + " → " + value_name(point.field, to);
}

std::vector<double> alternatives(const Point& point) {
  const FieldInfo& field = info(point.field);
  if (field.enumerators < 0) return {1};
  if (field.enumerators == 0) {
    std::vector<double> moved;
    for (double step : {-0.25, 0.25})
      if (point.from + step >= 0 && point.from + step <= 1) moved.push_back(point.from + step);
    return moved;
  }
  std::vector<double> others;
  for (int value = 0; value < field.enumerators; ++value)
    if (value != static_cast<int>(point.from)) others.push_back(value);
  return others;
}

std::vector<Point> rule_table_points(const select::RuleTable& table) {
  std::vector<Point> points;
  for (const select::Rule& rule : table.rules) {
    const select::Pattern& pattern = rule.pattern;
    if (rule.result != 0 || pattern.is_nonterminal || pattern.children.size() != 2) continue;  // 0: gl12's fb
    if (pattern.children[0] == pattern.children[1]) continue;
    // The table holds both operand orders of a commutative operator (ir::commutes): swapping one gives another
    // correct table, not a mutant.
    if (ir::commutes(static_cast<ir::Kind>(pattern.symbol))) continue;
    points.push_back({Site::rule_table, rule.name, "", Field::operands_swapped, 0});
  }
  return points;
}

void Hooks::record(std::set<std::string>* exercised) {
  clear();  // the table index is built from the unmutated table
  const TableIndex& index = table_index();
  select::RuleMutationHooks rules;
  // A swapped pattern can only match where its root operator occurs: every case reducing a rule of that operator.
  rules.reduced = [exercised, &index](std::string_view rule) {
    auto found = index.root_of.find(rule);
    if (found == index.root_of.end() || found->second < 0) return;
    for (const auto& [root, point] : index.swaps)
      if (root == found->second) exercised->insert(point.key());
  };
  rules.emitted = [exercised](std::string_view rule, pass::Pass& emitted) {
    for (const Point& point : emitted_points(rule, emitted)) exercised->insert(point.key());
  };
  select::set_rule_mutation_hooks(std::move(rules));
  gl::StateMutationHooks state;
  state.state = [exercised](pass::PassState& applied) {
    for (const Point& point : executor_points(applied)) exercised->insert(point.key());
  };
  state.fragment_clamp = [exercised](bool& clamp) {
    exercised->insert(Point{Site::executor_state, "", "", Field::fragment_clamp, clamp ? 1.0 : 0.0}.key());
  };
  gl::set_state_mutation_hooks(std::move(state));
}

void Hooks::install(const Mutant& mutant) {
  clear();
  const Point& point = mutant.point;
  switch (point.site) {
    case Site::rule_table: {
      select::RuleMutationHooks rules;
      rules.table = [rule = point.rule](select::RuleTable& table) {
        for (select::Rule& candidate : table.rules)
          if (candidate.name == rule) std::swap(candidate.pattern.children[0], candidate.pattern.children[1]);
      };
      select::set_rule_mutation_hooks(std::move(rules));
      return;
    }
    case Site::emitted_pass: {
      select::RuleMutationHooks rules;
      rules.emitted = [mutant](std::string_view rule, pass::Pass& emitted) {
        if (rule == mutant.point.rule && kind_of(emitted) == mutant.point.pass_kind) apply_to_pass(mutant, emitted);
      };
      select::set_rule_mutation_hooks(std::move(rules));
      return;
    }
    case Site::executor_state: {
      gl::StateMutationHooks state;
      if (point.field == Field::fragment_clamp) {
        state.fragment_clamp = [mutant](bool& clamp) {
          if ((clamp ? 1.0 : 0.0) == mutant.point.from) clamp = mutant.to != 0;
        };
      } else {
        state.state = [mutant](pass::PassState& applied) {
          if (read_field(applied, mutant.point.field) == mutant.point.from)
            write_field(applied, mutant.point.field, mutant.to);
        };
      }
      gl::set_state_mutation_hooks(std::move(state));
      return;
    }
  }
}

void Hooks::clear() {
  select::set_rule_mutation_hooks({});
  gl::set_state_mutation_hooks({});
}

}  // namespace mpshade::conformance::mutation
