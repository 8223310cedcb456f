// Counting a fragment program's resources and partitioning it under limits (glsl_partition.h).
#include "core/select/glsl_partition.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "core/select/selection.h"
#include "core/select/stencil_conditions.h"
#include "core/select/target.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

using pass::FragmentNode;
using pass::FragmentOperation;
using pass::FragmentProgram;
using pass::FragmentStatement;

// ---- Counting ---------------------------------------------------------------------------------------------

// Every column of `matrix` (an output channel) picks one input channel with coefficient 1.
bool moves_channels_only(const scene::Matrix4& matrix) {
  for (int column = 0; column < 4; ++column) {
    int ones = 0;
    for (int row = 0; row < 4; ++row) {
      if (matrix[row][column] == 1) {
        ++ones;
      } else if (matrix[row][column] != 0) {
        return false;
      }
    }
    if (ones != 1) return false;
  }
  return true;
}

int lights_summed(const pass::Lighting& lighting, const ResourceContext& context) {
  if (lighting.selection.lights) return static_cast<int>(lighting.selection.lights->size());
  return context.direct_lights.value_or(1);
}

// The texture unit a node reads, as a key ("image checker", "table 0", "variable 2"), or "" for none. Images are
// keyed by name: the generated program binds one unit per distinct texture (fragment_program_glsl.cpp).
std::string texture_unit_of(const FragmentNode& node) {
  if (node.operation == FragmentOperation::lookup) return "table " + std::to_string(node.index);
  if (node.operation == FragmentOperation::dependent_read) return "image " + node.texture;
  if (node.operation != FragmentOperation::source) return "";
  if (const auto* t = std::get_if<pass::TextureLookup>(&node.source)) return "image " + t->texture;
  if (const auto* p = std::get_if<pass::ProjectiveLookup>(&node.source)) return "image " + p->texture;
  if (const auto* e = std::get_if<pass::EnvironmentLookup>(&node.source)) return "image " + e->texture;
  if (const auto* r = std::get_if<pass::RestoreVariable>(&node.source))
    return "variable " + std::to_string(r->texture_variable);
  return "";
}

bool reads_framebuffer(const FragmentProgram& program, int k) {
  const FragmentNode& node = program.nodes.at(static_cast<std::size_t>(k));
  if (node.operation == FragmentOperation::framebuffer) return true;
  for (int operand : node.operands)
    if (operand >= 0 && reads_framebuffer(program, operand)) return true;
  return false;
}

// The registers a node needs to evaluate its tree (Sethi–Ullman): a constant is a program parameter and a
// register read is already held (0), any other leaf takes one, a unary operation reuses its operand's, and a
// binary one needs one more than its operands when they need the same.
int registers_needed(const FragmentProgram& program, int k) {
  const FragmentNode& node = program.nodes.at(static_cast<std::size_t>(k));
  if (node.operation == FragmentOperation::variable) return 0;
  if (node.operation == FragmentOperation::source && std::holds_alternative<pass::ConstantColour>(node.source))
    return 0;
  if (node.operands[0] < 0) return 1;
  const int a = registers_needed(program, node.operands[0]);
  if (node.operands[1] < 0) return std::max(1, a);
  const int b = registers_needed(program, node.operands[1]);
  return std::max(1, a == b ? a + 1 : std::max(a, b));
}

void tree_nodes(const FragmentProgram& program, int k, std::vector<int>& out) {
  const FragmentNode& node = program.nodes.at(static_cast<std::size_t>(k));
  for (int operand : node.operands)
    if (operand >= 0) tree_nodes(program, operand, out);
  out.push_back(k);
}

int relation_instructions(const pass::FragmentRelation& relation) {
  return 1 + static_cast<int>(relation.combined.size());
}

// Walks a program's statements in order for the counts: each statement gets a position (nested statements
// too); a register read inside a loop counts as read at the loop's end (it is live through every iteration).
struct ProgramWalk {
  ProgramWalk(const FragmentProgram& walked, const ResourceContext& counted) : program(walked), context(counted) {}
  const FragmentProgram& program;
  const ResourceContext& context;
  int instructions = 0;
  std::set<std::string> units;
  bool framebuffer_defined = false, reads_incoming_framebuffer = false;
  int position = 0;
  std::map<int, int> first_save;                    // register → position
  std::vector<std::pair<int, int>> register_reads;  // (register, position)
  struct Point {
    int position;
    int need;  // registers the statement itself needs (its tree, or FB)
  };
  std::vector<Point> points;

  std::set<int> restored;  // texture variables read so far: a second read of the same texel is the first's value

  void tree(int root) {
    std::vector<int> nodes;
    tree_nodes(program, root, nodes);
    for (int k : nodes) {
      const FragmentNode& node = program.nodes[static_cast<std::size_t>(k)];
      const auto* restore =
          node.operation == FragmentOperation::source ? std::get_if<pass::RestoreVariable>(&node.source) : nullptr;
      // A restore reads the variable at the fragment's own pixel, so every read of one variable in a pass is the
      // same TEX (as every read of the incoming framebuffer is its one read).
      if (!restore || restored.insert(restore->texture_variable).second)
        instructions += node_instructions(node, context);
      if (std::string unit = texture_unit_of(node); !unit.empty()) units.insert(unit);
      if (node.operation == FragmentOperation::variable) register_reads.emplace_back(node.index, position);
    }
  }
  void incoming_read() {
    if (!framebuffer_defined) reads_incoming_framebuffer = true;
  }
  void block(const std::vector<FragmentStatement>& statements) {
    for (const FragmentStatement& statement : statements) {
      const int here = position++;
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
        if (reads_framebuffer(program, assign->node)) incoming_read();
        tree(assign->node);
        points.push_back({here, registers_needed(program, assign->node)});
        framebuffer_defined = true;
      } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
        incoming_read();
        instructions += 1;  // MOV
        first_save.try_emplace(save->variable, here);
        points.push_back({here, 1});
      } else if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
        incoming_read();
        instructions += relation_instructions(branch->relation);
        // With an else branch, the incoming FB is kept for it while the then branch runs.
        points.push_back({here, branch->else_branch.empty() ? 1 : 2});
        const bool defined = framebuffer_defined;
        block(branch->then_branch);
        block(branch->else_branch);
        framebuffer_defined = defined;
      } else if (const auto* loop = std::get_if<pass::FragmentLoop>(&statement)) {
        incoming_read();
        instructions += relation_instructions(loop->relation);
        points.push_back({here, 1});
        const std::size_t reads_before = register_reads.size();
        const bool defined = framebuffer_defined;
        block(loop->body);
        framebuffer_defined = defined;
        for (std::size_t r = reads_before; r < register_reads.size(); ++r) register_reads[r].second = position - 1;
      }
    }
  }
};

