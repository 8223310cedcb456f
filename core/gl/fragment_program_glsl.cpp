// The GLSL text of the executor's shading (fragment_program_glsl.h).
#include "core/gl/fragment_program_glsl.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>

#include "core/support/internal_error.h"

namespace mpshade::gl {

const char* const fragment_source_functions_glsl =
    R"(vec4 texture_read(sampler2D image, mat4 coordinate_matrix, vec4 modulate) {
  vec4 c = coordinate_matrix * vec4(v_texcoord, 0.0, 1.0);
  return texture(image, c.xy / c.w) * modulate;
}
vec4 projective_read(sampler2D image, mat4 projection_matrix) {
  vec4 c = projection_matrix * vec4(v_position, 1.0);
  return texture(image, c.xy / c.w);
}
// GL's sphere-map formula (OpenGL 4.5 compatibility profile 12.1.1) on the eye-space reflection vector.
vec4 environment_read(sampler2D image, mat4 world_to_view, bool orthographic) {
  vec3 eye_position = (world_to_view * vec4(v_position, 1.0)).xyz;
  vec3 u = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(eye_position);
  vec3 n = normalize(mat3(world_to_view) * normalize(v_normal));
  vec3 r = u - 2.0 * dot(n, u) * n;
  float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
  return texture(image, r.xy / m + 0.5);
}
)";

const char* const table_entry_function_glsl =
    R"(// GL colour-table indexing: index = clamp(c, 0, 1)·(size − 1), interpolated linearly between entries, which a
// bilinear read at texel coordinate index + 1/2 of a size × 1 table texture does exactly.
float table_entry(sampler2D table, float table_size, float c, int channel) {
  float index = clamp(c, 0.0, 1.0) * (table_size - 1.0);
  return texture(table, vec2((index + 0.5) / table_size, 0.5))[channel];
}
)";

// pow(0, e) is spelled out because GLSL leaves pow(0, 0) undefined while the reference (C's pow) gives 1. Each
// light's operations are those of the general form, in the same order, so the specialisation changes no result.
std::string lighting_function_glsl(const std::string& name, const std::string& prefix, bool specular,
                                   const std::vector<scene::Light>& lights, bool orthographic) {
  std::string source;
  const std::string count = std::to_string(lights.size());
  if (!lights.empty())
    source += "uniform vec3 " + prefix + "light_colour[" + count + "];\nuniform vec4 " + prefix + "light_vector[" +
              count + "];\n";
  if (specular) {
    source +=
        orthographic ? "uniform vec3 " + prefix + "to_viewer_orthographic;\n" : "uniform vec3 " + prefix + "eye;\n";
    source += "uniform float " + prefix + "exponent;\n";
  }
  source += "vec3 " + name + "() {\n  vec3 n = normalize(v_normal);\n";
  if (specular) {
    source += orthographic ? "  vec3 v = " + prefix + "to_viewer_orthographic;\n"
                           : "  vec3 v = normalize(" + prefix + "eye - v_position);\n";
    source += "  float e = " + prefix + "exponent;\n";
  }
  source += "  vec3 sum = vec3(0.0);\n";
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const std::string k = std::to_string(i);
    source += "  {\n    vec3 l = normalize(" + prefix + "light_vector[" + k + "].xyz" +
              (lights[i].kind == scene::LightKind::distant ? ");\n" : " - v_position);\n");
    source += "    float n_dot_l = dot(n, l);\n";
    source += specular ? "    if (n_dot_l > 0.0) { float x = max(0.0, dot(n, normalize(l + v)));\n"
                         "      sum += " +
                             prefix + "light_colour[" + k + "] * (x > 0.0 ? pow(x, e) : (e == 0.0 ? 1.0 : 0.0)); }\n"
                       : "    sum += " + prefix + "light_colour[" + k + "] * max(0.0, n_dot_l);\n";
    source += "  }\n";
  }
  return source + "  return sum;\n}\n";
}

namespace {

// An exact binary32 literal: 9 significant digits name every float; infinities and NaN have no literal.
std::string literal(double value) {
  const float f = static_cast<float>(value);
  if (std::isnan(f)) return "uintBitsToFloat(0x7fc00000u)";
  if (std::isinf(f)) return f > 0 ? "uintBitsToFloat(0x7f800000u)" : "uintBitsToFloat(0xff800000u)";
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(f));
  std::string result = text;
  if (result.find_first_of(".e") == std::string::npos) result += ".0";
  return result;
}

