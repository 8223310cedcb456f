// Read and place the shaders, take the surface samples, interpret (see reference_render.h).
#include "refrender/reference_render.h"

#include <optional>

#include "core/gl/gbuffer.h"
#include "core/render/shader_reading.h"
#include "core/support/resource_limits.h"
#include "refrender/surface_samples.h"

namespace mpshade::reference {

namespace {

// The front end on one source; nullopt after appending its errors to `messages`.
std::optional<lang::FrontEndResult> read(const scene::ShaderSource& source, const ReferenceSettings& settings,
                                         std::string& messages) {
  lang::FrontEndOptions options;
  if (!settings.dialect.empty()) options.dialect = lang::parse_dialect(settings.dialect);
  options.preprocess.include_directories = settings.include_directories;
  lang::FrontEndResult result = render::read_shader(source, options);
  messages += result.diagnostics->render_all();
  if (!result.ok()) return std::nullopt;
  if (!result.program->shader) {
    messages += source.name + ": error: defines no shader\n";
    return std::nullopt;
  }
  return result;
}

}  // namespace

std::variant<ReferenceRendering, ReferenceFailure> render_reference(const scene::SceneRequest& request,
                                                                    const ReferenceSettings& settings,
                                                                    const scene::TextureResolver& resolve_texture) {
  scene::Scene scene = request.scene;
  ReferenceRendering result;
  std::string& messages = result.messages;
  if (scene.objects.empty() || scene.objects.front().surface_shaders.empty())
    return ReferenceFailure{"error: no surface shader: nothing to render\n"};

  // Light shaders become lights of their shader's kind, numbered after the scene's own lights.
  std::vector<lang::FrontEndResult> light_programs;
  LightShaders light_shaders(scene.lights.size(), nullptr);
  for (const scene::LightShaderSpec& spec : request.light_shaders) {
    std::optional<lang::FrontEndResult> shader = read(spec.source, settings, messages);
    if (!shader) return ReferenceFailure{messages};
    const lang::ast::FunctionDef& definition = *shader->program->shader;
    if (!is_light_shader_program(*shader->program))
      return ReferenceFailure{messages + spec.source.name + ": error: '" + definition.name + "' is a " +
                              lang::ast::shader_kind_name(*definition.shader) +
                              " shader, not a light shader (ambientlight, distantlight or pointlight)\n"};
    scene.lights.push_back(scene::place_light_shader(spec, render::light_kind_of(*definition.shader)));
    light_programs.push_back(std::move(*shader));
  }
  for (const lang::FrontEndResult& program : light_programs) light_shaders.push_back(&*program.program);

  std::vector<lang::FrontEndResult> surfaces;
  for (const scene::ShaderSource& source : scene.objects.front().surface_shaders) {
    std::optional<lang::FrontEndResult> shader = read(source, settings, messages);
    if (!shader) return ReferenceFailure{messages};
    if (is_light_shader_program(*shader->program))
      return ReferenceFailure{messages + render::light_shader_as_surface_error(source.name, *shader->program->shader)};
    surfaces.push_back(std::move(*shader));
  }

  ObjectShaders object_shaders(1);
  gl::AttributeSet wanted;
  auto want = [&](const lang::TypedProgram& program) {
    gl::AttributeSet a = required_attributes(program);
    wanted.position |= a.position, wanted.normal |= a.normal, wanted.texcoord |= a.texcoord;
  };
  for (const lang::FrontEndResult& shader : surfaces) {
    object_shaders[0].push_back(&*shader.program);
    want(*shader.program);
  }
  for (const lang::FrontEndResult& light : light_programs) want(*light.program);

  // Per pixel: the binary32 G-buffer (52 bytes), the fp64 surface samples (68), the fp64 result (32) and the
  // image made of it (16), rounded up.
  const std::uint64_t pixels = static_cast<std::uint64_t>(scene.width) * static_cast<std::uint64_t>(scene.height);
  if (std::optional<std::string> problem = memory_estimate_problem(
          "the " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " reference image", pixels * 192))
    return ReferenceFailure{messages + "error: " + *problem + "\n"};
  try {
    SurfaceSamples samples =
        settings.ray_cast ? ray_cast_samples(scene) : widen_gbuffer(gl::rasterize_gbuffer(scene, wanted));
    result.rendering =
        interpret(scene, object_shaders, samples, resolve_texture, light_shaders, settings.after_statement);
  } catch (const InterpreterError& error) {
    return ReferenceFailure{messages + "error: " + error.what() + "\n"};
  }
  return result;
}

}  // namespace mpshade::reference