// ---- Partitioning -----------------------------------------------------------------------------------------

using Block = std::vector<FragmentStatement>;

// Which passes a partition makes: a pass starts before each statement marked in `break_before` (and before
// each statement with cuts, and after each save of a register kept in a texture); each node in `cuts` is
// evaluated in a pass of its own and saved to a texture variable, and read back where the tree used it; each
// varying conditional or loop in `split` runs as passes of its own under a stencil bit (its relation sets the
// bit, each branch's statements are partitioned as a block of their own, a loop repeats while any pixel is in
// it), as gl12 runs every one.
struct Plan {
  std::map<const Block*, std::set<std::size_t>> break_before;
  std::set<int> cuts;
  std::set<const FragmentStatement*> split;

  bool breaks_before(const Block& block, std::size_t i) const {
    auto found = break_before.find(&block);
    return found != break_before.end() && found->second.count(i) > 0;
  }
};

// Registers read and saved by a statement (nested statements included).
void statement_registers(const FragmentProgram& program, const FragmentStatement& statement, std::set<int>& reads,
                         std::set<int>& saves) {
  std::function<void(const Block&)> block = [&](const auto& statements) {
    for (const FragmentStatement& s : statements) statement_registers(program, s, reads, saves);
  };
  if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
    std::vector<int> nodes;
    tree_nodes(program, assign->node, nodes);
    for (int k : nodes)
      if (program.nodes[static_cast<std::size_t>(k)].operation == FragmentOperation::variable)
        reads.insert(program.nodes[static_cast<std::size_t>(k)].index);
  } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
    saves.insert(save->variable);
  } else if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
    block(branch->then_branch);
    block(branch->else_branch);
  } else if (const auto* loop = std::get_if<pass::FragmentLoop>(&statement)) {
    block(loop->body);
  }
}

bool is_control_flow(const FragmentStatement& statement) {
  return std::holds_alternative<pass::FragmentIf>(statement) || std::holds_alternative<pass::FragmentLoop>(statement);
}

pass::SourceOrigin origin_of(const FragmentStatement& statement) {
  pass::SourceOrigin origin;
  std::visit([&](const auto& s) { origin = s.origin; }, statement);
  return origin;
}

std::string hex_bits(unsigned bits) {
  static constexpr char digits[] = "0123456789abcdef";
  return std::string("0x") + digits[(bits >> 4) & 0xf] + digits[bits & 0xf];
}

// What an emission did with registers, in program order, for finding the registers that must live in textures:
// a register held in a fragment program's variables lives for one pass only.
struct RegisterEvent {
  enum class Kind { save, read, loop_begin, loop_end } kind;
  int reg = -1;
  int pass_serial = -1;  // the pass (numbered as opened) the save or read is in
};

// The registers some read takes from a different pass than the save it reads (the last save before it in program
// order). A split loop's body is walked twice, its second iteration's passes counted as other passes: a register
// read before its save in the body reads the previous iteration's value, which the previous run of the pass held.
std::set<int> registers_read_across_passes(const std::vector<RegisterEvent>& log) {
  std::set<int> across;
  std::map<int, std::pair<int, int>> last_save;  // register → (pass serial, iteration)
  int iterations = 0;
  std::function<std::size_t(std::size_t, int)> walk = [&](std::size_t i, int iteration) {
    while (i < log.size()) {
      const RegisterEvent& event = log[i];
      if (event.kind == RegisterEvent::Kind::loop_end) return i + 1;
      if (event.kind == RegisterEvent::Kind::loop_begin) {
        const std::size_t after = walk(i + 1, iteration);
        walk(i + 1, ++iterations);
        i = after;
        continue;
      }
      const std::pair<int, int> here{event.pass_serial, iteration};
      if (event.kind == RegisterEvent::Kind::save) {
        last_save[event.reg] = here;
      } else if (auto saved = last_save.find(event.reg); saved != last_save.end() && saved->second != here) {
        across.insert(event.reg);
      }
      ++i;
    }
    return i;
  };
  walk(0, 0);
  return across;
}

class Partitioner {
 public:
  Partitioner(const FragmentProgram& program, const ProgramLimits& limits, const ResourceContext& context)
      : program_(program), limits_(limits), context_(context), target_name_(configured_target_name("glsl", limits)) {}

  struct Emission {
    std::vector<pass::Pass> passes;
    std::vector<ProgramResources> resources;  // per ShaderPass, in order
    std::string first_exceeded;               // empty when every pass fits
    int texture_variables = 0;
    unsigned stencil_bits_used = 0;
    std::vector<RegisterEvent> log;
    std::string description;
  };

  // The passes `plan` makes for the first `statement_count` statements of `block`, with the registers in
  // `textured` kept in texture variables; `depth` is the split nesting `block` is at (the stencil bits taken).
  Emission emit(const Plan& plan, const std::set<int>& textured, const Block& block, std::size_t statement_count,
                int depth = 0) const {
    Emission out;
    EmitState state{out, textured};
    state.condition.depth = depth;
    emit_block(state, plan, block, statement_count);
    end_pass(state);
    out.texture_variables = state.variables_used;
    return out;
  }
  Emission emit_all(const Plan& plan, const std::set<int>& textured) const {
    return emit(plan, textured, program_.body, program_.body.size());
  }

  // Which registers a plan needs in texture variables: those read in another pass than the one that saved them,
  // found by growing the set until the passes it implies move no further read.
  std::set<int> textured_registers(const Plan& plan, std::set<int> textured = {}) const {
    for (;;) {
      std::set<int> more = textured;
      for (int r : registers_read_across_passes(emit_all(plan, textured).log)) more.insert(r);
      if (more == textured) return textured;
      textured = std::move(more);
    }
  }

