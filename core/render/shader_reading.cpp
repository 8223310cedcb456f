// Front end on a scene::ShaderSource (see shader_reading.h).
#include "core/render/shader_reading.h"

namespace mpshade::render {

lang::FrontEndResult read_shader(const scene::ShaderSource& source, lang::FrontEndOptions options) {
  if (!options.dialect && !source.dialect.empty()) options.dialect = lang::parse_dialect(source.dialect);
  if (source.text) return lang::parse_and_check_source(source.name, *source.text, options);
  return lang::parse_and_check(source.name, options);
}

std::string light_shader_as_surface_error(const std::string& source_name, const lang::ast::FunctionDef& shader) {
  return source_name + ": error: '" + shader.name + "' is a " + lang::ast::shader_kind_name(*shader.shader) +
         " shader where a surface shader belongs (give light shaders as lights: --light FILE, or a [light-shader] "
         "section of a test file)\n";
}

scene::LightKind light_kind_of(lang::ast::ShaderKind kind) {
  switch (kind) {
    case lang::ast::ShaderKind::ambientlight: return scene::LightKind::ambient;
    case lang::ast::ShaderKind::pointlight: return scene::LightKind::point;
    default: return scene::LightKind::distant;
  }
}

}  // namespace mpshade::render