std::string vec4_literal(const pass::Colour& c) {
  return "vec4(" + literal(c[0]) + ", " + literal(c[1]) + ", " + literal(c[2]) + ", " + literal(c[3]) + ")";
}

// Row-major, row-vector matrices read column-major are GL's column-vector matrices (vector_math.h), as
// upload_matrix hands them to glUniformMatrix4fv.
std::string mat4_literal(const scene::Matrix4& m) {
  std::string text = "mat4(";
  for (int i = 0; i < 16; ++i) text += (i > 0 ? ", " : "") + literal(m[i / 4][i % 4]);
  return text + ")";
}

class Writer {
 public:
  Writer(const pass::FragmentProgram& program, const std::vector<pass::LookupTable>& tables,
         const std::vector<scene::Light>& scene_lights, const scene::Matrix4& world_to_view, bool orthographic)
      : program_(program),
        tables_(tables),
        scene_lights_(scene_lights),
        world_to_view_(world_to_view),
        orthographic_(orthographic) {}

  GeneratedFragmentProgram run() {
    std::string body = "  precise vec4 FB = texelFetch(framebuffer_copy, ivec2(gl_FragCoord.xy), 0);\n";
    for (int r = 0; r < program_.registers; ++r) body += "  precise vec4 r" + std::to_string(r) + " = vec4(0.0);\n";
    statements(program_.body, "  ", body);
    body += "  colour = FB;\n";

    std::string source =
        "#version 450 compatibility\nin vec3 v_position;\nin vec3 v_normal;\nin vec2 v_texcoord;\n"
        "out vec4 colour;\nuniform sampler2D framebuffer_copy;\n";
    for (std::size_t k = 0; k < result_.textures.size(); ++k)
      source += "uniform sampler2D image_" + std::to_string(k) + ";\n";
    for (std::size_t k = 0; k < result_.tables.size(); ++k)
      source += "uniform sampler2D table_" + std::to_string(k) + ";\n";
    for (std::size_t k = 0; k < result_.variables.size(); ++k)
      source += "uniform sampler2D variable_" + std::to_string(k) + ";\n";
    if (result_.hidden_parameters > 0)
      source += "uniform vec4 hidden[" + std::to_string(result_.hidden_parameters) + "];\n";
    source += fragment_source_functions_glsl;
    source += table_entry_function_glsl;
    for (std::size_t k = 0; k < result_.lighting.size(); ++k) {
      const pass::Lighting& term = result_.lighting[k];
      source += lighting_function_glsl("lighting_" + std::to_string(k), "lighting_" + std::to_string(k) + "_",
                                       term.term == pass::LightingTerm::specular,
                                       pass::selected_lights(term.term, term.selection, scene_lights_), orthographic_);
    }
    result_.source = source + "void main() {\n" + body + "}\n";
    return std::move(result_);
  }

 private:
  int texture_unit(const std::string& name) {
    for (std::size_t k = 0; k < result_.textures.size(); ++k)
      if (result_.textures[k] == name) return static_cast<int>(k);
    result_.textures.push_back(name);
    return static_cast<int>(result_.textures.size() - 1);
  }
  int table_unit(int table) {
    for (std::size_t k = 0; k < result_.tables.size(); ++k)
      if (result_.tables[k] == table) return static_cast<int>(k);
    result_.tables.push_back(table);
    return static_cast<int>(result_.tables.size() - 1);
  }
  int variable_unit(int variable) {
    for (std::size_t k = 0; k < result_.variables.size(); ++k)
      if (result_.variables[k] == variable) return static_cast<int>(k);
    result_.variables.push_back(variable);
    return static_cast<int>(result_.variables.size() - 1);
  }
  std::string hidden(int slot) {
    result_.hidden_parameters = std::max(result_.hidden_parameters, slot + 1);
    return "hidden[" + std::to_string(slot) + "]";
  }

