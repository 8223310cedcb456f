// Builds IR shaders statement by statement, as the front end's lowering (and tests) walk a shader.
//
// Framebuffer statements compose into one tree until something needs the framebuffer's value in the
// framebuffer itself (a save, a relation, the end): `FB = texture("t"); FB *= 0.5;` becomes the single
// tree Multiply(Texture, Constant), which the selector covers with one pass. Composition stops where it
// would duplicate work: a statement that reads FB twice first materialises the pending tree. A value
// overwritten without being read is dropped. `v = FB` stores nothing when the value is drawable in one
// geometry pass — later uses of v draw it again (the seed paper: "a local variable that is one pass is
// not stored but re-drawn"); otherwise it saves the framebuffer into a texture variable. Each one-pass
// `v = FB` is recorded with its use count (Shader::one_pass_variables), so that a cost model under which a
// restore is much cheaper than the draw (a lighting pass) can have such a variable saved after all: the
// lowering runs again with those sites in `saved_one_pass_variables`.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/ir/ir.h"

namespace mpshade::ir {

// The deepest tree statement composition builds (ShaderBuilder::assign_framebuffer): deeper, the pending value
// is drawn first. Bounds the recursion of every stage that walks trees, whatever the program's length.
inline constexpr int max_composed_tree_depth = 200;

class ShaderBuilder {
 public:
  // clamp_to_unit_range: isl semantics (adds and subtracts are followed by a clamp to [0, 1]).
  // saved_one_pass_variables: indices of one-pass `v = FB` sites (in the order of save_framebuffer calls
  // that find a one-pass value) to save in a texture variable rather than redraw.
  // one_pass: the target's answer to whether one pass draws a tree (lower_ast.h); empty: leaves only.
  explicit ShaderBuilder(bool clamp_to_unit_range, std::set<int> saved_one_pass_variables = {},
                         OnePassQuestion one_pass = {});

  // ---- leaves ----
  NodeId constant(Colour value);
  NodeId parameter(int slot);
  NodeId texture(const std::string& name, const scene::Matrix4& matrix = scene::Matrix4::identity());
  NodeId project(const std::string& name, const scene::Matrix4& matrix);
  NodeId environment(const std::string& name);
  // The lighting terms; `lights` picks the lights and their colour (default: every light, own colour).
  NodeId ambient(const pass::LightSelection& lights = {});
  NodeId diffuse(const pass::LightSelection& lights = {});
  NodeId specular(double exponent, const pass::LightSelection& lights = {});
  // The current value of FB (whatever the statements so far have computed).
  NodeId framebuffer();
  // The value of a varying variable set by save_framebuffer.
  NodeId variable(const std::string& name);
  // A copy of tree `root` of another shader (a light shader's colour) in this one: its Framebuffer leaves
  // become the constant `framebuffer_value` (what FB held as that shader began), its hidden parameters the
  // constants `parameter_values` (their current values), its lookup tables tables of this shader. The
  // tree must read no varying variable.
  NodeId import_tree(const Shader& from, NodeId root, Colour framebuffer_value,
                     const std::vector<Colour>& parameter_values);

  // ---- operators (operands are consumed: each node is used once) ----
  NodeId add(NodeId a, NodeId b);
  NodeId subtract(NodeId a, NodeId b);
  NodeId multiply(NodeId a, NodeId b);
  NodeId minimum(NodeId a, NodeId b);
  NodeId maximum(NodeId a, NodeId b);
  NodeId blend(NodeId framebuffer_value, NodeId v);
  NodeId over(NodeId framebuffer_value, NodeId v);
  NodeId under(NodeId framebuffer_value, NodeId v);
  NodeId masked(NodeId old_value, NodeId new_value, unsigned mask);
  NodeId lookup(NodeId a, int table);
  NodeId transform(NodeId a, const scene::Matrix4& matrix, Colour bias = {0, 0, 0, 0});
  NodeId scale_bias(NodeId a, Colour scale, Colour bias);
  NodeId dependent_read(NodeId a, const std::string& name);
  // isl+ math and division on varying values (core/select turns them into tables and arithmetic).
  NodeId function(NodeId a, ChannelFunction f);
  NodeId divide(NodeId a, NodeId b);

  // ---- tables and parameters ----
  // A lookup table; tables with the same function description and size are built once.
  int add_lookup_table(pass::LookupTable table);
  int add_hidden_parameter();

  // ---- statements ----
  void assign_framebuffer(NodeId tree, const pass::SourceOrigin& origin);
  void save_framebuffer(const std::string& name, const pass::SourceOrigin& origin);
  void begin_if(const Relation& relation, const pass::SourceOrigin& origin);
  void begin_else();
  void end_if();
  void begin_while(const Relation& relation, int max_iterations, const pass::SourceOrigin& origin);
  void end_while();

  Shader finish();

 private:
  NodeId leaf(Kind kind);
  NodeId binary(Kind kind, NodeId a, NodeId b);
  NodeId unary(Kind kind, NodeId a);
  // isl keeps varying values in [0, 1]: a Clamp after the operations that can leave it.
  NodeId clamped_in_isl(NodeId value);
  // A Constant node whose four channels all equal `value`.
  bool is_uniform_constant(NodeId id, double value) const;
  NodeId copy_tree(NodeId root);
  void stamp_origin(NodeId root, const pass::SourceOrigin& origin);
  int count_framebuffer_leaves(NodeId root) const;
  int tree_depth(NodeId root) const;
  void replace_framebuffer_leaf(NodeId root, NodeId replacement);
  bool drawable_in_one_pass(NodeId root) const;
  void flush();
  std::vector<Statement>& current_block();

  Shader shader_;
  OnePassQuestion one_pass_;
  std::optional<NodeId> pending_;  // FB's value not yet drawn, if any
  pass::SourceOrigin pending_origin_;
  int pending_depth_ = 0;                  // tree_depth(*pending_)
  std::map<std::string, NodeId> redrawn_;  // variables that are one pass: their tree, copied at each use
  std::map<std::string, int> saved_;       // variables saved in texture variables
  std::set<int> saved_one_pass_variables_;
  std::map<std::string, int> one_pass_site_;  // a variable's entry in Shader::one_pass_variables, if one pass
  // The open blocks: the shader body, then nested then/else/loop bodies.
  struct OpenBlock {
    std::vector<Statement> statements;
    std::optional<Conditional> conditional;  // set for an if whose then (or else) is being built
    bool in_else = false;
    std::optional<Loop> loop;
  };
  std::vector<OpenBlock> blocks_;
};

}  // namespace mpshade::ir
