// Covers each framebuffer statement's tree with gl12 rules and emits the passes, with stencil-bit
// allocation for varying control flow and live-range allocation of texture variables.
#include "core/select/gl12.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "core/ir/ir.h"
#include "core/select/gl12_rules.h"
#include "core/select/math_tables.h"
#include "core/select/rule_mutation.h"
#include "core/select/stencil_conditions.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

RuleTable gl12_rule_table(Precision precision, CostModel cost_model) {
  return gl12::gl12_machine(precision, cost_model).table;
}

namespace {

using gl12::Action;

// The tree rooted at `root`, flattened for the matcher; `node_of`, when given, receives each subject node's
// IR node.
int flatten_subject(const ir::Expressions& expressions, ir::NodeId root, SubjectTree& tree,
                    std::map<int, ir::NodeId>* node_of = nullptr) {
  int index = static_cast<int>(tree.nodes.size());
  tree.nodes.push_back({static_cast<int>(expressions[root].kind), {}});
  if (node_of) (*node_of)[index] = root;
  std::vector<int> children;
  for (ir::NodeId operand : expressions[root].operands)
    children.push_back(flatten_subject(expressions, operand, tree, node_of));
  tree.nodes[static_cast<size_t>(index)].children = std::move(children);
  return index;
}

// gl12's geom rules that draw a tree by themselves: every rule deriving geom whose pattern has no nonterminal
// leaf (so not the chain through a saved temporary). Precision and cost model change costs, not which apply.
const RuleTable& one_pass_geom_rules() {
  static const RuleTable table = [] {
    RuleTable all = gl12_rule_table(Precision::fp32, CostModel::passes);
    const std::function<bool(const Pattern&)> closed = [&](const Pattern& pattern) {
      if (pattern.is_nonterminal) return false;
      for (const Pattern& child : pattern.children)
        if (!closed(child)) return false;
      return true;
    };
    RuleTable direct{all.operator_names, all.nonterminal_names, {}};
    for (const Rule& rule : all.rules)
      if (rule.result == gl12::geom && closed(rule.pattern)) direct.rules.push_back(rule);
    return direct;
  }();
  return table;
}

// What the cheapest cover of `root` as a framebuffer value costs, by itself.
double framebuffer_cost(const RuleTable& table, const ir::Expressions& expressions, ir::NodeId root) {
  SubjectTree tree;
  tree.root = flatten_subject(expressions, root, tree);
  return label_tree(table, tree).cost.at(static_cast<size_t>(tree.root)).at(gl12::fb);
}

// Texture variables by live range: user variables from their save to their last use, temporaries
// from their save to the pass that restores them; a released variable is handed out again.
class TextureVariables {
 public:
  int acquire() {
    if (!free_.empty()) {
      int v = *free_.begin();
      free_.erase(free_.begin());
      return v;
    }
    return count_++;
  }
  void release(int v) { free_.insert(v); }
  int count() const { return count_; }

 private:
  std::set<int> free_;
  int count_ = 0;
};

// The last statement position that reads each user variable. Positions number statements in emission
// order; anything read or written inside a loop lives until the loop's end, because the body repeats.
class LastUse {
 public:
  explicit LastUse(const ir::Shader& shader) : shader_(shader) { walk(shader.body, -1); }
  int of(int variable) const {
    auto found = last_.find(variable);
    return found == last_.end() ? -1 : found->second;
  }

