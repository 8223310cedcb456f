// Composition of framebuffer statements into trees, and the block structure of varying control flow.
#include "core/ir/shader_builder.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "core/support/internal_error.h"

namespace mpshade::ir {

ShaderBuilder::ShaderBuilder(bool clamp_to_unit_range, std::set<int> saved_one_pass_variables, OnePassQuestion one_pass)
    : one_pass_(std::move(one_pass)), saved_one_pass_variables_(std::move(saved_one_pass_variables)) {
  shader_.clamp_to_unit_range = clamp_to_unit_range;
  blocks_.emplace_back();
}

NodeId ShaderBuilder::leaf(Kind kind) {
  Node node;
  node.kind = kind;
  return shader_.expressions.add(std::move(node));
}

NodeId ShaderBuilder::constant(Colour value) {
  NodeId id = leaf(Kind::Constant);
  shader_.expressions[id].colour = value;
  return id;
}

NodeId ShaderBuilder::parameter(int slot) {
  NodeId id = leaf(Kind::Parameter);
  shader_.expressions[id].index = slot;
  return id;
}

NodeId ShaderBuilder::texture(const std::string& name, const scene::Matrix4& matrix) {
  NodeId id = leaf(Kind::Texture);
  shader_.expressions[id].texture = name;
  shader_.expressions[id].matrix = matrix;
  return id;
}

NodeId ShaderBuilder::project(const std::string& name, const scene::Matrix4& matrix) {
  NodeId id = leaf(Kind::Project);
  shader_.expressions[id].texture = name;
  shader_.expressions[id].matrix = matrix;
  return id;
}

NodeId ShaderBuilder::environment(const std::string& name) {
  NodeId id = leaf(Kind::Environment);
  shader_.expressions[id].texture = name;
  return id;
}

NodeId ShaderBuilder::ambient(const pass::LightSelection& lights) {
  NodeId id = leaf(Kind::Ambient);
  shader_.expressions[id].lights = lights;
  return id;
}

NodeId ShaderBuilder::diffuse(const pass::LightSelection& lights) {
  NodeId id = leaf(Kind::Diffuse);
  shader_.expressions[id].lights = lights;
  return id;
}

NodeId ShaderBuilder::specular(double exponent, const pass::LightSelection& lights) {
  NodeId id = leaf(Kind::Specular);
  shader_.expressions[id].exponent = exponent;
  shader_.expressions[id].lights = lights;
  return id;
}

NodeId ShaderBuilder::framebuffer() { return leaf(Kind::Framebuffer); }

NodeId ShaderBuilder::variable(const std::string& name) {
  if (auto site = one_pass_site_.find(name); site != one_pass_site_.end())
    ++shader_.one_pass_variables[static_cast<size_t>(site->second)].uses;
  if (auto found = redrawn_.find(name); found != redrawn_.end()) return copy_tree(found->second);
  auto found = saved_.find(name);
  MPSHADE_ASSERT(found != saved_.end(), "use of varying variable '" + name + "' before it was set");
  NodeId id = leaf(Kind::Variable);
  shader_.expressions[id].index = found->second;
  return id;
}

NodeId ShaderBuilder::binary(Kind kind, NodeId a, NodeId b) {
  Node node;
  node.kind = kind;
  node.operands = {a, b};
  return shader_.expressions.add(std::move(node));
}

NodeId ShaderBuilder::unary(Kind kind, NodeId a) {
  Node node;
  node.kind = kind;
  node.operands = {a};
  return shader_.expressions.add(std::move(node));
}

NodeId ShaderBuilder::clamped_in_isl(NodeId value) {
  return shader_.clamp_to_unit_range ? unary(Kind::Clamp, value) : value;
}

bool ShaderBuilder::is_uniform_constant(NodeId id, double value) const {
  const Node& node = shader_.expressions[id];
  if (node.kind != Kind::Constant) return false;
  for (double channel : node.colour)
    if (channel != value) return false;
  return true;
}

// Adding 0 and multiplying by 1 cost a pass and change nothing (x + 0 and x · 1 are x for every float,
// NaN and infinities included), so they are dropped — e.g. shipRockRot's `FB += .32*(1-cos(.08*frame))` at
// frame 0. isl's clamp goes too: every isl varying value is in [0, 1] already. Hidden parameters are not
// constants (their value changes without recompiling) and are kept.
NodeId ShaderBuilder::add(NodeId a, NodeId b) {
  if (is_uniform_constant(b, 0)) return a;
  if (is_uniform_constant(a, 0)) return b;
  return clamped_in_isl(binary(Kind::Add, a, b));
}

NodeId ShaderBuilder::subtract(NodeId a, NodeId b) {
  if (is_uniform_constant(b, 0)) return a;
  return clamped_in_isl(binary(Kind::Subtract, a, b));
}

NodeId ShaderBuilder::multiply(NodeId a, NodeId b) {
  if (is_uniform_constant(b, 1)) return a;
  if (is_uniform_constant(a, 1)) return b;
  return binary(Kind::Multiply, a, b);
}
NodeId ShaderBuilder::minimum(NodeId a, NodeId b) { return binary(Kind::Minimum, a, b); }
NodeId ShaderBuilder::maximum(NodeId a, NodeId b) { return binary(Kind::Maximum, a, b); }
NodeId ShaderBuilder::blend(NodeId a, NodeId v) { return binary(Kind::Blend, a, v); }
NodeId ShaderBuilder::over(NodeId a, NodeId v) { return binary(Kind::Over, a, v); }
NodeId ShaderBuilder::under(NodeId a, NodeId v) { return binary(Kind::Under, a, v); }

NodeId ShaderBuilder::masked(NodeId old_value, NodeId new_value, unsigned mask) {
  NodeId id = binary(Kind::Masked, old_value, new_value);
  shader_.expressions[id].mask = mask;
  return id;
}

NodeId ShaderBuilder::lookup(NodeId a, int table) {
  NodeId id = unary(Kind::Lookup, a);
  shader_.expressions[id].index = table;
  return id;
}

NodeId ShaderBuilder::transform(NodeId a, const scene::Matrix4& matrix, Colour bias) {
  NodeId id = unary(Kind::Transform, a);
  shader_.expressions[id].matrix = matrix;
  shader_.expressions[id].bias = bias;
  return id;
}

NodeId ShaderBuilder::scale_bias(NodeId a, Colour scale, Colour bias) {
  NodeId id = unary(Kind::ScaleBias, a);
  shader_.expressions[id].colour = scale;
  shader_.expressions[id].bias = bias;
  return id;
}

NodeId ShaderBuilder::dependent_read(NodeId a, const std::string& name) {
  NodeId id = unary(Kind::DependentRead, a);
  shader_.expressions[id].texture = name;
  return id;
}

NodeId ShaderBuilder::function(NodeId a, ChannelFunction f) {
  NodeId id = unary(Kind::Function, a);
  shader_.expressions[id].function = std::move(f);
  return id;
}

NodeId ShaderBuilder::divide(NodeId a, NodeId b) { return binary(Kind::Divide, a, b); }

int ShaderBuilder::add_lookup_table(pass::LookupTable table) {
  for (size_t i = 0; i < shader_.lookup_tables.size(); ++i)
    if (shader_.lookup_tables[i].function == table.function && shader_.lookup_tables[i].size == table.size)
      return static_cast<int>(i);
  shader_.lookup_tables.push_back(std::move(table));
  return static_cast<int>(shader_.lookup_tables.size() - 1);
}

int ShaderBuilder::add_hidden_parameter() { return shader_.hidden_parameter_count++; }

NodeId ShaderBuilder::import_tree(const Shader& from, NodeId root, Colour framebuffer_value,
                                  const std::vector<Colour>& parameter_values) {
  Node copy = from.expressions[root];
  switch (copy.kind) {
    case Kind::Framebuffer:
      copy.kind = Kind::Constant;
      copy.colour = framebuffer_value;
      break;
    case Kind::Parameter:
      MPSHADE_ASSERT(copy.index >= 0 && static_cast<std::size_t>(copy.index) < parameter_values.size(),
                     "imported hidden parameter without a value");
      copy.kind = Kind::Constant;
      copy.colour = parameter_values[static_cast<std::size_t>(copy.index)];
      copy.index = 0;
      break;
    case Kind::Lookup:
      copy.index = add_lookup_table(from.lookup_tables.at(static_cast<std::size_t>(copy.index)));
      break;
    default: MPSHADE_ASSERT(copy.kind != Kind::Variable, "imported tree reads a varying variable of its shader");
  }
  for (NodeId& operand : copy.operands) operand = import_tree(from, operand, framebuffer_value, parameter_values);
  return shader_.expressions.add(std::move(copy));
}

NodeId ShaderBuilder::copy_tree(NodeId root) {
  Node copy = shader_.expressions[root];
  for (NodeId& operand : copy.operands) operand = copy_tree(operand);
  return shader_.expressions.add(std::move(copy));
}

int ShaderBuilder::count_framebuffer_leaves(NodeId root) const {
  const Node& node = shader_.expressions[root];
  if (node.kind == Kind::Framebuffer) return 1;
  int count = 0;
  for (NodeId operand : node.operands) count += count_framebuffer_leaves(operand);
  return count;
}

int ShaderBuilder::tree_depth(NodeId root) const {
  // Iterative: a tree is as deep as the user wrote it, and the front end bounds one expression, not this.
  int deepest = 0;
  std::vector<std::pair<NodeId, int>> open = {{root, 1}};
  while (!open.empty()) {
    auto [id, depth] = open.back();
    open.pop_back();
    deepest = std::max(deepest, depth);
    for (NodeId operand : shader_.expressions[id].operands) open.emplace_back(operand, depth + 1);
  }
  return deepest;
}

void ShaderBuilder::replace_framebuffer_leaf(NodeId root, NodeId replacement) {
  Node& node = shader_.expressions[root];
  for (NodeId& operand : node.operands) {
    if (shader_.expressions[operand].kind == Kind::Framebuffer)
      operand = replacement;
    else
      replace_framebuffer_leaf(operand, replacement);
  }
}

bool ShaderBuilder::drawable_in_one_pass(NodeId root) const {
  if (one_pass_) return one_pass_(shader_.expressions, root);
  const Node& node = shader_.expressions[root];
  switch (node.kind) {
    case Kind::Constant:
    case Kind::Parameter:
    case Kind::Texture:
    case Kind::Project:
    case Kind::Environment:
    case Kind::Ambient:
    case Kind::Diffuse:
    case Kind::Specular:
    case Kind::Variable: return true;
    default: return false;
  }
}

std::vector<Statement>& ShaderBuilder::current_block() { return blocks_.back().statements; }

void ShaderBuilder::flush() {
  if (!pending_) return;
  current_block().emplace_back(FramebufferWrite{*pending_, pending_origin_});
  pending_.reset();
}

void ShaderBuilder::stamp_origin(NodeId root, const pass::SourceOrigin& origin) {
  Node& node = shader_.expressions[root];
  if (!node.origin.file.empty() || node.origin.line != 0) return;  // composed from an earlier statement
  node.origin = origin;
  for (NodeId operand : node.operands) stamp_origin(operand, origin);
}

void ShaderBuilder::assign_framebuffer(NodeId tree, const pass::SourceOrigin& origin) {
  // Each pass will name the statement that introduced its operator, even after composition.
  stamp_origin(tree, origin);
  int reads = count_framebuffer_leaves(tree);
  const int depth = tree_depth(tree);
  // Composing statement after statement (`repeat (5000) FB *= 0.999;`) would grow one tree as deep as the
  // program is long, and every later stage walks trees recursively. Past max_composed_tree_depth the pending
  // value is drawn first instead; composition saves passes only between a few neighbouring statements.
  if (pending_ && reads == 1 && depth + pending_depth_ > max_composed_tree_depth) flush();
  if (pending_ && reads == 1) {
    // Compose: the one read of FB is the pending tree itself.
    if (shader_.expressions[tree].kind == Kind::Framebuffer)
      tree = *pending_;
    else
      replace_framebuffer_leaf(tree, *pending_);
  } else if (pending_ && reads > 1) {
    flush();  // reading FB twice: draw it once, then read the framebuffer
  }
  // With no read of FB, the pending value is dead and simply replaced.
  if (shader_.expressions[tree].kind == Kind::Framebuffer) {
    if (!pending_) return;  // FB = FB
  }
  pending_ = tree;
  pending_origin_ = origin;
  pending_depth_ = tree_depth(tree);
}

void ShaderBuilder::save_framebuffer(const std::string& name, const pass::SourceOrigin& origin) {
  saved_.erase(name);
  redrawn_.erase(name);
  one_pass_site_.erase(name);
  if (pending_ && drawable_in_one_pass(*pending_)) {
    const int site = static_cast<int>(shader_.one_pass_variables.size());
    const NodeId value = copy_tree(*pending_);
    const bool saved = saved_one_pass_variables_.count(site) != 0;
    shader_.one_pass_variables.push_back({name, value, 0, saved, origin});
    one_pass_site_[name] = site;
    if (!saved) {
      redrawn_[name] = value;
      return;
    }
  }
  flush();
  int index = static_cast<int>(shader_.variable_names.size());
  shader_.variable_names.push_back(name);
  saved_[name] = index;
  current_block().emplace_back(SaveVariable{index, origin});
}

void ShaderBuilder::begin_if(const Relation& relation, const pass::SourceOrigin& origin) {
  flush();
  OpenBlock block;
  block.conditional = Conditional{relation, {}, {}, origin};
  blocks_.push_back(std::move(block));
}

void ShaderBuilder::begin_else() {
  flush();
  OpenBlock& block = blocks_.back();
  MPSHADE_ASSERT(block.conditional && !block.in_else, "else without an open if");
  block.conditional->then_branch = std::move(block.statements);
  block.statements.clear();
  block.in_else = true;
}

void ShaderBuilder::end_if() {
  flush();
  OpenBlock block = std::move(blocks_.back());
  blocks_.pop_back();
  MPSHADE_ASSERT(block.conditional.has_value(), "end of an if that was not begun");
  Conditional conditional = std::move(*block.conditional);
  (block.in_else ? conditional.else_branch : conditional.then_branch) = std::move(block.statements);
  current_block().emplace_back(std::move(conditional));
}

void ShaderBuilder::begin_while(const Relation& relation, int max_iterations, const pass::SourceOrigin& origin) {
  flush();
  OpenBlock block;
  block.loop = Loop{relation, {}, max_iterations, origin};
  blocks_.push_back(std::move(block));
}

void ShaderBuilder::end_while() {
  flush();
  OpenBlock block = std::move(blocks_.back());
  blocks_.pop_back();
  MPSHADE_ASSERT(block.loop.has_value(), "end of a while that was not begun");
  Loop loop = std::move(*block.loop);
  loop.body = std::move(block.statements);
  current_block().emplace_back(std::move(loop));
}

Shader ShaderBuilder::finish() {
  flush();
  MPSHADE_ASSERT(blocks_.size() == 1, "finish with an if or while still open");
  shader_.body = std::move(blocks_.back().statements);
  return std::move(shader_);
}

}  // namespace mpshade::ir
