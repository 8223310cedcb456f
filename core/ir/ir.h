// The IR: a shader as straight-line framebuffer computations (expression trees over the pass ISA's
// operators) and the varying control flow between them, after uniform folding and unrolling.
//
// Trees live in one arena (`Expressions`) and refer to their operands by index; every node is used
// once (trees, not DAGs: a value needed twice is either drawn again or saved in a variable, which is
// the compiler's choice, not the IR's). Statements are FB = tree, variable = FB, varying if/else on a
// relation FB[channel] op value, and varying while loops. core/select covers the trees with passes.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "core/pass/pass.h"
#include "core/scene/vector_math.h"

namespace mpshade::ir {

enum class Kind : unsigned char {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) Name,
#include "core/ir/ir_nodes.def"
};
inline constexpr Kind all_kinds[] = {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) Kind::Name,
#include "core/ir/ir_nodes.def"
};
inline constexpr int kind_count = static_cast<int>(sizeof(all_kinds) / sizeof(all_kinds[0]));

const char* kind_name(Kind kind);
int operand_count(Kind kind);
// Whether the kind's two operands may be swapped without changing its value (ir_nodes.def).
bool commutes(Kind kind);
const char* kind_meaning(Kind kind);

using Colour = pass::Colour;
using NodeId = int;

// A Function node's meaning: channel c of the result at operand value x (the fp64 semantics of the
// built-in, lang::evaluate_builtin, with its other arguments fixed), and the text that names it in
// dumps and table descriptions, e.g. "sqrt(x)" or "pow(x, 2.2)".
struct ChannelFunction {
  std::string name;
  std::function<double(int channel, double x)> at;
};

struct Node {
  Kind kind = Kind::Constant;
  std::vector<NodeId> operands;
  // Payload, by kind: Constant and Texture (modulation) use `colour`; Parameter, Variable and Lookup
  // use `index` (slot, variable, table); Texture, Project, Environment and DependentRead use `texture`;
  // Texture, Project and Transform use `matrix`; Transform and ScaleBias use `bias`, ScaleBias `colour`
  // as its scale; Specular uses `exponent`; Masked uses `mask` (bit 0 red … bit 3 alpha); Function uses
  // `function`; Ambient, Diffuse and Specular use `lights` (which lights, in what colour).
  Colour colour{1, 1, 1, 1};
  Colour bias{0, 0, 0, 0};
  scene::Matrix4 matrix = scene::Matrix4::identity();
  std::string texture;
  double exponent = 0;
  int index = 0;
  unsigned mask = 0xf;
  ChannelFunction function;
  pass::LightSelection lights;
  pass::SourceOrigin origin;  // the statement that introduced this node (ShaderBuilder stamps it)
};

struct Expressions {
  std::vector<Node> nodes;
  NodeId add(Node node) {
    nodes.push_back(std::move(node));
    return static_cast<NodeId>(nodes.size() - 1);
  }
  const Node& operator[](NodeId id) const { return nodes[static_cast<size_t>(id)]; }
  Node& operator[](NodeId id) { return nodes[static_cast<size_t>(id)]; }
};

// FB[channel] op value, with value a constant or (parameter_slot ≥ 0) a shader parameter: that hidden parameter's
// alpha then holds the value (each target makes its own form of it: gl12's relation pass shifts by ½ − it), then the
// `combined` relations (isl+ && and ||) applied left to right to the result so far: (a && b) || c is a,
// then && b, then || c. core/select keeps the result in one stencil bit, one pass per combined relation.
enum class Connective { all_of /* && */, any_of /* || */ };
struct CombinedRelation {
  Connective connective = Connective::all_of;
  int channel = 0;  // the fields of a single Relation, as there
  pass::Comparison comparison = pass::Comparison::greater;
  double value = 0;
  int parameter_slot = -1;
};
struct Relation {
  int channel = 0;
  pass::Comparison comparison = pass::Comparison::greater;
  double value = 0;
  int parameter_slot = -1;
  std::vector<CombinedRelation> combined = {};
};

struct FramebufferWrite {
  NodeId tree = 0;
  pass::SourceOrigin origin;
};
struct SaveVariable {
  int variable = 0;
  pass::SourceOrigin origin;
};
struct Conditional;
struct Loop;
using Statement = std::variant<FramebufferWrite, SaveVariable, Conditional, Loop>;

struct Conditional {
  Relation relation;
  std::vector<Statement> then_branch;
  std::vector<Statement> else_branch;
  pass::SourceOrigin origin;
};

struct Loop {
  Relation relation;  // the body runs at a pixel while the relation holds there
  std::vector<Statement> body;
  int max_iterations = 1000;
  pass::SourceOrigin origin;
};

// A `v = FB` whose value is one geometry pass, read `uses` times. The lowering draws such a value again at
// each read (the seed paper's rule) unless asked to save it (`saved`). `value` is the tree (in the shader's
// arena, used by no statement): a cost model weighs drawing it `uses` times against one draw, one save and
// `uses` restores (select::variables_worth_saving). A read inside a varying loop's body counts once.
struct OnePassVariable {
  std::string name;
  NodeId value = 0;
  int uses = 0;
  bool saved = false;
  pass::SourceOrigin origin;
};

// A target's answer to "can one pass draw the tree rooted at this node?" (select::gl12_draws_in_one_pass): the
// lowering asks it to decide whether `v = FB` redraws the value at each use or saves it in a texture.
using OnePassQuestion = std::function<bool(const Expressions& expressions, NodeId root)>;

struct Shader {
  Expressions expressions;
  std::vector<Statement> body;
  std::vector<pass::LookupTable> lookup_tables;
  std::vector<std::string> variable_names;  // index = Variable / SaveVariable number
  // Every one-pass `v = FB` in lowering order, saved or redrawn (ShaderBuilder's saved_one_pass_variables
  // numbers them so).
  std::vector<OnePassVariable> one_pass_variables;
  int hidden_parameter_count = 0;
  bool clamp_to_unit_range = false;  // isl (not isl+): varying values stay in [0, 1]
};

// The tree rooted at `root` as one line, e.g. "Add(Framebuffer, Texture(\"noise\" identity))".
std::string format_tree(const Expressions& expressions, NodeId root);
// The whole shader, one statement a line, nested blocks indented.
std::string format_shader(const Shader& shader);

}  // namespace mpshade::ir