  // The greedy partition (glsl_partition.h): plan, find the registers that must live in textures and the
  // conditionals and loops that save one (a save inside a pass cannot reach a texture, so they are split too),
  // and plan again until neither grows.
  PartitionedProgram greedy() const {
    std::set<int> textured;
    std::set<const FragmentStatement*> forced_splits;
    Plan plan;
    for (;;) {
      plan = greedy_plan(textured, forced_splits);
      const std::set<int> needed = textured_registers(plan, textured);
      std::set<const FragmentStatement*> forced = forced_splits;
      control_flow_saving_textured(plan, needed, program_.body, forced);
      if (needed == textured && forced == forced_splits) break;
      textured = needed;
      forced_splits = std::move(forced);
    }
    Emission emission = emit_all(plan, textured);
    MPSHADE_ASSERT(emission.first_exceeded.empty(),
                   "the greedy partition left a pass over the limits: " + emission.first_exceeded);
    PartitionedProgram result;
    result.passes = std::move(emission.passes);
    result.texture_variables = emission.texture_variables;
    result.stencil_bits_used = emission.stencil_bits_used;
    result.cuts = static_cast<int>(plan.cuts.size());
    result.split_control_flow = static_cast<int>(plan.split.size());
    result.saved_registers.assign(textured.begin(), textured.end());
    result.description = std::move(emission.description);
    return result;
  }