 private:
  void note_reads(ir::NodeId root, int position) {
    const ir::Node& node = shader_.expressions[root];
    if (node.kind == ir::Kind::Variable) last_[node.index] = std::max(last_[node.index], position);
    for (ir::NodeId operand : node.operands) note_reads(operand, position);
  }
  // loop_end ≥ 0: inside a loop ending at that position.
  void walk(const std::vector<ir::Statement>& block, int loop_end) {
    for (const ir::Statement& statement : block) {
      int position = next_++;
      if (const auto* write = std::get_if<ir::FramebufferWrite>(&statement)) {
        note_reads(write->tree, loop_end >= 0 ? loop_end : position);
      } else if (const auto* save = std::get_if<ir::SaveVariable>(&statement)) {
        if (loop_end >= 0) last_[save->variable] = std::max(last_[save->variable], loop_end);
      } else if (const auto* conditional = std::get_if<ir::Conditional>(&statement)) {
        walk(conditional->then_branch, loop_end);
        walk(conditional->else_branch, loop_end);
      } else if (const auto* loop = std::get_if<ir::Loop>(&statement)) {
        int end = next_ + count(loop->body);
        walk(loop->body, loop_end >= 0 ? std::max(loop_end, end) : end);
      }
    }
  }
  int count(const std::vector<ir::Statement>& block) const {
    int n = 0;
    for (const ir::Statement& statement : block) {
      ++n;
      if (const auto* conditional = std::get_if<ir::Conditional>(&statement))
        n += count(conditional->then_branch) + count(conditional->else_branch);
      if (const auto* loop = std::get_if<ir::Loop>(&statement)) n += count(loop->body);
    }
    return n;
  }
  const ir::Shader& shader_;
  std::map<int, int> last_;
  int next_ = 0;
};

class Emitter {
 public:
  Emitter(const ir::Shader& shader, const SelectionOptions& options)
      : shader_(shader), machine_(gl12::gl12_machine(options.precision, options.cost_model)), last_use_(shader) {}

  SelectionResult run() {
    result_.program.lookup_tables = shader_.lookup_tables;
    result_.program.clamp_fragment_colours = shader_.clamp_to_unit_range;
    emit_block(shader_.body, StencilCondition{});
    result_.program.texture_variable_count = variables_.count();
    return std::move(result_);
  }

 private:
  // ---- statements ----
  void emit_block(const std::vector<ir::Statement>& block, const StencilCondition& condition) {
    for (const ir::Statement& statement : block) {
      const RuleEmission emission(control_flow_emission, passes());  // rule_mutation.h
      int position = position_++;
      if (const auto* write = std::get_if<ir::FramebufferWrite>(&statement)) {
        emit_region(*write, condition);
      } else if (const auto* save = std::get_if<ir::SaveVariable>(&statement)) {
        // A variable no statement reads costs nothing (isl+ `v = e` keeps FB in one that may go unread).
        if (last_use_.of(save->variable) >= 0) {
          int texture_variable = variables_.acquire();
          user_variables_[save->variable] = texture_variable;
          passes().emplace_back(pass::CopyTexturePass{texture_variable, save->origin});
        }
      } else if (const auto* conditional = std::get_if<ir::Conditional>(&statement)) {
        unsigned bit = nesting_bit(condition, conditional->origin);
        evaluate_relation(conditional->relation, condition, bit, conditional->origin);
        emit_block(conditional->then_branch, condition.where_set(bit));
        if (!conditional->else_branch.empty()) emit_block(conditional->else_branch, condition.where_clear(bit));
      } else if (const auto* loop = std::get_if<ir::Loop>(&statement)) {
        unsigned bit = nesting_bit(condition, loop->origin);
        int start = static_cast<int>(passes().size());
        evaluate_relation(loop->relation, condition, bit, loop->origin);
        const StencilCondition inside = condition.where_set(bit);
        emit_block(loop->body, inside);
        pass::PassState counting;
        counting.stencil = test_only(inside);
        passes().emplace_back(pass::QueryPass{counting, start, loop->max_iterations, loop->origin});
      }
      release_dead_variables(position);
    }
  }

  unsigned nesting_bit(const StencilCondition& condition, const pass::SourceOrigin& origin) {
    const unsigned bit = select::nesting_bit(condition, origin, "gl12");
    result_.program.stencil_bits_used |= bit | coverage_stencil_bit;
    return bit;
  }

