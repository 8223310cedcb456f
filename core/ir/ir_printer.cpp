// Names of the IR kinds and the IR's text form, generated from ir_nodes.def.
#include <cstdio>

#include "core/ir/ir.h"
#include "core/support/internal_error.h"

namespace mpshade::ir {

// clang-format off
const char* kind_name(Kind kind) {
  switch (kind) {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) case Kind::Name: return #Name;
#include "core/ir/ir_nodes.def"
  }
  MPSHADE_UNREACHABLE("ir::Kind");
}

int operand_count(Kind kind) {
  switch (kind) {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) case Kind::Name: return operands;
#include "core/ir/ir_nodes.def"
  }
  MPSHADE_UNREACHABLE("ir::Kind");
}

bool commutes(Kind kind) {
  switch (kind) {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) case Kind::Name: return commutes;
#include "core/ir/ir_nodes.def"
  }
  MPSHADE_UNREACHABLE("ir::Kind");
}

const char* kind_meaning(Kind kind) {
  switch (kind) {
#define MPSHADE_IR_NODE(Name, operands, commutes, meaning) case Kind::Name: return meaning;
#include "core/ir/ir_nodes.def"
  }
  MPSHADE_UNREACHABLE("ir::Kind");
}
// clang-format on

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string colour(const Colour& c) {
  return "(" + number(c[0]) + " " + number(c[1]) + " " + number(c[2]) + " " + number(c[3]) + ")";
}

std::string matrix(const scene::Matrix4& m) {
  if (m == scene::Matrix4::identity()) return "identity";
  std::string text = "[";
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column)
      text += (row + column > 0 ? (column == 0 ? "; " : " ") : "") + number(m[row][column]);
  return text + "]";
}

// A light selection as "lights [0 2] colour(1 1 1 1)"; every light at its own colour prints nothing.
std::string lights(const pass::LightSelection& selection) {
  std::string text;
  if (selection.lights) {
    text += "lights [";
    for (std::size_t i = 0; i < selection.lights->size(); ++i)
      text += (i > 0 ? " " : "") + std::to_string((*selection.lights)[i]);
    text += "]";
  }
  if (selection.colour) text += (text.empty() ? "" : " ") + std::string("colour") + colour(*selection.colour);
  return text;
}

std::string payload(const Node& n) {
  switch (n.kind) {
    case Kind::Constant: return colour(n.colour);
    case Kind::Parameter: return "slot " + std::to_string(n.index);
    case Kind::Texture:
      return "\"" + n.texture + "\" " + matrix(n.matrix) +
             (n.colour != Colour{1, 1, 1, 1} ? " modulate" + colour(n.colour) : "");
    case Kind::Project: return "\"" + n.texture + "\" " + matrix(n.matrix);
    case Kind::Environment:
    case Kind::DependentRead: return "\"" + n.texture + "\"";
    case Kind::Ambient:
    case Kind::Diffuse: return lights(n.lights);
    case Kind::Specular: return number(n.exponent) + (n.lights == pass::LightSelection{} ? "" : " " + lights(n.lights));
    case Kind::Variable: return "v" + std::to_string(n.index);
    case Kind::Lookup: return "table " + std::to_string(n.index);
    case Kind::Transform: return matrix(n.matrix) + " bias" + colour(n.bias);
    case Kind::ScaleBias: return "scale" + colour(n.colour) + " bias" + colour(n.bias);
    case Kind::Function: return n.function.name;
    case Kind::Masked: {
      std::string channels;
      for (int c = 0; c < 4; ++c)
        if (n.mask & (1u << c)) channels += "rgba"[c];
      return channels;
    }
    default: return "";
  }
}

std::string comparison_text(int channel, pass::Comparison comparison, double value, int parameter_slot) {
  static const char* const names[] = {"never", "<", "<=", "==", ">=", ">", "!=", "always"};
  std::string text = "FB[" + std::to_string(channel) + "] " + names[static_cast<int>(comparison)] + " ";
  text += parameter_slot >= 0 ? "parameter " + std::to_string(parameter_slot) : number(value);
  return text;
}

std::string relation(const Relation& r) {
  std::string text = comparison_text(r.channel, r.comparison, r.value, r.parameter_slot);
  for (const CombinedRelation& next : r.combined) {
    text.insert(0, "(");
    text += next.connective == Connective::all_of ? " && " : " || ";
    text += comparison_text(next.channel, next.comparison, next.value, next.parameter_slot);
    text += ")";
  }
  return text;
}

void format_block(const Shader& shader, const std::vector<Statement>& block, int depth, std::string& out) {
  std::string indent(static_cast<size_t>(depth) * 2, ' ');
  for (const Statement& statement : block) {
    if (const auto* write = std::get_if<FramebufferWrite>(&statement)) {
      out += indent + "FB = " + format_tree(shader.expressions, write->tree) + "\n";
    } else if (const auto* save = std::get_if<SaveVariable>(&statement)) {
      out += indent + "v" + std::to_string(save->variable) + " = FB\n";
    } else if (const auto* conditional = std::get_if<Conditional>(&statement)) {
      out += indent + "if (" + relation(conditional->relation) + ") {\n";
      format_block(shader, conditional->then_branch, depth + 1, out);
      if (!conditional->else_branch.empty()) {
        out += indent + "} else {\n";
        format_block(shader, conditional->else_branch, depth + 1, out);
      }
      out += indent + "}\n";
    } else if (const auto* loop = std::get_if<Loop>(&statement)) {
      out += indent + "while (" + relation(loop->relation) + ") {  // at most " + std::to_string(loop->max_iterations) +
             "\n";
      format_block(shader, loop->body, depth + 1, out);
      out += indent + "}\n";
    }
  }
}

}  // namespace

std::string format_tree(const Expressions& expressions, NodeId root) {
  const Node& n = expressions[root];
  std::string text = kind_name(n.kind);
  std::string data = payload(n);
  if (n.operands.empty()) return data.empty() ? text : text + "(" + data + ")";
  text += "(";
  for (size_t i = 0; i < n.operands.size(); ++i) text += (i > 0 ? ", " : "") + format_tree(expressions, n.operands[i]);
  if (!data.empty()) text += "; " + data;
  return text + ")";
}

std::string format_shader(const Shader& shader) {
  std::string out;
  format_block(shader, shader.body, 0, out);
  return out;
}

}  // namespace mpshade::ir