  // The exhaustive search (optimal_pass_count).
  std::optional<int> optimal(int max_cut_candidates) const {
    for (const FragmentStatement& statement : program_.body)
      if (is_control_flow(statement)) return std::nullopt;
    std::vector<int> candidates;
    for (std::size_t i = 0; i < program_.body.size(); ++i)
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&program_.body[i])) {
        std::vector<int> nodes;
        tree_nodes(program_, assign->node, nodes);
        for (int k : nodes)
          if (k != assign->node && cuttable(k)) candidates.push_back(k);
      }
    const int boundaries = std::max(0, static_cast<int>(program_.body.size()) - 1);
    const int choices = static_cast<int>(candidates.size()) + boundaries;
    if (static_cast<int>(candidates.size()) > max_cut_candidates || choices > 16) return std::nullopt;
    std::optional<int> best;
    for (unsigned mask = 0; mask < (1u << choices); ++mask) {
      Plan plan;
      for (int c = 0; c < static_cast<int>(candidates.size()); ++c)
        if (mask >> c & 1u) plan.cuts.insert(candidates[static_cast<std::size_t>(c)]);
      for (int b = 0; b < boundaries; ++b)
        if (mask >> (candidates.size() + static_cast<std::size_t>(b)) & 1u)
          plan.break_before[&program_.body].insert(static_cast<std::size_t>(b + 1));
      const std::set<int> textured = textured_registers(plan);
      Emission emission = emit_all(plan, textured);
      if (!emission.first_exceeded.empty()) continue;
      const int passes = static_cast<int>(emission.passes.size());
      if (!best || passes < *best) best = passes;
    }
    return best;
  }

 private:
  struct EmitState {
    EmitState(Emission& into, const std::set<int>& kept_in_textures) : out(into), textured(kept_in_textures) {}
    Emission& out;
    const std::set<int>& textured;
    FragmentProgram current;
    bool open = false;
    int pass_serial = 0;
    std::string current_lines;
    int variables_used = 0;
    std::vector<int> free_variables;
    std::vector<int> release_after_pass;  // intermediates read by the open pass only
    std::map<int, int> register_variables;
    StencilCondition condition;  // the pixels the statements being emitted run at
    int split_loops = 0;         // split loops the statements being emitted are inside

    void open_pass() {
      if (!open) ++pass_serial;
      open = true;
    }
    int new_variable() {
      if (!free_variables.empty()) {
        const int variable = free_variables.back();
        free_variables.pop_back();
        return variable;
      }
      return variables_used++;
    }
    // A register's texture variable lives to the program's end. Inside a split loop it is a fresh one: a variable
    // an intermediate of the body had (and released) is written again by the body's next iteration.
    int register_variable(int reg) {
      auto found = register_variables.find(reg);
      if (found != register_variables.end()) return found->second;
      return register_variables[reg] = split_loops > 0 ? variables_used++ : new_variable();
    }
  };

  static bool has_cut_in(const Plan& plan, const FragmentProgram& program, int k) {
    if (plan.cuts.count(k)) return true;
    for (int operand : program.nodes[static_cast<std::size_t>(k)].operands)
      if (operand >= 0 && has_cut_in(plan, program, operand)) return true;
    return false;
  }
  bool has_cuts(const Plan& plan, int root) const { return has_cut_in(plan, program_, root); }

  // A node worth evaluating in a pass of its own: not a leaf a restore would cost as much as (a constant, a
  // register, FB), not the operand of a clamp (cutting the clamp itself is the same cut).
  bool cuttable(int k) const {
    const FragmentNode& node = program_.nodes[static_cast<std::size_t>(k)];
    if (node.operation == FragmentOperation::variable || node.operation == FragmentOperation::framebuffer) return false;
    if (node.operation == FragmentOperation::source && std::holds_alternative<pass::ConstantColour>(node.source))
      return false;
    for (const FragmentNode& user : program_.nodes)
      if (user.operation == FragmentOperation::clamp && user.operands[0] >= 0 &&
          &program_.nodes[static_cast<std::size_t>(user.operands[0])] == &node)
        return false;
    return true;
  }

  void emit_block(EmitState& state, const Plan& plan, const Block& block, std::size_t statement_count) const {
    for (std::size_t i = 0; i < statement_count; ++i) {
      if (plan.breaks_before(block, i)) end_pass(state);
      const FragmentStatement& statement = block[i];
      const auto* assign = std::get_if<pass::FragmentAssign>(&statement);
      const auto* save = std::get_if<pass::FragmentSave>(&statement);
      if (plan.split.count(&statement)) {
        emit_split(state, plan, statement);
      } else if (assign && has_cuts(plan, assign->node)) {
        emit_cut_statement(state, plan, *assign);
      } else if (save && state.textured.count(save->variable)) {
        // The framebuffer holds the saved value once the open pass is written; the statements after the save
        // open a new pass.
        end_pass(state);
        const int variable = state.register_variable(save->variable);
        state.out.passes.emplace_back(pass::CopyTexturePass{variable, save->origin});
        state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) +
                                 ": save FB into texture variable " + std::to_string(variable) + " (register " +
                                 std::to_string(save->variable) + ", read in a later pass; line " +
                                 std::to_string(save->origin.line) + ")\n";
      } else {
        state.open_pass();
        state.current.body.push_back(copy_statement(state, statement, {}, -1));
      }
    }
  }

  // A varying conditional or loop as passes of its own (Plan::split), its bit the next free one under the
  // stencil condition it runs at.
  void emit_split(EmitState& state, const Plan& plan, const FragmentStatement& statement) const {
    end_pass(state);
    const pass::SourceOrigin origin = origin_of(statement);
    const unsigned bit = nesting_bit(state.condition, origin, target_name_);
    state.out.stencil_bits_used |= bit | coverage_stencil_bit;
    const StencilCondition outside = state.condition;
    const std::string line = std::to_string(origin.line);
    if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
      emit_relation(state, branch->relation, bit, origin, "the varying conditional of line " + line);
      state.condition = outside.where_set(bit);
      emit_block(state, plan, branch->then_branch, branch->then_branch.size());
      end_pass(state);
      if (!branch->else_branch.empty()) {
        state.condition = outside.where_clear(bit);
        emit_block(state, plan, branch->else_branch, branch->else_branch.size());
        end_pass(state);
      }
    } else {
      const auto& loop = std::get<pass::FragmentLoop>(statement);
      const int start = static_cast<int>(state.out.passes.size());
      state.out.log.push_back({RegisterEvent::Kind::loop_begin});
      emit_relation(state, loop.relation, bit, origin, "the varying loop of line " + line);
      state.condition = outside.where_set(bit);
      ++state.split_loops;
      emit_block(state, plan, loop.body, loop.body.size());
      end_pass(state);
      --state.split_loops;
      pass::PassState counting;
      counting.stencil = test_only(state.condition);
      state.out.passes.emplace_back(pass::QueryPass{counting, start, loop.max_iterations, origin});
      state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) + ": back to pass " +
                               std::to_string(start) + " while a pixel has stencil bit " + hex_bits(bit) +
                               " (the loop of line " + line + ", at most " + std::to_string(loop.max_iterations) +
                               " times)\n";
      state.out.log.push_back({RegisterEvent::Kind::loop_end});
    }
    state.condition = outside;
  }

  // Clears `bit` and sets it where `relation` holds of FB, at the pixels of the state's condition: one pass per
  // test (stencil_conditions.h), each a fragment program that moves FB[channel] − value + ½ into alpha for the
  // alpha test against ½ (the shift keeps the reference inside [0, 1], where glAlphaFunc clamps it), writing no
  // colour and inverting the bit where the test passes.
  void emit_relation(EmitState& state, const pass::FragmentRelation& relation, unsigned bit,
                     const pass::SourceOrigin& origin, const std::string& what) const {
    state.out.passes.emplace_back(pass::ClearPass{bit, origin});
    state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) + ": clear stencil bit " +
                             hex_bits(bit) + " (" + what + ")\n";
    for (const RelationTest& test : relation_tests(relation, state.condition, bit)) {
      pass::ShaderPass shader{relation_program(test.comparison), {}, origin};
      shader.state.depth = {true, pass::Comparison::equal, false};
      shader.state.mask = {false, false, false, false};
      shader.state.alpha_test = {true, test.comparison.comparison, 0.5};
      shader.state.stencil = test.stencil;
      const ProgramResources resources = measure_program(shader.program, context_);
      MPSHADE_ASSERT(exceeded_limit(resources, limits_).empty(), "a relation's pass over the limits was split");
      state.out.resources.push_back(resources);
      state.out.passes.emplace_back(std::move(shader));
      state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) + ": stencil bit " +
                               hex_bits(bit) + " where its relation holds (" + what + "; instructions " +
                               std::to_string(resources.instructions) + ", textures " +
                               std::to_string(resources.textures) + ")\n";
    }
  }

  // FB.alpha = FB[channel] − value + ½ (the value a constant, or a hidden parameter's alpha).
  static FragmentProgram relation_program(const pass::FragmentComparison& comparison) {
    FragmentProgram program;
    auto add = [&](FragmentNode node) {
      program.nodes.push_back(std::move(node));
      return static_cast<int>(program.nodes.size() - 1);
    };
    FragmentNode framebuffer;
    framebuffer.operation = FragmentOperation::framebuffer;
    FragmentNode shift;
    shift.operation = FragmentOperation::transform;
    shift.operands = {add(std::move(framebuffer)), -1};
    for (int row = 0; row < 4; ++row) shift.matrix[row][3] = row == comparison.channel ? 1 : 0;
    shift.bias = {0, 0, 0, 0.5 - (comparison.parameter_slot >= 0 ? 0 : comparison.value)};
    int value = add(std::move(shift));
    if (comparison.parameter_slot >= 0) {
      FragmentNode parameter;
      parameter.source = pass::ConstantColour{{0, 0, 0, 0}, comparison.parameter_slot};
      FragmentNode minus;
      minus.operation = FragmentOperation::subtract;
      minus.operands = {value, add(std::move(parameter))};
      value = add(std::move(minus));
    }
    program.body.emplace_back(pass::FragmentAssign{value, {}});
    return program;
  }

  // Copies the tree at `k` into the open pass's program: cut nodes and registers kept in textures become
  // restores, and FB becomes a restore of `framebuffer_variable` when that is ≥ 0.
  int copy_tree(EmitState& state, int k, const std::map<int, int>& cut_variables, int framebuffer_variable) const {
    FragmentProgram& into = state.current;
    auto restore = [&](int variable) {
      FragmentNode leaf;
      leaf.source = pass::RestoreVariable{variable};
      into.nodes.push_back(std::move(leaf));
      return static_cast<int>(into.nodes.size() - 1);
    };
    if (auto cut = cut_variables.find(k); cut != cut_variables.end()) return restore(cut->second);
    const FragmentNode& node = program_.nodes[static_cast<std::size_t>(k)];
    if (node.operation == FragmentOperation::framebuffer && framebuffer_variable >= 0)
      return restore(framebuffer_variable);
    if (node.operation == FragmentOperation::variable) {
      if (state.textured.count(node.index)) return restore(state.register_variable(node.index));
      state.out.log.push_back({RegisterEvent::Kind::read, node.index, state.pass_serial});
    }
    FragmentNode copy = node;
    for (int& operand : copy.operands)
      if (operand >= 0) operand = copy_tree(state, operand, cut_variables, framebuffer_variable);
    into.nodes.push_back(std::move(copy));
    return static_cast<int>(into.nodes.size() - 1);
  }

  FragmentStatement copy_statement(EmitState& state, const FragmentStatement& statement,
                                   const std::map<int, int>& cut_variables, int framebuffer_variable) const {
    auto block = [&](const Block& statements) {
      Block out;
      for (const FragmentStatement& s : statements) out.push_back(copy_statement(state, s, {}, -1));
      return out;
    };
    const pass::SourceOrigin origin = origin_of(statement);
    state.current_lines += (state.current_lines.empty() ? "" : ", ") + std::to_string(origin.line);
    if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement))
      return pass::FragmentAssign{copy_tree(state, assign->node, cut_variables, framebuffer_variable), assign->origin};
    if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
      state.out.log.push_back({RegisterEvent::Kind::save, save->variable, state.pass_serial});
      return *save;
    }
    if (const auto* branch = std::get_if<pass::FragmentIf>(&statement))
      return pass::FragmentIf{branch->relation, block(branch->then_branch), block(branch->else_branch), branch->origin};
    const auto& loop = std::get<pass::FragmentLoop>(statement);
    return pass::FragmentLoop{loop.relation, block(loop.body), loop.max_iterations, loop.origin};
  }

  void end_pass(EmitState& state) const {
    if (!state.open) return;
    state.open = false;
    FragmentProgram finished = std::move(state.current);
    state.current = {};
    const std::string lines = std::move(state.current_lines);
    state.current_lines.clear();
    for (int variable : state.release_after_pass) state.free_variables.push_back(variable);
    state.release_after_pass.clear();
    if (finished.body.empty()) return;
    finished.registers = program_.registers;
    const ProgramResources resources = measure_program(finished, context_);
    const std::string exceeded = exceeded_limit(resources, limits_);
    if (!exceeded.empty() && state.out.first_exceeded.empty()) state.out.first_exceeded = exceeded;
    state.out.resources.push_back(resources);
    pass::ShaderPass shader{std::move(finished), {}, {}};
    std::visit([&](const auto& first) { shader.origin = first.origin; }, shader.program.body.front());
    shader.state.depth = {true, pass::Comparison::equal, false};
    std::string where;
    if (state.condition.depth > 0) {
      shader.state.stencil = test_only(state.condition);
      where = ", where the stencil is " + hex_bits(state.condition.reference & ~coverage_stencil_bit) + " under " +
              hex_bits(state.condition.mask & ~coverage_stencil_bit);
    }
    state.out.description += "  pass " + std::to_string(state.out.passes.size()) + ": fragment program of line" +
                             (lines.find(',') == std::string::npos ? " " : "s ") + lines + " (instructions " +
                             std::to_string(resources.instructions) + ", textures " +
                             std::to_string(resources.textures) + ", temporaries " +
                             std::to_string(resources.temporaries) + where + ")\n";
    state.out.passes.emplace_back(std::move(shader));
  }

  // A statement with cuts: its pieces (inner first) each in a pass of their own saved to a texture variable, then
  // the rest of the tree opens a pass that later statements may join. FB is saved first when more than the first
  // piece reads it (a piece's pass overwrites the framebuffer).
  void emit_cut_statement(EmitState& state, const Plan& plan, const pass::FragmentAssign& assign) const {
    end_pass(state);
    std::vector<int> nodes, pieces;
    tree_nodes(program_, assign.node, nodes);
    for (int k : nodes)
      if (plan.cuts.count(k)) pieces.push_back(k);
    // What reads FB outside the pieces nested in it: each piece, and the rest of the tree.
    auto part_reads_framebuffer = [&](int root) {
      std::function<bool(int)> walk = [&](int k) {
        if (k != root && plan.cuts.count(k)) return false;
        const FragmentNode& node = program_.nodes[static_cast<std::size_t>(k)];
        if (node.operation == FragmentOperation::framebuffer) return true;
        for (int operand : node.operands)
          if (operand >= 0 && walk(operand)) return true;
        return false;
      };
      return walk(root);
    };
    auto has_nested_cut = [&](int piece) {
      for (int operand : program_.nodes[static_cast<std::size_t>(piece)].operands)
        if (operand >= 0 && has_cut_in(plan, program_, operand)) return true;
      return false;
    };
    std::vector<int> readers;
    for (int piece : pieces)
      if (part_reads_framebuffer(piece)) readers.push_back(piece);
    const bool rest_reads = part_reads_framebuffer(assign.node);
    int framebuffer_variable = -1;
    if (rest_reads || readers.size() > 1 || (readers.size() == 1 && has_nested_cut(readers.front()))) {
      if (rest_reads || !readers.empty()) {
        framebuffer_variable = state.new_variable();
        state.out.passes.emplace_back(pass::CopyTexturePass{framebuffer_variable, assign.origin});
        state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) +
                                 ": save FB into texture variable " + std::to_string(framebuffer_variable) + " (line " +
                                 std::to_string(assign.origin.line) +
                                 " reads it after a piece overwrites the framebuffer)\n";
      }
    } else if (readers.size() == 1) {
      // The one piece that reads FB has no piece inside it: it runs first, while the framebuffer still holds FB.
      pieces.erase(std::find(pieces.begin(), pieces.end(), readers.front()));
      pieces.insert(pieces.begin(), readers.front());
    }
    std::map<int, int> cut_variables;
    for (int piece : pieces) {
      state.open_pass();
      state.current.body.push_back(
          pass::FragmentAssign{copy_tree(state, piece, cut_variables, framebuffer_variable), assign.origin});
      state.current_lines = std::to_string(assign.origin.line) + " (the cut " + operation_name(piece) + ")";
      end_pass(state);
      const int variable = state.new_variable();
      state.out.passes.emplace_back(pass::CopyTexturePass{variable, assign.origin});
      state.out.description += "  pass " + std::to_string(state.out.passes.size() - 1) +
                               ": save FB into texture variable " + std::to_string(variable) + " (the cut " +
                               operation_name(piece) + " of line " + std::to_string(assign.origin.line) + ")\n";
      cut_variables[piece] = variable;
    }
    state.open_pass();
    state.current.body.push_back(
        copy_statement(state, pass::FragmentStatement{assign}, cut_variables, framebuffer_variable));
    for (const auto& [k, variable] : cut_variables) state.release_after_pass.push_back(variable);
    if (framebuffer_variable >= 0) state.release_after_pass.push_back(framebuffer_variable);
  }

  std::string operation_name(int k) const {
    static constexpr const char* names[] = {
        "source", "framebuffer", "variable", "add",    "subtract",  "multiply",   "minimum", "maximum",       "blend",
        "over",   "under",       "masked",   "lookup", "transform", "scale_bias", "clamp",   "dependent_read"};
    const FragmentNode& node = program_.nodes[static_cast<std::size_t>(k)];
    if (node.operation == FragmentOperation::source) return source_name(node.source);
    std::string name = names[static_cast<int>(node.operation)];
    if (node.operation == FragmentOperation::clamp) {
      // isl's clamps nest (a clamped result clamped again); the operation under them is what the cut computes.
      int inner = node.operands[0];
      while (inner >= 0 && program_.nodes[static_cast<std::size_t>(inner)].operation == FragmentOperation::clamp)
        inner = program_.nodes[static_cast<std::size_t>(inner)].operands[0];
      if (inner >= 0) return "clamped " + operation_name(inner);
    }
    return "operation '" + name + "'";
  }

  std::string source_name(const pass::FragmentSource& source) const {
    if (std::holds_alternative<pass::TextureLookup>(source)) return "texture read";
    if (std::holds_alternative<pass::ProjectiveLookup>(source)) return "projective texture read";
    if (std::holds_alternative<pass::EnvironmentLookup>(source)) return "environment read";
    if (std::holds_alternative<pass::RestoreVariable>(source)) return "texture variable read";
    if (const auto* lighting = std::get_if<pass::Lighting>(&source)) {
      const int lights = lights_summed(*lighting, context_);
      const char* term = lighting->term == pass::LightingTerm::ambient   ? "ambient"
                         : lighting->term == pass::LightingTerm::diffuse ? "diffuse"
                                                                         : "specular";
      return std::string(term) + " term over " + std::to_string(lights) + (lights == 1 ? " light" : " lights");
    }
    return "constant";
  }

  // What the tree at `root` costs as a pass of its own with the nodes in `cuts` restored from textures.
  ProgramResources piece_resources(int root, const std::set<int>& cuts, const std::set<int>& textured) const {
    Emission unused;
    EmitState state{unused, textured};
    std::map<int, int> cut_variables;
    int variable = 1000000;  // distinct units, never emitted
    for (int k : cuts) cut_variables[k] = variable++;
    state.current.body.push_back(pass::FragmentAssign{copy_tree(state, root, cut_variables, -1), {}});
    state.current.registers = program_.registers;
    return measure_program(state.current, context_);
  }

  // RDS's bottom-up rule on one statement's tree: at each node (operands first) over the budget as a pass of its
  // own, its costliest operands are cut until it fits.
  void cut_tree(const pass::FragmentAssign& assign, const std::set<int>& textured, std::set<int>& cuts) const {
    std::vector<int> nodes;
    tree_nodes(program_, assign.node, nodes);
    for (int k : nodes) {
      if (exceeded_limit(piece_resources(k, cuts, textured), limits_).empty()) continue;
      std::vector<std::pair<ProgramResources, int>> operands;
      for (int operand : program_.nodes[static_cast<std::size_t>(k)].operands)
        if (operand >= 0 && !cuts.count(operand) && cuttable_operand(operand))
          operands.emplace_back(piece_resources(operand, cuts, textured), operand);
      std::sort(operands.begin(), operands.end(), [](const auto& a, const auto& b) {
        if (a.first.instructions != b.first.instructions) return a.first.instructions > b.first.instructions;
        return a.first.textures > b.first.textures;
      });
      // One cut where one suffices (the costliest such operand: it frees the most of the budget for what the
      // node's pass goes on to hold), else every operand.
      bool fitted = false;
      for (const auto& [resources, operand] : operands) {
        cuts.insert(operand);
        if (exceeded_limit(piece_resources(k, cuts, textured), limits_).empty()) {
          fitted = true;
          break;
        }
        cuts.erase(operand);
      }
      if (!fitted)
        for (const auto& [resources, operand] : operands) cuts.insert(operand);
      const std::string exceeded = exceeded_limit(piece_resources(k, cuts, textured), limits_);
      if (!exceeded.empty())
        throw SelectionError(assign.origin, "target glsl: the " + operation_name(k) + " needs" +
                                                (program_.nodes[static_cast<std::size_t>(k)].operands[0] >= 0
                                                     ? ", with its operands read from textures, "
                                                     : " ") +
                                                exceeded + ": one pass cannot compute it; raise --limits");
    }
  }
  // An operand whose cut can help: anything but a constant (a cut costs a texture read, a constant nothing).
  bool cuttable_operand(int k) const {
    const FragmentNode& node = program_.nodes[static_cast<std::size_t>(k)];
    return !(node.operation == FragmentOperation::source && std::holds_alternative<pass::ConstantColour>(node.source));
  }

  // Plans `program_`: statements packed into passes in order, a statement that does not fit a pass alone cut
  // (RDS's rule, cut_tree) or, a varying conditional or loop, split; `forced_splits` are split whatever they cost.
  Plan greedy_plan(const std::set<int>& textured, const std::set<const FragmentStatement*>& forced_splits) const {
    Plan plan;
    plan_block(plan, program_.body, textured, forced_splits, 0);
    return plan;
  }

  void plan_block(Plan& plan, const Block& block, const std::set<int>& textured,
                  const std::set<const FragmentStatement*>& forced_splits, int depth) const {
    auto fits = [&](std::size_t count) { return emit(plan, textured, block, count, depth).first_exceeded.empty(); };
    std::size_t pass_start = 0;  // the first statement of the block's open pass
    for (std::size_t i = 0; i < block.size(); ++i) {
      const FragmentStatement& statement = block[i];
      if (is_control_flow(statement) && forced_splits.count(&statement)) {
        split(plan, statement, textured, forced_splits, depth);
        pass_start = i + 1;
        continue;
      }
      if (fits(i + 1)) {
        if (const auto* save = std::get_if<pass::FragmentSave>(&statement); save && textured.count(save->variable))
          pass_start = i + 1;  // the pass ends at the save
        continue;
      }
      if (i > 0 && !plan.breaks_before(block, i)) {
        // The pass ends before statement i, or earlier where fewer of the registers it saved are read after it.
        const std::size_t at = pass_break(block, pass_start, i, textured);
        plan.break_before[&block].insert(at);
        if (fits(i + 1)) {
          pass_start = at;
          continue;
        }
        if (at != i) {
          plan.break_before[&block].erase(at);
          plan.break_before[&block].insert(i);
          if (fits(i + 1)) {
            pass_start = i;
            continue;
          }
        }
      }
      pass_start = i;
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
        cut_tree(*assign, textured, plan.cuts);
      } else if (is_control_flow(statement)) {
        split(plan, statement, textured, forced_splits, depth);
        pass_start = i + 1;
      } else {
        throw SelectionError(origin_of(statement), "target " + target_name_ + ": saving FB here needs, alone, " +
                                                       emit(plan, textured, block, i + 1, depth).first_exceeded +
                                                       ": raise --limits");
      }
      const std::string exceeded = emit(plan, textured, block, i + 1, depth).first_exceeded;
      MPSHADE_ASSERT(exceeded.empty(), "a cut or split statement still over the limits: " + exceeded);
    }
  }

  // Where a pass that opened at `pass_start` ends, given that statement `full` does not fit in it: the boundary
  // in (pass_start, full] that leaves the fewest registers saved in the pass and read after it (each would cost
  // a texture variable, a copy and a pass that ends at its save), the latest among those (it fills the pass). A
  // boundary right before a save moves the save into the next pass, which reads FB from the framebuffer: so
  // `FB = …; a = FB; … (a read later)` breaks before `a = FB` and keeps a in a register.
  std::size_t pass_break(const Block& block, std::size_t pass_start, std::size_t full,
                         const std::set<int>& textured) const {
    std::vector<std::set<int>> reads(block.size()), saves(block.size());
    for (std::size_t k = pass_start; k < block.size(); ++k) statement_registers(program_, block[k], reads[k], saves[k]);
    auto crossing = [&](std::size_t boundary) {
      std::set<int> saved, crossed;
      for (std::size_t k = pass_start; k < boundary; ++k)
        for (int r : saves[k])
          if (!textured.count(r)) saved.insert(r);
      for (std::size_t k = boundary; k < block.size(); ++k) {
        for (int r : reads[k])
          if (saved.count(r)) crossed.insert(r);
        for (int r : saves[k]) saved.erase(r);  // a later save supplies the reads after it
      }
      return crossed.size();
    };
    std::size_t best = full;
    std::size_t fewest = crossing(full);
    for (std::size_t boundary = full; boundary-- > pass_start + 1 && fewest > 0;)
      if (const std::size_t count = crossing(boundary); count < fewest) {
        fewest = count;
        best = boundary;
      }
    return best;
  }

  void split(Plan& plan, const FragmentStatement& statement, const std::set<int>& textured,
             const std::set<const FragmentStatement*>& forced_splits, int depth) const {
    const auto* branch = std::get_if<pass::FragmentIf>(&statement);
    const pass::FragmentRelation& relation =
        branch ? branch->relation : std::get<pass::FragmentLoop>(statement).relation;
    const pass::SourceOrigin origin = origin_of(statement);
    // Each of the relation's tests costs the same pass (relation_program): each must fit.
    for (const RelationTest& test : relation_tests(relation, {}, 1))
      if (const std::string exceeded =
              exceeded_limit(measure_program(relation_program(test.comparison), context_), limits_);
          !exceeded.empty())
        throw SelectionError(origin, "target " + target_name_ + ": the relation of the varying " +
                                         (branch ? "conditional" : "loop") + " of line " + std::to_string(origin.line) +
                                         ", as the pass that sets its stencil bit, needs " + exceeded +
                                         ": raise --limits");
    plan.split.insert(&statement);
    if (branch) {
      plan_block(plan, branch->then_branch, textured, forced_splits, depth + 1);
      plan_block(plan, branch->else_branch, textured, forced_splits, depth + 1);
    } else {
      plan_block(plan, std::get<pass::FragmentLoop>(statement).body, textured, forced_splits, depth + 1);
    }
  }

  // Adds to `forced` each varying conditional or loop that `plan` keeps inside one pass but that saves a register
  // kept in a texture: the save must be a pass of its own (CopyTexturePass), so the statement must be split.
  void control_flow_saving_textured(const Plan& plan, const std::set<int>& textured, const Block& block,
                                    std::set<const FragmentStatement*>& forced) const {
    for (const FragmentStatement& statement : block) {
      if (!is_control_flow(statement)) continue;
      if (plan.split.count(&statement)) {
        if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
          control_flow_saving_textured(plan, textured, branch->then_branch, forced);
          control_flow_saving_textured(plan, textured, branch->else_branch, forced);
        } else {
          control_flow_saving_textured(plan, textured, std::get<pass::FragmentLoop>(statement).body, forced);
        }
        continue;
      }
      std::set<int> reads, saves;
      statement_registers(program_, statement, reads, saves);
      for (int r : saves)
        if (textured.count(r)) forced.insert(&statement);
    }
  }

  const FragmentProgram& program_;
  const ProgramLimits& limits_;
  const ResourceContext& context_;
  const std::string target_name_;
};

