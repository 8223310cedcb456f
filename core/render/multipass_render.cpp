// Compile every surface shader, check the textures its passes read, execute (see multipass_render.h).
#include "core/render/multipass_render.h"

#include <optional>

#include "core/gl/gl_error.h"

namespace mpshade::render {

namespace {

// The texture a pass reads, if any ("" is a name too: bump's default, never a known texture).
std::optional<std::string> texture_read_by(const pass::Pass& pass, pass::SourceOrigin& origin) {
  if (const auto* geom = std::get_if<pass::GeomPass>(&pass)) {
    origin = geom->origin;
    if (const auto* t = std::get_if<pass::TextureLookup>(&geom->source)) return t->texture;
    if (const auto* t = std::get_if<pass::ProjectiveLookup>(&geom->source)) return t->texture;
    if (const auto* t = std::get_if<pass::EnvironmentLookup>(&geom->source)) return t->texture;
  } else if (const auto* copy = std::get_if<pass::CopyPass>(&pass)) {
    origin = copy->origin;
    if (const auto* t = std::get_if<pass::DependentRead>(&copy->operation)) return t->texture;
  }
  return std::nullopt;
}

std::string located(const pass::SourceOrigin& origin, const std::string& message) {
  return origin.file + ":" + std::to_string(origin.line) + ": error: " + message + "\n";
}

}  // namespace

image::Image image_from_framebuffer(const std::vector<gl::Rgba>& pixels, int width, int height) {
  image::Image picture(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const gl::Rgba& p = pixels[static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width) +
                                 static_cast<std::size_t>(x)];
      picture.at(x, y) = {p.r, p.g, p.b, p.a};
    }
  }
  return picture;
}

std::variant<MultipassRendering, RenderFailure> render_multipass(const scene::SceneRequest& request,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture) {
  const scene::Scene& scene = request.scene;
  if (!request.light_shaders.empty())
    return RenderFailure{request.light_shaders.front().source.name +
                         ": error: light shaders are not rendered by gl12 yet (use ambient, distant: or point: "
                         "lights)\n"};
  if (scene.objects.empty() || scene.objects.front().surface_shaders.empty())
    return RenderFailure{"error: no surface shader: nothing to render\n"};

  CompileSettings compile = compile_settings_for(scene, settings.precision);
  compile.include_directories = settings.include_directories;
  compile.lut_size = settings.lut_size;
  compile.cost_model = settings.cost_model;
  MultipassRendering rendering;
  std::vector<CompiledShader> shaders;
  for (const scene::ShaderSource& source : scene.objects.front().surface_shaders) {
    std::optional<CompiledShader> compiled = compile_shader(source, compile, rendering.messages);
    if (!compiled) return RenderFailure{rendering.messages};
    shaders.push_back(std::move(*compiled));
  }

  // Every texture a pass reads must exist before anything runs: the error names the pass's source line.
  for (const CompiledShader& shader : shaders) {
    for (const pass::Pass& p : shader.selection.program.passes) {
      pass::SourceOrigin origin;
      std::optional<std::string> name = texture_read_by(p, origin);
      if (!name) continue;
      try {
        if (!resolve_texture(*name)) {
          return RenderFailure{
              rendering.messages +
              located(origin, "unknown texture \"" + *name +
                                  "\": neither a built-in texture nor NAME.png, NAME.exr or NAME.tif "
                                  "in the texture folder" +
                                  (scene.texture_directory.empty() ? std::string(" (no texture folder given)")
                                                                   : " '" + scene.texture_directory + "'"))};
        }
      } catch (const std::exception& failure) {
        return RenderFailure{rendering.messages + located(origin, failure.what())};
      }
    }
  }

  std::vector<pass::ObjectProgram> objects;
  objects.reserve(shaders.size());
  for (CompiledShader& shader : shaders) {
    objects.push_back(pass::ObjectProgram{0, &shader.selection.program, shader.lowered.hidden_parameter_values()});
    rendering.pass_count += static_cast<int>(shader.selection.program.passes.size());
  }

  gl::PassExecutor executor(scene, resolve_texture);
  gl::ExecutionOptions execution;
  execution.precision = settings.precision;
  execution.check_gl_after_every_pass = settings.check_gl_after_every_pass;
  execution.max_texture_bytes = settings.max_texture_bytes;
  execution.after_pass = settings.after_pass;
  gl::FrameResult frame;
  try {
    frame = executor.run(objects, execution);
  } catch (const gl::GlError&) {
    throw;
  } catch (const std::exception& failure) {
    return RenderFailure{rendering.messages + "error: " + failure.what() + "\n"};
  }
  rendering.image = image_from_framebuffer(frame.pixels, scene.width, scene.height);
  rendering.statistics = std::move(frame.statistics);
  return rendering;
}

}  // namespace mpshade::render
