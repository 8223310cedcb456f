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

// Reads and places every light shader of `request` into `compiled` (light_shaders, and their lights appended to
// scene.lights); false after an error (in compiled.messages).
bool read_light_shaders(const scene::SceneRequest& request, const CompileSettings& settings,
                        CompiledRequest& compiled) {
  compiled.light_shaders.reserve(request.light_shaders.size());
  for (const scene::LightShaderSpec& spec : request.light_shaders) {
    std::optional<LoweredLightShader> light = read_light_shader(spec, settings, compiled.messages);
    if (!light) return false;
    compiled.scene.lights.push_back(light->light);
    compiled.light_shaders.push_back(std::move(*light));
  }
  return true;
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

std::variant<CompiledRequest, RenderFailure> compile_request(const scene::SceneRequest& request,
                                                             const MultipassSettings& settings) {
  if (request.scene.objects.empty() || request.scene.objects.front().surface_shaders.empty())
    return RenderFailure{"error: no surface shader: nothing to render\n"};
  CompiledRequest compiled{request.scene, {}, {}, {}};
  scene::Scene& scene = compiled.scene;
  auto settings_for = [&] {
    CompileSettings compile = compile_settings_for(scene, settings.precision);
    compile.include_directories = settings.include_directories;
    compile.lut_size = settings.lut_size;
    compile.cost_model = settings.cost_model;
    return compile;
  };

  // Light shaders become lights after the scene's own (as the reference numbers them); once all are placed
  // each is lowered once (its light counts include them all), and every surface shader's lighting built-ins
  // draw its colour (core/ir/README.md, "Light shaders").
  CompileSettings compile = settings_for();
  if (!read_light_shaders(request, compile, compiled)) return RenderFailure{compiled.messages};
  compile = settings_for();
  for (LoweredLightShader& light : compiled.light_shaders)
    if (!lower_light_shader(light, compile, compiled.messages)) return RenderFailure{compiled.messages};
  const std::size_t first_shaded = request.scene.lights.size();
  int ambient = 0, direct = 0;
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const scene::Light& light = scene.lights[i];
    bool is_ambient = light.kind == scene::LightKind::ambient;
    int number = is_ambient ? ambient++ : direct++;
    if (i < first_shaded) continue;
    pass::Colour start{light.colour.x * light.intensity, light.colour.y * light.intensity,
                       light.colour.z * light.intensity, 1};
    compile.shaded_lights.push_back(
        ir::ShadedLight{is_ambient, number, &compiled.light_shaders[i - first_shaded].lowered, start});
  }

  for (const scene::ShaderSource& source : scene.objects.front().surface_shaders) {
    std::optional<CompiledShader> shader = compile_shader(source, compile, compiled.messages);
    if (!shader) return RenderFailure{compiled.messages};
    compiled.shaders.push_back(std::move(*shader));
  }
  return compiled;
}

std::variant<scene::Scene, RenderFailure> scene_with_shaded_lights(const scene::SceneRequest& request,
                                                                   const MultipassSettings& settings) {
  CompiledRequest placed{request.scene, {}, {}, {}};
  CompileSettings compile = compile_settings_for(placed.scene, settings.precision);
  compile.include_directories = settings.include_directories;
  if (!read_light_shaders(request, compile, placed)) return RenderFailure{placed.messages};
  return std::move(placed.scene);
}

std::vector<pass::ObjectProgram> object_programs(const CompiledRequest& compiled) {
  std::vector<pass::ObjectProgram> objects;
  objects.reserve(compiled.shaders.size());
  for (const CompiledShader& shader : compiled.shaders)
    objects.push_back(pass::ObjectProgram{0, &shader.selection.program, shader.lowered.hidden_parameter_values()});
  return objects;
}

std::vector<pass::ObjectProgram> object_programs(const std::vector<pass::RunnableProgram>& programs) {
  std::vector<pass::ObjectProgram> objects;
  objects.reserve(programs.size());
  for (const pass::RunnableProgram& runnable : programs)
    objects.push_back(pass::ObjectProgram{0, &runnable.program, runnable.hidden_parameters});
  return objects;
}

std::variant<MultipassRendering, RenderFailure> execute_programs(const scene::Scene& scene,
                                                                 const std::vector<pass::ObjectProgram>& objects,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture) {
  MultipassRendering rendering;
  // Every texture a pass reads must exist before anything runs: the error names the pass's source line.
  for (const pass::ObjectProgram& object : objects) {
    for (const pass::Pass& p : object.program->passes) {
      pass::SourceOrigin origin;
      std::optional<std::string> name = texture_read_by(p, origin);
      if (!name) continue;
      try {
        if (!resolve_texture(*name)) {
          return RenderFailure{
              located(origin, "unknown texture \"" + *name +
                                  "\": neither a built-in texture nor NAME.png, NAME.exr or NAME.tif "
                                  "in the texture folder" +
                                  (scene.texture_directory.empty() ? std::string(" (no texture folder given)")
                                                                   : " '" + scene.texture_directory + "'"))};
        }
      } catch (const std::exception& failure) {
        return RenderFailure{located(origin, failure.what())};
      }
    }
    rendering.pass_count += static_cast<int>(object.program->passes.size());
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
    return RenderFailure{"error: " + std::string(failure.what()) + "\n"};
  }
  rendering.image = image_from_framebuffer(frame.pixels, scene.width, scene.height);
  rendering.statistics = std::move(frame.statistics);
  return rendering;
}

std::variant<MultipassRendering, RenderFailure> render_multipass(const scene::SceneRequest& request,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture) {
  std::variant<CompiledRequest, RenderFailure> compiled_request = compile_request(request, settings);
  if (auto* failure = std::get_if<RenderFailure>(&compiled_request)) return *failure;
  const CompiledRequest& compiled = std::get<CompiledRequest>(compiled_request);
  auto rendered = execute_programs(compiled.scene, object_programs(compiled), settings, resolve_texture);
  if (auto* failure = std::get_if<RenderFailure>(&rendered)) {
    failure->messages = compiled.messages + failure->messages;
  } else {
    std::get<MultipassRendering>(rendered).messages = compiled.messages;
  }
  return rendered;
}

}  // namespace mpshade::render