  // Sets `bit` where the relation holds (and `condition` does), clears it elsewhere: a clear, then one copy pass
  // per test (stencil_conditions.h relation_tests) that moves FB[channel] − value + ½ into alpha, alpha-tests it
  // against ½ and inverts the bit where the test passes. The shift keeps the alpha test's reference inside
  // [0, 1], where glAlphaFunc clamps it, for any value.
  void evaluate_relation(const ir::Relation& relation, const StencilCondition& condition, unsigned bit,
                         const pass::SourceOrigin& origin) {
    passes().emplace_back(pass::ClearPass{bit, origin});
    for (const RelationTest& test : relation_tests(fragment_relation(relation), condition, bit))
      passes().emplace_back(relation_pass(test, origin));
  }

  static pass::CopyPass relation_pass(const RelationTest& test, const pass::SourceOrigin& origin) {
    const pass::FragmentComparison& c = test.comparison;
    pass::ColourMatrix shift;
    shift.matrix = scene::Matrix4::identity();
    for (int row = 0; row < 4; ++row) shift.matrix[row][3] = row == c.channel ? 1 : 0;
    shift.bias = {0, 0, 0, 0.5 - (c.parameter_slot >= 0 ? 0 : c.value)};
    shift.bias_parameter_slot = c.parameter_slot;  // ½ − the parameter's value (pass.h ColourMatrix)
    pass::PassState state;
    state.mask = {false, false, false, false};
    state.alpha_test = {true, c.comparison, 0.5};
    state.stencil = test.stencil;
    return pass::CopyPass{shift, state, origin};
  }

  void release_user_variable(int variable) {
    auto found = user_variables_.find(variable);
    if (found == user_variables_.end()) return;
    variables_.release(found->second);
    user_variables_.erase(found);
  }

  void release_dead_variables(int position) {
    std::vector<int> dead;
    for (const auto& [variable, texture] : user_variables_)
      if (last_use_.of(variable) <= position) dead.push_back(variable);
    for (int variable : dead) release_user_variable(variable);
  }

  // ---- one framebuffer statement ----
  void emit_region(const ir::FramebufferWrite& write, const StencilCondition& condition) {
    SubjectTree tree;
    std::map<int, ir::NodeId> node_of;  // subject index → IR node
    tree.root = flatten_subject(shader_.expressions, write.tree, tree, &node_of);
    Labels labels = label_tree(machine_.table, tree);
    std::optional<Cover> cover = reduce_tree(machine_.table, tree, labels, gl12::fb);
    if (!cover) {
      throw SelectionError(write.origin, "this framebuffer expression has no gl12 passes: " +
                                             ir::format_tree(shader_.expressions, write.tree) +
                                             " (an operator gl12 cannot compute; isl+ may need another target)");
    }
    result_.explanation +=
        (write.origin.file.empty() ? std::string("?") : write.origin.file) + ":" + std::to_string(write.origin.line) +
        ": FB = " + ir::format_tree(shader_.expressions, write.tree) + "\n" + format_cover(machine_.table, *cover);
    region_ = {&tree, &node_of, &write.origin, &condition};
    // A dry run finds out whether the incoming framebuffer is read after the region has overwritten
    // it; if so, it is saved first and such reads restore it.
    incoming_saved_ = -1;
    size_t before = passes().size();
    holds_incoming_ = true;
    needs_saved_incoming_ = false;
    emit_fb(*cover);
    if (needs_saved_incoming_) {
      passes().resize(before);
      incoming_saved_ = variables_.acquire();
      passes().emplace_back(pass::CopyTexturePass{incoming_saved_, write.origin});
      holds_incoming_ = true;
      emit_fb(*cover);
      variables_.release(incoming_saved_);
      incoming_saved_ = -1;
    }
  }

  const ir::Node& node(const Cover& cover) const { return shader_.expressions[region_.node_of->at(cover.node)]; }
  const ir::Node& child(const Cover& cover, size_t i) const { return shader_.expressions[node(cover).operands.at(i)]; }

  const pass::SourceOrigin& origin_of(const ir::Node& n) const {
    return n.origin.line != 0 ? n.origin : *region_.origin;
  }