// A lighting term over several lights that alone exceeds the instruction limit becomes the sum of its lights'
// terms (each a node the partition may put in a pass of its own), with alpha 1 as the term has it: the sum
// keeps its order ((l0 + l1) + l2, the generated program's loop order from 0), and under isl the clamp stays
// where it was, on the whole sum (each term is ≥ 0, so a partial sum stored and clamped by an rgba8 framebuffer
// clamps the same total: clamp(clamp(a) + b) = clamp(a + b) for a, b ≥ 0).
FragmentProgram split_lighting_terms(const FragmentProgram& program, const ProgramLimits& limits,
                                     const ResourceContext& context) {
  FragmentProgram split = program;
  if (limits.instructions == 0) return split;
  for (std::size_t k = 0; k < program.nodes.size(); ++k) {
    const FragmentNode& node = program.nodes[k];
    const auto* lighting =
        node.operation == FragmentOperation::source ? std::get_if<pass::Lighting>(&node.source) : nullptr;
    if (!lighting || lighting->term == pass::LightingTerm::ambient) continue;
    const int lights = lights_summed(*lighting, context);
    if (lights < 2 || node_instructions(node, context) <= limits.instructions) continue;
    auto append = [&](FragmentNode added) {
      split.nodes.push_back(std::move(added));
      return static_cast<int>(split.nodes.size() - 1);
    };
    int sum = -1;
    for (int i = 0; i < lights; ++i) {
      FragmentNode one = node;
      pass::Lighting term = *lighting;
      term.selection.lights = std::vector<int>{
          lighting->selection.lights ? lighting->selection.lights->at(static_cast<std::size_t>(i)) : i};
      one.source = term;
      const int added = append(std::move(one));
      if (sum < 0) {
        sum = added;
        continue;
      }
      FragmentNode add;
      add.operation = FragmentOperation::add;
      add.operands = {sum, added};
      sum = append(std::move(add));
    }
    FragmentNode unit_alpha;
    unit_alpha.source = pass::ConstantColour{{0, 0, 0, 1}, -1};
    FragmentNode masked;
    masked.operation = FragmentOperation::masked;
    masked.mask = 0x8;
    masked.operands = {sum, append(std::move(unit_alpha))};
    split.nodes[k] = std::move(masked);
  }
  return split;
}

}  // namespace