  std::string source_expression(const pass::FragmentSource& source) {
    if (const auto* c = std::get_if<pass::ConstantColour>(&source))
      return c->parameter_slot >= 0 ? hidden(c->parameter_slot) : vec4_literal(c->value);
    if (const auto* t = std::get_if<pass::TextureLookup>(&source))
      return "texture_read(image_" + std::to_string(texture_unit(t->texture)) + ", " +
             mat4_literal(t->coordinate_matrix) + ", " + vec4_literal(t->modulate) + ")";
    if (const auto* p = std::get_if<pass::ProjectiveLookup>(&source))
      return "projective_read(image_" + std::to_string(texture_unit(p->texture)) + ", " +
             mat4_literal(p->projection_matrix) + ")";
    if (const auto* e = std::get_if<pass::EnvironmentLookup>(&source))
      return "environment_read(image_" + std::to_string(texture_unit(e->texture)) + ", " +
             mat4_literal(world_to_view_) + ", " + (orthographic_ ? "true" : "false") + ")";
    if (const auto* l = std::get_if<pass::Lighting>(&source)) {
      if (l->term == pass::LightingTerm::ambient) {
        // Ambient light does not vary over the surface: its sum is a constant, as the lighting passes draw it.
        pass::Colour sum{0, 0, 0, 1};
        for (const scene::Light& light : pass::selected_lights(l->term, l->selection, scene_lights_)) {
          sum[0] += light.colour.x * light.intensity;
          sum[1] += light.colour.y * light.intensity;
          sum[2] += light.colour.z * light.intensity;
        }
        return vec4_literal(sum);
      }
      result_.lighting.push_back(*l);
      return "vec4(lighting_" + std::to_string(result_.lighting.size() - 1) + "(), 1.0)";
    }
    // A value an earlier pass of a partitioned program saved (core/select/glsl_partition.h), read at this pixel
    // as a restore pass does.
    const auto& restore = std::get<pass::RestoreVariable>(source);
    return "texelFetch(variable_" + std::to_string(variable_unit(restore.texture_variable)) +
           ", ivec2(gl_FragCoord.xy), 0)";
  }

  // Declares nK for the tree rooted at `k`, its operands first, inside the statement that uses it (a node
  // reading FB or a register takes their value there).
  void emit(int k, const std::string& indent, std::string& out) {
    const pass::FragmentNode& node = program_.nodes.at(static_cast<std::size_t>(k));
    for (int operand : node.operands)
      if (operand >= 0) emit(operand, indent, out);
    const std::string a = node.operands[0] >= 0 ? "n" + std::to_string(node.operands[0]) : "";
    const std::string b = node.operands[1] >= 0 ? "n" + std::to_string(node.operands[1]) : "";
    std::string value;
    using pass::FragmentOperation;
    switch (node.operation) {
      case FragmentOperation::source: value = source_expression(node.source); break;
      case FragmentOperation::framebuffer: value = "FB"; break;
      case FragmentOperation::variable: value = "r" + std::to_string(node.index); break;
      case FragmentOperation::add: value = a + " + " + b; break;
      case FragmentOperation::subtract: value = a + " - " + b; break;
      case FragmentOperation::multiply: value = a + " * " + b; break;
      case FragmentOperation::minimum: value = "min(" + a + ", " + b + ")"; break;
      case FragmentOperation::maximum: value = "max(" + a + ", " + b + ")"; break;
      case FragmentOperation::blend: value = a + " * (vec4(1.0) - " + b + ") + " + b; break;
      case FragmentOperation::over: value = b + " * (1.0 - " + a + ".a) + " + a + " * " + a + ".a"; break;
      case FragmentOperation::under: value = a + " * (1.0 - " + b + ".a) + " + b + " * " + b + ".a"; break;
      case FragmentOperation::masked: {
        value = "vec4(";
        for (int c = 0; c < 4; ++c)
          value += std::string(c > 0 ? ", " : "") + ((node.mask >> c) & 1 ? b : a) + "." + "rgba"[c];
        value += ")";
        break;
      }
      case FragmentOperation::lookup: {
        const int unit = table_unit(node.index);
        const std::string table = "table_" + std::to_string(unit);
        const std::string size = literal(tables_.at(static_cast<std::size_t>(node.index)).size);
        value = "vec4(";
        for (int c = 0; c < 4; ++c)
          value += std::string(c > 0 ? ", " : "") + "table_entry(" + table + ", " + size + ", " + a + "." + "rgba"[c] +
                   ", " + std::to_string(c) + ")";
        value += ")";
        break;
      }
      // The pixel as a row vector times the matrix: GL's column-vector form of the same matrix times it.
      case FragmentOperation::transform:
        value = mat4_literal(node.matrix) + " * " + a + " + " + vec4_literal(node.bias);
        break;
      case FragmentOperation::scale_bias:
        value = a + " * " + vec4_literal(node.colour) + " + " + vec4_literal(node.bias);
        break;
      case FragmentOperation::clamp: value = "clamp(" + a + ", 0.0, 1.0)"; break;
      case FragmentOperation::dependent_read:
        value = "texture(image_" + std::to_string(texture_unit(node.texture)) + ", " + a + ".rg)";
        break;
    }
    // `precise`: GLSL otherwise lets the compiler reassociate and fuse (Mesa folds (t + 1e8) − 1e8 into t, and
    // may contract a·b + c into one rounding), and the program must round each operation as the IR says.
    out += indent + "precise vec4 n" + std::to_string(k) + " = " + value + ";\n";
  }