  pass::PassState geometry_state() const {
    pass::PassState state;
    state.depth = {true, pass::Comparison::equal, false};
    state.stencil = test_only(*region_.condition);
    return state;
  }

  pass::PassState copy_state() const {
    pass::PassState state;
    state.stencil = test_only(*region_.condition);
    return state;
  }

  void wrote_framebuffer() { holds_incoming_ = false; }

  // A geom cover → the fragment source that draws it, emitting first whatever its temporaries need.
  // `temporary` receives the texture variable to release after the consuming pass, or −1.
  pass::FragmentSource prepare_source(const Cover& cover, int& temporary) {
    const gl12::RuleAction& action = machine_.actions[static_cast<size_t>(cover.rule)];
    const ir::Node& n = node(cover);
    switch (action.action) {
      case Action::source_constant: return pass::ConstantColour{n.colour, -1};
      case Action::source_parameter: return pass::ConstantColour{{0, 0, 0, 1}, n.index};
      case Action::source_texture: return pass::TextureLookup{n.texture, n.matrix, n.colour};
      case Action::source_modulated_texture: {
        const ir::Node& first = child(cover, 0);
        const bool texture_first = first.kind == ir::Kind::Texture;
        return modulated_lookup(texture_first ? first : child(cover, 1), texture_first ? child(cover, 1) : first);
      }
      case Action::source_project: return pass::ProjectiveLookup{n.texture, n.matrix};
      case Action::source_environment: return pass::EnvironmentLookup{n.texture};
      case Action::source_ambient: return pass::Lighting{pass::LightingTerm::ambient, 0, n.lights};
      case Action::source_diffuse: return pass::Lighting{pass::LightingTerm::diffuse, 0, n.lights};
      case Action::source_specular: return pass::Lighting{pass::LightingTerm::specular, n.exponent, n.lights};
      case Action::source_variable: {
        auto found = user_variables_.find(n.index);
        MPSHADE_ASSERT(found != user_variables_.end(), "restore of a variable that holds no texture");
        return pass::RestoreVariable{found->second};
      }
      case Action::source_temporary: {
        // geom ← tex ← fb: compute the value in the framebuffer, save it, draw it back later.
        const Cover& saved = cover.operands.at(0);
        MPSHADE_ASSERT(machine_.actions[static_cast<size_t>(saved.rule)].action == Action::save_temporary,
                       "a temporary that is not a save");
        emit_fb(saved.operands.at(0));
        temporary = variables_.acquire();
        passes().emplace_back(pass::CopyTexturePass{temporary, origin_of(n)});
        return pass::RestoreVariable{temporary};
      }
      default:
        MPSHADE_UNREACHABLE("not a geometry-source rule: " +
                            machine_.table.rules[static_cast<size_t>(cover.rule)].name);
    }
  }

  // A texture lookup modulated by a constant (GL_MODULATE): one pass for texture · constant.
  static pass::FragmentSource modulated_lookup(const ir::Node& texture, const ir::Node& constant) {
    pass::Colour modulate;
    for (size_t c = 0; c < 4; ++c) modulate[c] = texture.colour[c] * constant.colour[c];
    return pass::TextureLookup{texture.texture, texture.matrix, modulate};
  }