int node_instructions(const pass::FragmentNode& node, const ResourceContext& context) {
  switch (node.operation) {
    case FragmentOperation::source: {
      if (std::holds_alternative<pass::ConstantColour>(node.source)) return 0;
      if (const auto* t = std::get_if<pass::TextureLookup>(&node.source)) {
        const bool modulated = t->modulate != pass::Colour{1, 1, 1, 1};
        return (t->coordinate_matrix == scene::Matrix4::identity() ? 1 : 5) + (modulated ? 1 : 0);
      }
      if (std::holds_alternative<pass::ProjectiveLookup>(node.source)) return 5;
      if (std::holds_alternative<pass::EnvironmentLookup>(node.source)) return 10;
      if (std::holds_alternative<pass::RestoreVariable>(node.source)) return 1;
      const auto& lighting = std::get<pass::Lighting>(node.source);
      const int lights = lights_summed(lighting, context);
      switch (lighting.term) {
        case pass::LightingTerm::ambient: return 0;
        case pass::LightingTerm::diffuse: return 3 + 6 * lights;
        case pass::LightingTerm::specular: return 6 + 13 * lights;
      }
      MPSHADE_UNREACHABLE("LightingTerm");
    }
    case FragmentOperation::framebuffer:
    case FragmentOperation::variable:
    case FragmentOperation::clamp: return 0;
    case FragmentOperation::lookup: return 5;
    case FragmentOperation::transform:
      // A matrix that only moves channels is a swizzle of the operand: one MOV, or one ADD with the bias.
      if (moves_channels_only(node.matrix)) return 1;
      return node.bias == pass::Colour{0, 0, 0, 0} ? 4 : 5;
    default: return 1;
  }
}

