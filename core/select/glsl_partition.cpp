// Counting a fragment program's resources and partitioning it under limits (glsl_partition.h).
#include "core/select/glsl_partition.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "core/select/selection.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

using pass::FragmentNode;
using pass::FragmentOperation;
using pass::FragmentProgram;
using pass::FragmentStatement;

// ---- Counting ---------------------------------------------------------------------------------------------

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

  void tree(int root) {
    std::vector<int> nodes;
    tree_nodes(program, root, nodes);
    for (int k : nodes) {
      const FragmentNode& node = program.nodes[static_cast<std::size_t>(k)];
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

// Which passes a partition makes: a pass starts before each statement marked in `break_before` (and before
// each statement with cuts, and after each save of a register kept in a texture); each node in `cuts` is
// evaluated in a pass of its own and saved to a texture variable, and read back where the tree used it.
struct Plan {
  std::vector<bool> break_before;
  std::set<int> cuts;
};

// Registers read and saved by a statement (nested statements included).
void statement_registers(const FragmentProgram& program, const FragmentStatement& statement, std::set<int>& reads,
                         std::set<int>& saves) {
  std::function<void(const std::vector<FragmentStatement>&)> block = [&](const auto& statements) {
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

class Partitioner {
 public:
  Partitioner(const FragmentProgram& program, const ProgramLimits& limits, const ResourceContext& context)
      : program_(program), limits_(limits), context_(context) {
    for (std::size_t i = 0; i < program.body.size(); ++i) {
      std::set<int> reads, saves;
      statement_registers(program, program.body[i], reads, saves);
      reads_.push_back(reads);
      saves_.push_back(saves);
      nested_saves_.push_back(std::holds_alternative<pass::FragmentSave>(program.body[i]) ? std::set<int>{} : saves);
    }
  }

  struct Emission {
    std::vector<pass::Pass> passes;
    std::vector<ProgramResources> resources;  // per ShaderPass, in order
    std::string first_exceeded;               // empty when every pass fits
    int texture_variables = 0;
    std::string description;
  };

  // The passes `plan` makes for the first `statement_count` statements, with the registers in `textured` kept
  // in texture variables.
  Emission emit(const Plan& plan, const std::set<int>& textured, std::size_t statement_count) const {
    Emission out;
    EmitState state{out, textured};
    std::vector<int> segment = segments(plan, textured);
    for (std::size_t i = 0; i < statement_count; ++i) {
      if (i > 0 && segment[i] != segment[i - 1]) end_pass(state);
      const FragmentStatement& statement = program_.body[i];
      const auto* assign = std::get_if<pass::FragmentAssign>(&statement);
      if (assign && has_cuts(plan, assign->node)) {
        emit_cut_statement(state, plan, *assign);
      } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement);
                 save && textured.count(save->variable)) {
        // The framebuffer holds the saved value once the open pass is written.
        end_pass(state);
        const int variable = state.register_variable(save->variable);
        out.passes.emplace_back(pass::CopyTexturePass{variable, save->origin});
        out.description += "  pass " + std::to_string(out.passes.size() - 1) + ": save FB into texture variable " +
                           std::to_string(variable) + " (register " + std::to_string(save->variable) +
                           ", read in a later pass; line " + std::to_string(save->origin.line) + ")\n";
      } else {
        state.open_pass();
        state.current.body.push_back(copy_statement(state, statement, {}, -1));
      }
    }
    end_pass(state);
    out.texture_variables = state.variables_used;
    return out;
  }

  // Which registers a plan needs in texture variables: those read in a later pass than the one that saved them,
  // found by growing the set until the passes it implies move no further read.
  std::set<int> textured_registers(const Plan& plan, std::set<int> textured = {}) const {
    for (;;) {
      std::vector<int> segment = segments(plan, textured);
      std::set<int> more = textured;
      std::map<int, int> last_save_segment;
      for (std::size_t i = 0; i < program_.body.size(); ++i) {
        for (int r : reads_[i]) {
          auto saved = last_save_segment.find(r);
          if (saved != last_save_segment.end() && saved->second != segment[i]) more.insert(r);
        }
        for (int r : saves_[i]) last_save_segment[r] = segment[i];
      }
      if (more == textured) return textured;
      textured = std::move(more);
    }
  }

  // The greedy partition (glsl_partition.h).
  PartitionedProgram greedy() const {
    std::set<int> textured;
    Plan plan;
    for (;;) {
      plan = greedy_plan(textured);
      std::set<int> needed = textured_registers(plan, textured);
      if (needed == textured) break;
      textured = std::move(needed);
    }
    Emission emission = emit(plan, textured, program_.body.size());
    MPSHADE_ASSERT(emission.first_exceeded.empty(),
                   "the greedy partition left a pass over the limits: " + emission.first_exceeded);
    check_saves_outside_control_flow(textured);
    PartitionedProgram result;
    result.passes = std::move(emission.passes);
    result.texture_variables = emission.texture_variables;
    result.cuts = static_cast<int>(plan.cuts.size());
    result.saved_registers.assign(textured.begin(), textured.end());
    result.description = std::move(emission.description);
    return result;
  }

  // The exhaustive search (optimal_pass_count).
  std::optional<int> optimal(int max_cut_candidates) const {
    for (const FragmentStatement& statement : program_.body)
      if (std::holds_alternative<pass::FragmentIf>(statement) || std::holds_alternative<pass::FragmentLoop>(statement))
        return std::nullopt;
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
      plan.break_before.assign(program_.body.size(), false);
      for (int c = 0; c < static_cast<int>(candidates.size()); ++c)
        if (mask >> c & 1u) plan.cuts.insert(candidates[static_cast<std::size_t>(c)]);
      for (int b = 0; b < boundaries; ++b)
        if (mask >> (candidates.size() + static_cast<std::size_t>(b)) & 1u)
          plan.break_before[static_cast<std::size_t>(b + 1)] = true;
      const std::set<int> textured = textured_registers(plan);
      Emission emission = emit(plan, textured, program_.body.size());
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
    std::string current_lines;
    int variables_used = 0;
    std::vector<int> free_variables;
    std::vector<int> release_after_pass;  // intermediates read by the open pass only
    std::map<int, int> register_variables;

    void open_pass() { open = true; }
    int new_variable() {
      if (!free_variables.empty()) {
        const int variable = free_variables.back();
        free_variables.pop_back();
        return variable;
      }
      return variables_used++;
    }
    int register_variable(int reg) {
      auto found = register_variables.find(reg);
      if (found != register_variables.end()) return found->second;
      return register_variables[reg] = new_variable();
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

  // The pass (segment) number of each statement: a new one before each marked statement, each statement with
  // cuts (its pieces end the open pass) and after each save of a register kept in a texture.
  std::vector<int> segments(const Plan& plan, const std::set<int>& textured) const {
    std::vector<int> segment(program_.body.size(), 0);
    int current = 0;
    for (std::size_t i = 0; i < program_.body.size(); ++i) {
      bool starts = i > 0 && i < plan.break_before.size() && plan.break_before[i];
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&program_.body[i]);
          assign && has_cuts(plan, assign->node))
        starts = starts || i > 0;
      if (i > 0)
        if (const auto* save = std::get_if<pass::FragmentSave>(&program_.body[i - 1]);
            save && textured.count(save->variable))
          starts = true;
      if (starts) ++current;
      segment[i] = current;
    }
    return segment;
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
    if (node.operation == FragmentOperation::variable && state.textured.count(node.index))
      return restore(state.register_variable(node.index));
    FragmentNode copy = node;
    for (int& operand : copy.operands)
      if (operand >= 0) operand = copy_tree(state, operand, cut_variables, framebuffer_variable);
    into.nodes.push_back(std::move(copy));
    return static_cast<int>(into.nodes.size() - 1);
  }

  FragmentStatement copy_statement(EmitState& state, const FragmentStatement& statement,
                                   const std::map<int, int>& cut_variables, int framebuffer_variable) const {
    auto block = [&](const std::vector<FragmentStatement>& statements) {
      std::vector<FragmentStatement> out;
      for (const FragmentStatement& s : statements) out.push_back(copy_statement(state, s, {}, -1));
      return out;
    };
    pass::SourceOrigin origin;
    std::visit([&](const auto& s) { origin = s.origin; }, statement);
    state.current_lines += (state.current_lines.empty() ? "" : ", ") + std::to_string(origin.line);
    if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement))
      return pass::FragmentAssign{copy_tree(state, assign->node, cut_variables, framebuffer_variable), assign->origin};
    if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) return *save;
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
    state.out.description += "  pass " + std::to_string(state.out.passes.size()) + ": fragment program of line" +
                             (lines.find(',') == std::string::npos ? " " : "s ") + lines + " (instructions " +
                             std::to_string(resources.instructions) + ", textures " +
                             std::to_string(resources.textures) + ", temporaries " +
                             std::to_string(resources.temporaries) + ")\n";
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

  Plan greedy_plan(const std::set<int>& textured) const {
    Plan plan;
    plan.break_before.assign(program_.body.size(), false);
    for (std::size_t i = 0; i < program_.body.size(); ++i) {
      if (emit(plan, textured, i + 1).first_exceeded.empty()) continue;
      if (i > 0 && !plan.break_before[i]) {
        plan.break_before[i] = true;
        if (emit(plan, textured, i + 1).first_exceeded.empty()) continue;
      }
      const FragmentStatement& statement = program_.body[i];
      const auto* assign = std::get_if<pass::FragmentAssign>(&statement);
      if (!assign) {
        pass::SourceOrigin origin;
        std::visit([&](const auto& s) { origin = s.origin; }, statement);
        const std::string exceeded = emit(plan, textured, i + 1).first_exceeded;
        throw SelectionError(origin,
                             std::string("target glsl: this varying ") +
                                 (std::holds_alternative<pass::FragmentLoop>(statement) ? "loop" : "conditional") +
                                 " needs, with its whole body, " + exceeded +
                                 "; a conditional or loop is not split across passes: shorten its body or "
                                 "raise --limits");
      }
      cut_tree(*assign, textured, plan.cuts);
      const std::string exceeded = emit(plan, textured, i + 1).first_exceeded;
      MPSHADE_ASSERT(exceeded.empty(), "a cut statement still over the limits: " + exceeded);
    }
    return plan;
  }

  void check_saves_outside_control_flow(const std::set<int>& textured) const {
    for (std::size_t i = 0; i < program_.body.size(); ++i)
      for (int r : nested_saves_[i])
        if (textured.count(r)) {
          pass::SourceOrigin origin;
          std::visit([&](const auto& s) { origin = s.origin; }, program_.body[i]);
          throw SelectionError(origin,
                               "target glsl: a variable set inside this varying conditional or loop is "
                               "read in a later pass of the partition, which cannot save it from inside "
                               "the branch: raise --limits");
        }
  }

  const FragmentProgram& program_;
  const ProgramLimits& limits_;
  const ResourceContext& context_;
  std::vector<std::set<int>> reads_, saves_, nested_saves_;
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
    case FragmentOperation::transform: return node.bias == pass::Colour{0, 0, 0, 0} ? 4 : 5;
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