  // An fb cover → passes that leave its value in the framebuffer.
  void emit_fb(const Cover& cover) {
    const RuleEmission emission(machine_.table.rules[static_cast<size_t>(cover.rule)].name, passes());
    const gl12::RuleAction& action = machine_.actions[static_cast<size_t>(cover.rule)];
    const ir::Node& n = node(cover);
    const pass::SourceOrigin& origin = origin_of(n);
    switch (action.action) {
      case Action::incoming:
        if (holds_incoming_) return;
        if (incoming_saved_ < 0) {
          needs_saved_incoming_ = true;
          return;
        }
        passes().emplace_back(pass::GeomPass{pass::RestoreVariable{incoming_saved_}, pass::Coverage::object_geometry,
                                             geometry_state(), origin});
        return;
      case Action::draw_replace: {
        int temporary = -1;
        pass::FragmentSource source = prepare_source(cover.operands.at(0), temporary);
        passes().emplace_back(pass::GeomPass{source, pass::Coverage::object_geometry, geometry_state(), origin});
        wrote_framebuffer();
        if (temporary >= 0) variables_.release(temporary);
        return;
      }
      case Action::draw_blend:
      case Action::draw_masked: {
        // Operands in pattern order: one fb and one geom. The geom's temporaries are computed first
        // (they use the framebuffer), then the fb operand, then the blended draw.
        size_t geom_index =
            machine_.table.rules[static_cast<size_t>(cover.operands.at(0).rule)].result == gl12::geom ? 0 : 1;
        int temporary = -1;
        pass::FragmentSource source = prepare_source(cover.operands.at(geom_index), temporary);
        emit_fb(cover.operands.at(1 - geom_index));
        pass::PassState state = geometry_state();
        if (action.action == Action::draw_blend) {
          state.blend = action.blend;
        } else {
          state.mask = {(n.mask & 1u) != 0, (n.mask & 2u) != 0, (n.mask & 4u) != 0, (n.mask & 8u) != 0};
        }
        passes().emplace_back(pass::GeomPass{source, pass::Coverage::object_geometry, state, origin});
        wrote_framebuffer();
        if (temporary >= 0) variables_.release(temporary);
        return;
      }
      case Action::draw_modulated_blend: {
        // Multiply(Multiply(fb, Texture), Constant) in any operand order: the fb operand, then one blend of
        // texture · constant.
        // The pattern's leaves are the Constant, the Texture and the fb operand; which operand of each Multiply
        // is which follows from the fb operand's node (a Texture or Constant can also be an fb value).
        const ir::NodeId framebuffer_operand = region_.node_of->at(cover.operands.at(0).node);
        const ir::NodeId outer_first = node(cover).operands.at(0), outer_second = node(cover).operands.at(1);
        const auto holds = [&](ir::NodeId tree, ir::NodeId wanted) {
          const ir::Node& n = shader_.expressions[tree];
          return n.kind == ir::Kind::Multiply && (n.operands.at(0) == wanted || n.operands.at(1) == wanted);
        };
        const bool inner_first = holds(outer_first, framebuffer_operand);
        const ir::Node& inner = shader_.expressions[inner_first ? outer_first : outer_second];
        const ir::Node& constant = shader_.expressions[inner_first ? outer_second : outer_first];
        const ir::Node& texture =
            shader_
                .expressions[inner.operands.at(0) == framebuffer_operand ? inner.operands.at(1) : inner.operands.at(0)];
        MPSHADE_ASSERT(texture.kind == ir::Kind::Texture && constant.kind == ir::Kind::Constant,
                       "modulated blend without its texture and constant");
        emit_fb(cover.operands.at(0));
        pass::PassState state = geometry_state();
        state.blend = action.blend;
        passes().emplace_back(
            pass::GeomPass{modulated_lookup(texture, constant), pass::Coverage::object_geometry, state, origin});
        wrote_framebuffer();
        return;
      }
      case Action::copy_lookup:
      case Action::copy_transform:
      case Action::copy_scale_bias:
      case Action::copy_clamp:
      case Action::copy_dependent_read: {
        emit_fb(cover.operands.at(0));
        pass::PixelOperation operation;
        if (action.action == Action::copy_lookup) operation = pass::ChannelLookup{n.index};
        if (action.action == Action::copy_transform) operation = pass::ColourMatrix{n.matrix, n.bias, -1};
        if (action.action == Action::copy_scale_bias) operation = pass::ScaleBias{n.colour, n.bias};
        if (action.action == Action::copy_clamp) operation = pass::ScaleBias{{1, 1, 1, 1}, {0, 0, 0, 0}};
        if (action.action == Action::copy_dependent_read) operation = pass::DependentRead{n.texture};
        passes().emplace_back(pass::CopyPass{operation, copy_state(), origin});
        wrote_framebuffer();
        return;
      }
      case Action::nothing: emit_fb(cover.operands.at(0)); return;
      default:
        MPSHADE_UNREACHABLE("not a framebuffer rule: " + machine_.table.rules[static_cast<size_t>(cover.rule)].name);
    }
  }