ProgramResources measure_program(const pass::FragmentProgram& program, const ResourceContext& context) {
  ProgramWalk walk{program, context};
  walk.block(program.body);
  ProgramResources resources;
  resources.instructions = walk.instructions + (walk.reads_incoming_framebuffer ? 1 : 0);
  if (walk.reads_incoming_framebuffer) walk.units.insert("framebuffer");
  resources.textures = static_cast<int>(walk.units.size());
  std::map<int, int> last_read;
  for (const auto& [reg, position] : walk.register_reads) {
    auto [entry, added] = last_read.try_emplace(reg, position);
    entry->second = std::max(entry->second, position);
  }
  for (const ProgramWalk::Point& point : walk.points) {
    int live = 0;
    for (const auto& [reg, saved] : walk.first_save)
      if (saved < point.position && last_read.count(reg) && last_read[reg] >= point.position) ++live;
    resources.temporaries = std::max(resources.temporaries, live + point.need);
  }
  return resources;
}

std::string exceeded_limit(const ProgramResources& resources, const ProgramLimits& limits) {
  auto over = [](const char* name, int value, int limit) {
    return std::string(name) + "=" + std::to_string(value) + " over the limit " + name + "=" + std::to_string(limit);
  };
  if (limits.instructions > 0 && resources.instructions > limits.instructions)
    return over("instructions", resources.instructions, limits.instructions);
  if (limits.textures > 0 && resources.textures > limits.textures)
    return over("textures", resources.textures, limits.textures);
  if (limits.temporaries > 0 && resources.temporaries > limits.temporaries)
    return over("temporaries", resources.temporaries, limits.temporaries);
  return "";
}

PartitionedProgram partition_program(const pass::FragmentProgram& program, const ProgramLimits& limits,
                                     const ResourceContext& context) {
  const FragmentProgram split = split_lighting_terms(program, limits, context);
  return Partitioner(split, limits, context).greedy();
}

std::optional<int> optimal_pass_count(const pass::FragmentProgram& program, const ProgramLimits& limits,
                                      const ResourceContext& context, int max_cut_candidates) {
  const FragmentProgram split = split_lighting_terms(program, limits, context);
  return Partitioner(split, limits, context).optimal(max_cut_candidates);
}

}  // namespace mpshade::select
