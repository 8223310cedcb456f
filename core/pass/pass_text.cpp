// Prints pass lists in the golden-file text format and the pass-list file form (see pass_text.h).
#include "core/pass/pass_text.h"

#include <charconv>
#include <cstdio>

#include "core/support/internal_error.h"

namespace mpshade::pass {

const char* name(BlendEquation equation) {
  switch (equation) {
    case BlendEquation::add: return "add";
    case BlendEquation::subtract: return "subtract";
    case BlendEquation::reverse_subtract: return "reverse_subtract";
    case BlendEquation::min: return "min";
    case BlendEquation::max: return "max";
  }
  MPSHADE_UNREACHABLE("BlendEquation");
}

const char* name(BlendFactor factor) {
  switch (factor) {
    case BlendFactor::zero: return "zero";
    case BlendFactor::one: return "one";
    case BlendFactor::source_colour: return "src_colour";
    case BlendFactor::one_minus_source_colour: return "one_minus_src_colour";
    case BlendFactor::destination_colour: return "dst_colour";
    case BlendFactor::one_minus_destination_colour: return "one_minus_dst_colour";
    case BlendFactor::source_alpha: return "src_alpha";
    case BlendFactor::one_minus_source_alpha: return "one_minus_src_alpha";
    case BlendFactor::destination_alpha: return "dst_alpha";
    case BlendFactor::one_minus_destination_alpha: return "one_minus_dst_alpha";
  }
  MPSHADE_UNREACHABLE("BlendFactor");
}

const char* name(Comparison comparison) {
  switch (comparison) {
    case Comparison::never: return "never";
    case Comparison::less: return "less";
    case Comparison::less_equal: return "lequal";
    case Comparison::equal: return "equal";
    case Comparison::greater_equal: return "gequal";
    case Comparison::greater: return "greater";
    case Comparison::not_equal: return "notequal";
    case Comparison::always: return "always";
  }
  MPSHADE_UNREACHABLE("Comparison");
}

const char* name(StencilOperation operation) {
  switch (operation) {
    case StencilOperation::keep: return "keep";
    case StencilOperation::zero: return "zero";
    case StencilOperation::replace: return "replace";
    case StencilOperation::increment: return "incr";
    case StencilOperation::decrement: return "decr";
    case StencilOperation::invert: return "invert";
  }
  MPSHADE_UNREACHABLE("StencilOperation");
}

const char* name(FragmentOperation operation) {
  switch (operation) {
    case FragmentOperation::source: return "source";
    case FragmentOperation::framebuffer: return "framebuffer";
    case FragmentOperation::variable: return "register";
    case FragmentOperation::add: return "add";
    case FragmentOperation::subtract: return "subtract";
    case FragmentOperation::multiply: return "multiply";
    case FragmentOperation::minimum: return "min";
    case FragmentOperation::maximum: return "max";
    case FragmentOperation::blend: return "blend";
    case FragmentOperation::over: return "over";
    case FragmentOperation::under: return "under";
    case FragmentOperation::masked: return "masked";
    case FragmentOperation::lookup: return "lookup";
    case FragmentOperation::transform: return "transform";
    case FragmentOperation::scale_bias: return "scale_bias";
    case FragmentOperation::clamp: return "clamp";
    case FragmentOperation::dependent_read: return "dependent_read";
  }
  MPSHADE_UNREACHABLE("FragmentOperation");
}

const char* name(CombineFunction function) {
  switch (function) {
    case CombineFunction::replace: return "replace";
    case CombineFunction::modulate: return "modulate";
    case CombineFunction::add: return "add";
    case CombineFunction::add_signed: return "add_signed";
    case CombineFunction::interpolate: return "interpolate";
    case CombineFunction::subtract: return "subtract";
    case CombineFunction::dot3_rgb: return "dot3_rgb";
    case CombineFunction::dot3_rgba: return "dot3_rgba";
  }
  MPSHADE_UNREACHABLE("CombineFunction");
}

const char* name(CombineSource source) {
  switch (source) {
    case CombineSource::texture: return "texture";
    case CombineSource::constant: return "constant";
    case CombineSource::primary_colour: return "primary";
    case CombineSource::previous: return "previous";
  }
  MPSHADE_UNREACHABLE("CombineSource");
}

int argument_count(CombineFunction function) {
  switch (function) {
    case CombineFunction::replace: return 1;
    case CombineFunction::interpolate: return 3;
    default: return 2;
  }
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

namespace {

std::string hex(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%02x", value);
  return text;
}

std::string origin(const SourceOrigin& from) {
  if (from.file.empty()) return "  @compiler";
  return "  @" + from.file + ":" + std::to_string(from.line);
}

std::string argument_text(const CombineArgument& argument) {
  const std::string source = name(argument.source);
  switch (argument.operand) {
    case CombineOperand::colour: return source;
    case CombineOperand::one_minus_colour: return "1-" + source;
    case CombineOperand::alpha: return source + ".a";
    case CombineOperand::one_minus_alpha: return "1-" + source + ".a";
  }
  MPSHADE_UNREACHABLE("CombineOperand");
}

std::string coverage_text(Coverage coverage) { return coverage == Coverage::object_geometry ? "geometry" : "bbox"; }

// How numbers print: the listing's %.9g (stable, readable golden files), or in pass-list files the shortest
// decimal that reads back as the same binary64, so that a list read back is the very program compiled (a %.9g
// decimal of a double near a binary32 rounding boundary can round to the neighbouring float: not the same program).
enum class Numbers { listing, exact };

// The one writer of both forms: every production of the grammar, with its numbers printed as `numbers` says.
class Writer {
 public:
  explicit Writer(Numbers numbers) : numbers_(numbers) {}

  std::string number(double value) const {
    char text[40];
    if (numbers_ == Numbers::exact) {
      auto [end, error] = std::to_chars(text, text + sizeof text, value);
      MPSHADE_ASSERT(error == std::errc{}, "a double does not fit 40 characters");
      return std::string(text, end);
    }
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
  }

  std::string colour(const Colour& value) const {
    return "(" + number(value[0]) + " " + number(value[1]) + " " + number(value[2]) + " " + number(value[3]) + ")";
  }

  std::string matrix(const scene::Matrix4& m) const {
    if (m == scene::Matrix4::identity()) return "identity";
    std::string text = "[";
    for (int row = 0; row < 4; ++row) {
      if (row > 0) text += "; ";
      for (int column = 0; column < 4; ++column) text += (column > 0 ? " " : "") + number(m[row][column]);
    }
    return text + "]";
  }

  std::string constant(const ConstantColour& c) const {
    if (c.parameter_slot >= 0) return "constant(parameter " + std::to_string(c.parameter_slot) + ")";
    return "constant" + colour(c.value);
  }

  std::string source(const FragmentSource& from) const {
    if (const auto* c = std::get_if<ConstantColour>(&from)) return constant(*c);
    if (const auto* t = std::get_if<TextureLookup>(&from)) {
      std::string text = "texture(" + quoted(t->texture) + " " + matrix(t->coordinate_matrix);
      if (t->modulate != Colour{1, 1, 1, 1}) text += " modulate" + colour(t->modulate);
      return text + ")";
    }
    if (const auto* p = std::get_if<ProjectiveLookup>(&from))
      return "project(" + quoted(p->texture) + " " + matrix(p->projection_matrix) + ")";
    if (const auto* e = std::get_if<EnvironmentLookup>(&from)) return "environment(" + quoted(e->texture) + ")";
    if (const auto* l = std::get_if<Lighting>(&from)) return lighting(*l);
    return "variable(" + std::to_string(std::get<RestoreVariable>(from).texture_variable) + ")";
  }

  std::string lighting(const Lighting& l) const {
    std::string text;
    switch (l.term) {
      case LightingTerm::ambient: text = "ambient"; break;
      case LightingTerm::diffuse: text = "diffuse"; break;
      case LightingTerm::specular: text = "specular(" + number(l.specular_exponent) + ")"; break;
    }
    // Every light at its own colour prints as before; a selection names its lights and colour.
    if (l.selection.lights) {
      text += " lights=[";
      for (std::size_t i = 0; i < l.selection.lights->size(); ++i)
        text += (i > 0 ? " " : "") + std::to_string((*l.selection.lights)[i]);
      text += "]";
    }
    if (l.selection.colour) text += " light_colour" + colour(*l.selection.colour);
    return text;
  }

  std::string operation(const PixelOperation& operation) const {
    if (const auto* m = std::get_if<ColourMatrix>(&operation)) {
      if (m->bias_parameter_slot >= 0)
        return "matrix(" + matrix(m->matrix) + " bias" + colour(m->bias) + " minus(parameter " +
               std::to_string(m->bias_parameter_slot) + "))";
      return "matrix(" + matrix(m->matrix) + " bias" + colour(m->bias) + ")";
    }
    if (const auto* l = std::get_if<ChannelLookup>(&operation)) return "lookup(table " + std::to_string(l->table) + ")";
    if (const auto* d = std::get_if<DependentRead>(&operation)) return "dependent_read(" + quoted(d->texture) + ")";
    const auto& s = std::get<ScaleBias>(operation);
    return "scale_bias(scale" + colour(s.scale) + " bias" + colour(s.bias) + ")";
  }

  std::string node(const FragmentNode& node) const {
    std::string text = name(node.operation);
    switch (node.operation) {
      case FragmentOperation::source: return source(node.source);
      case FragmentOperation::framebuffer: return text;
      case FragmentOperation::variable: return text + "(" + std::to_string(node.index) + ")";
      default: break;
    }
    text += "(n" + std::to_string(node.operands[0]);
    if (node.operands[1] >= 0) text += ", n" + std::to_string(node.operands[1]);
    switch (node.operation) {
      case FragmentOperation::masked: text += " mask=" + hex(node.mask); break;
      case FragmentOperation::lookup: text += " table " + std::to_string(node.index); break;
      case FragmentOperation::transform: text += " " + matrix(node.matrix) + " bias" + colour(node.bias); break;
      case FragmentOperation::scale_bias: text += " scale" + colour(node.colour) + " bias" + colour(node.bias); break;
      case FragmentOperation::dependent_read: text += " " + quoted(node.texture); break;
      default: break;
    }
    return text + ")";
  }

  std::string comparison(const FragmentComparison& c) const {
    return std::string("FB[") + "rgba"[c.channel] + "] " + name(c.comparison) + " " +
           (c.parameter_slot >= 0 ? "parameter " + std::to_string(c.parameter_slot) : number(c.value));
  }

  std::string relation(const FragmentRelation& relation) const {
    std::string text = comparison(relation.first);
    for (const auto& [all_of, more] : relation.combined)
      text += std::string(all_of ? " && " : " || ") + comparison(more);
    return text;
  }

  // The program's statements, one a line, blocks indented by two more spaces.
  void statements(const std::vector<FragmentStatement>& block, const std::string& indent, std::string& text) const {
    for (const FragmentStatement& statement : block) {
      if (const auto* assign = std::get_if<FragmentAssign>(&statement)) {
        text += indent + "FB = n" + std::to_string(assign->node) + origin(assign->origin) + "\n";
      } else if (const auto* save = std::get_if<FragmentSave>(&statement)) {
        text += indent + "register(" + std::to_string(save->variable) + ") = FB" + origin(save->origin) + "\n";
      } else if (const auto* branch = std::get_if<FragmentIf>(&statement)) {
        text += indent + "if " + relation(branch->relation) + " {" + origin(branch->origin) + "\n";
        statements(branch->then_branch, indent + "  ", text);
        if (!branch->else_branch.empty()) {
          text += indent + "} else {\n";
          statements(branch->else_branch, indent + "  ", text);
        }
        text += indent + "}\n";
      } else if (const auto* loop = std::get_if<FragmentLoop>(&statement)) {
        text += indent + "while " + relation(loop->relation) +
                " max_iterations=" + std::to_string(loop->max_iterations) + " {" + origin(loop->origin) + "\n";
        statements(loop->body, indent + "  ", text);
        text += indent + "}\n";
      }
    }
  }

  // The arguments the function reads, the scales when not 1, the constant when an argument reads it, the texture.
  std::string stage(const CombinerStage& stage) const {
    std::string text = name(stage.function) + std::string("(");
    bool reads_constant = false;
    for (int k = 0; k < argument_count(stage.function); ++k) {
      const CombineArgument& argument = stage.arguments[static_cast<std::size_t>(k)];
      text += (k > 0 ? ", " : "") + argument_text(argument);
      reads_constant |= argument.source == CombineSource::constant;
    }
    text += ")";
    if (stage.rgb_scale != 1 || stage.alpha_scale != 1)
      text += " scale=" + std::to_string(stage.rgb_scale) + "," + std::to_string(stage.alpha_scale);
    if (reads_constant) text += " constant=" + constant(stage.constant);
    text += " texture=";
    if (const auto* lookup = std::get_if<TextureLookup>(&stage.texture)) return text + source(*lookup);
    if (const auto* projective = std::get_if<ProjectiveLookup>(&stage.texture)) return text + source(*projective);
    if (const auto* restore = std::get_if<RestoreVariable>(&stage.texture)) return text + source(*restore);
    return text + "none";
  }

  std::string state(const PassState& state) const {
    std::string text = "blend=";
    if (!state.blend.enabled) {
      text += "off";
    } else {
      text += name(state.blend.equation);
      if (state.blend.equation != BlendEquation::min && state.blend.equation != BlendEquation::max)
        text += std::string("(") + name(state.blend.source) + "," + name(state.blend.destination) + ")";
    }
    text += " mask=";
    text += state.mask.red ? 'r' : '-';
    text += state.mask.green ? 'g' : '-';
    text += state.mask.blue ? 'b' : '-';
    text += state.mask.alpha ? 'a' : '-';
    text += " stencil=";
    if (!state.stencil.enabled) {
      text += "off";
    } else {
      const Stencil& s = state.stencil;
      text += std::string(name(s.comparison)) + "(ref=" + hex(s.reference) + ",read=" + hex(s.read_mask) +
              ",write=" + hex(s.write_mask) + ";" + name(s.on_stencil_fail) + "," + name(s.on_depth_fail) + "," +
              name(s.on_pass) + ")";
    }
    text += " alpha=";
    text += state.alpha_test.enabled
                ? std::string(name(state.alpha_test.comparison)) + "(" + number(state.alpha_test.reference) + ")"
                : std::string("off");
    text += " depth=";
    if (!state.depth.enabled) {
      text += "off";
    } else {
      text += name(state.depth.comparison);
      if (state.depth.write) text += ",write";
    }
    return text;
  }

  std::string pass(const Pass& any) const {
    if (const auto* p = std::get_if<GeomPass>(&any))
      return "geom    cover=" + coverage_text(p->coverage) + " source=" + source(p->source) + " " + state(p->state) +
             origin(p->origin);
    if (const auto* p = std::get_if<CopyPass>(&any))
      return "copy    op=" + operation(p->operation) + " " + state(p->state) + origin(p->origin);
    if (const auto* p = std::get_if<CopyTexturePass>(&any))
      return "copytex variable=" + std::to_string(p->texture_variable) + origin(p->origin);
    if (const auto* p = std::get_if<QueryPass>(&any))
      return "query   " + state(p->state) + " jump=" + std::to_string(p->jump_to) +
             " max_iterations=" + std::to_string(p->max_iterations) + origin(p->origin);
    if (const auto* p = std::get_if<ClearPass>(&any))
      return "clear   stencil=" + hex(p->stencil_bits) + origin(p->origin);
    // The stages follow on lines of their own, indented, one a texture unit.
    if (const auto* p = std::get_if<CombinerPass>(&any)) {
      std::string text = "stages  cover=" + coverage_text(p->coverage) + " primary=" + constant(p->primary_colour) +
                         " " + state(p->state) + origin(p->origin);
      for (std::size_t k = 0; k < p->stages.size(); ++k)
        text += "\n      unit " + std::to_string(k) + ": " + stage(p->stages[k]);
      return text;
    }
    // The program follows on lines of its own, indented: each node `nK = …`, then the statements.
    const auto& p = std::get<ShaderPass>(any);
    std::string text = "shader  nodes=" + std::to_string(p.program.nodes.size()) +
                       " registers=" + std::to_string(p.program.registers) + " " + state(p.state) + origin(p.origin);
    for (std::size_t k = 0; k < p.program.nodes.size(); ++k)
      text += "\n      n" + std::to_string(k) + " = " + node(p.program.nodes[k]);
    std::string body;
    statements(p.program.body, "      ", body);
    if (!body.empty()) body.pop_back();
    return text + "\n" + body;
  }

 private:
  Numbers numbers_;
};

const char* const channel_names[4] = {"red", "green", "blue", "alpha"};

// Both forms: the golden form has neither entries nor parameter values.
std::string program_text(const PassProgram& program, const std::vector<Colour>* hidden_parameters) {
  const Writer writer(hidden_parameters ? Numbers::exact : Numbers::listing);
  std::string text = "# mpshade passes: " + std::to_string(program.passes.size()) + " passes, " +
                     std::to_string(program.texture_variable_count) + " texture variables, " +
                     std::to_string(program.lookup_tables.size()) + " lookup tables, stencil bits " +
                     hex(program.stencil_bits_used) + (program.clamp_fragment_colours ? ", clamped" : "") +
                     (program.tables_in_binary32 ? ", binary32 tables" : "") + "\n";
  for (size_t index = 0; index < program.lookup_tables.size(); ++index) {
    const LookupTable& table = program.lookup_tables[index];
    text += "table " + std::to_string(index) + " size=" + std::to_string(table.size) + " " + table.function + "\n";
    if (!hidden_parameters) continue;
    for (std::size_t channel = 0; channel < 4; ++channel) {
      text += std::string("  ") + channel_names[channel];
      for (double entry : table.entries[channel]) text += " " + writer.number(entry);
      text += "\n";
    }
  }
  if (hidden_parameters)
    for (std::size_t slot = 0; slot < hidden_parameters->size(); ++slot)
      text += "parameter " + std::to_string(slot) + " " + writer.colour((*hidden_parameters)[slot]) + "\n";
  for (size_t index = 0; index < program.passes.size(); ++index) {
    char label[32];
    std::snprintf(label, sizeof label, "%3zu ", index);
    text += label + writer.pass(program.passes[index]) + "\n";
  }
  return text;
}

}  // namespace

std::string format_pass_state(const PassState& state) { return Writer(Numbers::listing).state(state); }

std::string format_pass(const Pass& pass) { return Writer(Numbers::listing).pass(pass); }

std::string format_pass_program(const PassProgram& program) { return program_text(program, nullptr); }

std::string format_pass_list(const std::vector<RunnableProgram>& programs) {
  std::string text;
  for (const RunnableProgram& runnable : programs) text += program_text(runnable.program, &runnable.hidden_parameters);
  return text;
}

}  // namespace mpshade::pass