  std::vector<pass::Pass>& passes() { return result_.program.passes; }

  const ir::Shader& shader_;
  gl12::Gl12Machine machine_;
  LastUse last_use_;
  SelectionResult result_;
  TextureVariables variables_;
  std::map<int, int> user_variables_;  // IR variable → texture variable
  int position_ = 0;

  struct Region {
    const SubjectTree* tree = nullptr;
    const std::map<int, ir::NodeId>* node_of = nullptr;
    const pass::SourceOrigin* origin = nullptr;
    const StencilCondition* condition = nullptr;
  } region_;
  bool holds_incoming_ = true;
  bool needs_saved_incoming_ = false;
  int incoming_saved_ = -1;
};

}  // namespace

std::set<int> variables_worth_saving(const ir::Shader& shader, const SelectionOptions& options) {
  const RuleTable table = gl12_rule_table(options.precision, options.cost_model);
  ir::Expressions restore;
  ir::Node variable_leaf;
  variable_leaf.kind = ir::Kind::Variable;
  const ir::NodeId restored_variable = restore.add(variable_leaf);
  const double restore_cost = framebuffer_cost(table, restore, restored_variable);
  double save_cost = no_cover;
  for (const Rule& rule : table.rules)
    if (rule.result == gl12::tex && rule.pattern.is_nonterminal && rule.pattern.symbol == gl12::fb)
      save_cost = rule.cost;
  MPSHADE_ASSERT(save_cost < no_cover, "the gl12 table has no save rule");
  std::set<int> saved;
  for (size_t i = 0; i < shader.one_pass_variables.size(); ++i) {
    const ir::OnePassVariable& variable = shader.one_pass_variables[i];
    const double draw_cost = framebuffer_cost(table, shader.expressions, variable.value);
    const double uses = variable.uses;
    if (draw_cost + save_cost + uses * restore_cost < uses * draw_cost) saved.insert(static_cast<int>(i));
  }
  return saved;
}

SelectionResult select_gl12(const ir::Shader& shader, const SelectionOptions& options) {
  // isl+ math and division have no pass of their own: tables and arithmetic first, then the cover.
  const ir::Shader expressible = lower_math_through_tables(shader, options);
  return Emitter(expressible, options).run();
}

bool gl12_draws_in_one_pass(const ir::Expressions& expressions, ir::NodeId root) {
  SubjectTree tree;
  tree.root = flatten_subject(expressions, root, tree);
  return label_tree(one_pass_geom_rules(), tree).cost.at(static_cast<size_t>(tree.root)).at(gl12::geom) < no_cover;
}

}  // namespace mpshade::select

namespace mpshade::select {

namespace {

// gl12 as a Target: the functions above behind the interface every tool uses.
class Gl12Target final : public Target {
 public:
  std::string_view name() const override { return "gl12"; }
  std::string_view summary() const override {
    return "OpenGL 1.2 with the imaging subset: one operation a pass (blend, copy, colour matrix, lookup "
           "table), varying control flow in the stencil bits";
  }
  TargetCapabilities capabilities() const override { return {stencil_max_varying_nesting, false}; }
  bool draws_in_one_pass(const ir::Expressions& expressions, ir::NodeId root) const override {
    return gl12_draws_in_one_pass(expressions, root);
  }
  std::set<int> variables_worth_saving(const ir::Shader& shader, const SelectionOptions& options) const override {
    return select::variables_worth_saving(shader, options);
  }
  SelectionResult select(const ir::Shader& shader, const SelectionOptions& options) const override {
    return select_gl12(shader, options);
  }
};

}  // namespace

const Target& gl12_target() {
  static const Gl12Target target;
  return target;
}

}  // namespace mpshade::select