  std::string comparison(const pass::FragmentComparison& c) {
    const char* op = nullptr;
    switch (c.comparison) {
      case pass::Comparison::never: return "false";
      case pass::Comparison::always: return "true";
      case pass::Comparison::less: op = " < "; break;
      case pass::Comparison::less_equal: op = " <= "; break;
      case pass::Comparison::equal: op = " == "; break;
      case pass::Comparison::greater_equal: op = " >= "; break;
      case pass::Comparison::greater: op = " > "; break;
      case pass::Comparison::not_equal: op = " != "; break;
    }
    const std::string value = c.parameter_slot >= 0 ? hidden(c.parameter_slot) + ".a" : literal(c.value);
    return std::string("(FB.") + "rgba"[c.channel] + op + value + ")";
  }
  std::string relation(const pass::FragmentRelation& r) {
    std::string text = comparison(r.first);
    for (const auto& [all_of, more] : r.combined)
      text = "(" + text + (all_of ? " && " : " || ") + comparison(more) + ")";
    return text;
  }

  void statements(const std::vector<pass::FragmentStatement>& block, const std::string& indent, std::string& out) {
    for (const pass::FragmentStatement& statement : block) {
      if (const auto* assign = std::get_if<pass::FragmentAssign>(&statement)) {
        out += indent + "{\n";
        emit(assign->node, indent + "  ", out);
        out += indent + "  FB = n" + std::to_string(assign->node) + ";\n" + indent + "}\n";
      } else if (const auto* save = std::get_if<pass::FragmentSave>(&statement)) {
        out += indent + "r" + std::to_string(save->variable) + " = FB;\n";
      } else if (const auto* branch = std::get_if<pass::FragmentIf>(&statement)) {
        out += indent + "if " + relation(branch->relation) + " {\n";
        statements(branch->then_branch, indent + "  ", out);
        if (!branch->else_branch.empty()) {
          out += indent + "} else {\n";
          statements(branch->else_branch, indent + "  ", out);
        }
        out += indent + "}\n";
      } else if (const auto* loop = std::get_if<pass::FragmentLoop>(&statement)) {
        const std::string counter = "i" + std::to_string(loops_++);
        out += indent + "for (int " + counter + " = 0; " + counter + " < " + std::to_string(loop->max_iterations) +
               " && " + relation(loop->relation) + "; ++" + counter + ") {\n";
        statements(loop->body, indent + "  ", out);
        out += indent + "}\n";
      }
    }
  }

  const pass::FragmentProgram& program_;
  const std::vector<pass::LookupTable>& tables_;
  const std::vector<scene::Light>& scene_lights_;
  const scene::Matrix4& world_to_view_;
  bool orthographic_;
  GeneratedFragmentProgram result_;
  int loops_ = 0;
};

}  // namespace

GeneratedFragmentProgram fragment_program_glsl(const pass::FragmentProgram& program,
                                               const std::vector<pass::LookupTable>& tables,
                                               const std::vector<scene::Light>& scene_lights,
                                               const scene::Matrix4& world_to_view, bool orthographic) {
  return Writer(program, tables, scene_lights, world_to_view, orthographic).run();
}

}  // namespace mpshade::gl
