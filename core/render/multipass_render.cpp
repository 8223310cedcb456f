// Compile every surface shader, check the textures its passes read, execute (see multipass_render.h).
#include "core/render/multipass_render.h"

#include <chrono>
#include <optional>
#include <set>

#include "core/gl/gl_error.h"
#include "core/gl/offscreen_context.h"
#include "core/render/shader_reading.h"
#include "core/support/resource_limits.h"
#include "core/support/user_error.h"

namespace mpshade::render {

namespace {

// The texture a pass reads, if any ("" is a name too: bump's default, never a known texture).
std::optional<std::string> texture_read_by(const pass::FragmentSource& source) {
  if (const auto* t = std::get_if<pass::TextureLookup>(&source)) return t->texture;
  if (const auto* t = std::get_if<pass::ProjectiveLookup>(&source)) return t->texture;
  if (const auto* t = std::get_if<pass::EnvironmentLookup>(&source)) return t->texture;
  return std::nullopt;
}

// Every texture `pass` reads, each with the source line that reads it.
std::vector<std::pair<std::string, pass::SourceOrigin>> textures_read_by(const pass::Pass& pass) {
  std::vector<std::pair<std::string, pass::SourceOrigin>> read;
  if (const auto* geom = std::get_if<pass::GeomPass>(&pass)) {
    if (std::optional<std::string> name = texture_read_by(geom->source)) read.emplace_back(*name, geom->origin);
  } else if (const auto* copy = std::get_if<pass::CopyPass>(&pass)) {
    if (const auto* t = std::get_if<pass::DependentRead>(&copy->operation)) read.emplace_back(t->texture, copy->origin);
  } else if (const auto* combiner = std::get_if<pass::CombinerPass>(&pass)) {
    for (const pass::CombinerStage& stage : combiner->stages) {
      if (const auto* t = std::get_if<pass::TextureLookup>(&stage.texture))
        read.emplace_back(t->texture, combiner->origin);
      if (const auto* t = std::get_if<pass::ProjectiveLookup>(&stage.texture))
        read.emplace_back(t->texture, combiner->origin);
    }
  } else if (const auto* shader = std::get_if<pass::ShaderPass>(&pass)) {
    for (const auto& [node, origin] : pass::nodes_with_origins(shader->program)) {
      if (node->operation == pass::FragmentOperation::dependent_read) read.emplace_back(node->texture, origin);
      if (node->operation != pass::FragmentOperation::source) continue;
      if (std::optional<std::string> name = texture_read_by(node->source)) read.emplace_back(*name, origin);
    }
  }
  return read;
}

// Every lighting term `pass` sums, each with the source line that asks for it.
std::vector<std::pair<const pass::Lighting*, pass::SourceOrigin>> lighting_of(const pass::Pass& pass) {
  std::vector<std::pair<const pass::Lighting*, pass::SourceOrigin>> terms;
  if (const auto* geom = std::get_if<pass::GeomPass>(&pass)) {
    if (const auto* lighting = std::get_if<pass::Lighting>(&geom->source)) terms.emplace_back(lighting, geom->origin);
  } else if (const auto* shader = std::get_if<pass::ShaderPass>(&pass)) {
    for (const auto& [node, origin] : pass::nodes_with_origins(shader->program))
      if (node->operation == pass::FragmentOperation::source)
        if (const auto* lighting = std::get_if<pass::Lighting>(&node->source)) terms.emplace_back(lighting, origin);
  }
  return terms;
}

std::string located(const pass::SourceOrigin& origin, const std::string& message) {
  if (origin.file.empty()) return "error: " + message + "\n";
  return origin.file + ":" + std::to_string(origin.line) + ": error: " + message + "\n";
}

// The first pass reading lookup table `table`: where a table over a limit is reported.
pass::SourceOrigin origin_of_table(const pass::PassProgram& program, int table) {
  for (const pass::Pass& p : program.passes)
    if (const auto* copy = std::get_if<pass::CopyPass>(&p))
      if (const auto* lookup = std::get_if<pass::ChannelLookup>(&copy->operation); lookup && lookup->table == table)
        return copy->origin;
  return {};
}

// Every limit of the executor and of this GL that user input can reach, checked before any GL call: a scene
// over one is an error naming the limit and what to do, never a GL error or an executor assertion.
std::optional<std::string> check_execution_limits(const scene::Scene& scene,
                                                  const std::vector<pass::ObjectProgram>& objects,
                                                  const MultipassSettings& settings) {
  const int max_texture_size = gl::current_context_info().max_texture_size;
  const int max_renderbuffer_size = gl::current_context_info().max_renderbuffer_size;
  const int max_image_side = std::min(max_texture_size, max_renderbuffer_size);
  if (scene.width > max_image_side || scene.height > max_image_side)
    return located({}, "image size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                           " is over this OpenGL's limit of " + std::to_string(max_image_side) +
                           " pixels a side (GL_MAX_TEXTURE_SIZE, GL_MAX_RENDERBUFFER_SIZE): give a smaller --size");
  long long texture_variables = 0, table_bytes = 0;
  const long long texel = bytes_per_texel(settings.precision);
  for (const pass::ObjectProgram& object : objects) {
    const pass::PassProgram& program = *object.program;
    texture_variables = std::max<long long>(texture_variables, program.texture_variable_count);
    for (std::size_t t = 0; t < program.lookup_tables.size(); ++t) {
      const pass::LookupTable& table = program.lookup_tables[t];
      table_bytes += texel * table.size;
      if (table.size > max_texture_size)
        return located(origin_of_table(program, static_cast<int>(t)),
                       "the table \"" + table.function + "\" has " + std::to_string(table.size) +
                           " entries, over this OpenGL's limit of " + std::to_string(max_texture_size) +
                           " texels (GL_MAX_TEXTURE_SIZE): give a smaller --lut-size or table");
    }
    for (const pass::Pass& p : program.passes) {
      if (const auto* shader = std::get_if<pass::ShaderPass>(&p)) {
        // The framebuffer copy, each texture, each table and each texture variable read back is one texture unit
        // of the one program.
        std::set<std::string> textures;
        std::set<int> tables, variables;
        for (const auto& [node, origin] : pass::nodes_with_origins(shader->program)) {
          if (node->operation == pass::FragmentOperation::lookup) tables.insert(node->index);
          if (const auto* restore = std::get_if<pass::RestoreVariable>(&node->source);
              restore && node->operation == pass::FragmentOperation::source)
            variables.insert(restore->texture_variable);
        }
        for (const auto& [name, origin] : textures_read_by(p)) textures.insert(name);
        const std::size_t units = 1 + textures.size() + tables.size() + variables.size();
        const int max_units = gl::current_context_info().max_texture_image_units;
        if (units > static_cast<std::size_t>(max_units))
          return located(shader->origin,
                         "the shader reads " + std::to_string(textures.size()) + " textures, " +
                             std::to_string(tables.size()) + " lookup tables and " + std::to_string(variables.size()) +
                             " texture variables in its one pass, with the framebuffer copy " + std::to_string(units) +
                             " texture units, over this OpenGL's " + std::to_string(max_units) +
                             " (GL_MAX_TEXTURE_IMAGE_UNITS): compile it for target gl12");
        // Every uniform of the generated program (core/gl/fragment_program_glsl.h) counted as a vec4, the most GL
        // reserves for one: each lighting term's lights (colour and vector; a specular term's exponent and eye
        // too) and the hidden parameters.
        long long vectors = static_cast<long long>(object.hidden_parameters.size());
        for (const auto& [lighting, origin] : lighting_of(p)) {
          if (lighting->term == pass::LightingTerm::ambient) continue;
          vectors += 2 * static_cast<long long>(
                             pass::selected_lights(lighting->term, lighting->selection, scene.lights).size()) +
                     (lighting->term == pass::LightingTerm::specular ? 2 : 0);
        }
        const long long max_vectors = gl::current_context_info().max_fragment_uniform_components / 4;
        if (vectors > max_vectors)
          return located(shader->origin, "the shader's one pass needs " + std::to_string(vectors) +
                                             " uniform vectors (the lights of its lighting terms and its hidden "
                                             "parameters), over this OpenGL's " +
                                             std::to_string(max_vectors) +
                                             " (GL_MAX_FRAGMENT_UNIFORM_COMPONENTS / 4): compile it for target gl12");
      }
      if (const auto* combiner = std::get_if<pass::CombinerPass>(&p)) {
        // One texture unit a stage (a stage reads its own unit's texture, or a white texel on it).
        const int max_units = gl::current_context_info().max_texture_units;
        if (combiner->stages.size() > static_cast<std::size_t>(max_units))
          return located(combiner->origin, "a combiner pass chains " + std::to_string(combiner->stages.size()) +
                                               " texture-environment stages, over this OpenGL's " +
                                               std::to_string(max_units) +
                                               " fixed-function texture units (GL_MAX_TEXTURE_UNITS): compile it "
                                               "for target gl12");
      }
      for (const auto& [lighting, origin] : lighting_of(p)) {
        std::size_t count = pass::selected_lights(lighting->term, lighting->selection, scene.lights).size();
        if (count > static_cast<std::size_t>(gl::max_lights_per_pass))
          return located(origin,
                         "this lighting sums " + std::to_string(count) + " lights, over the executor's limit of " +
                             std::to_string(gl::max_lights_per_pass) + " lights in one pass: give at most " +
                             std::to_string(gl::max_lights_per_pass) + " distant, point and light-shader lights");
      }
    }
  }
  // The framebuffer and its copy scratch, the depth-stencil buffer, the texture variables, the float read-back
  // and the image made from it: what one frame holds at once, per pixel.
  const long long pixels = static_cast<long long>(scene.width) * scene.height;
  const long long estimate = pixels * (texel * (2 + texture_variables) + 4 + 2 * 16) + table_bytes;
  if (settings.max_memory_bytes > 0 && estimate > settings.max_memory_bytes)
    return located({}, "rendering " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " at " +
                           std::string(precision_name(settings.precision)) + " with " +
                           std::to_string(texture_variables) + " texture variables needs " +
                           format_mebibytes(static_cast<std::uint64_t>(estimate)) + ", over the limit of " +
                           std::to_string(settings.max_memory_bytes >> 20) + " MiB" +
                           " (--max-memory-mb): raise the limit or give a smaller --size");
  return std::nullopt;
}

// Every texture a pass of `objects` reads must exist (and fit this GL) before anything runs: the error names the
// pass's source line. When `ranges` is given, each texture's measured value range is recorded there (ones
// already in it are not loaded again).
std::optional<std::string> check_textures(const std::vector<pass::ObjectProgram>& objects,
                                          const scene::TextureResolver& resolve_texture,
                                          const std::string& texture_directory, ir::TextureRanges* ranges) {
  std::set<std::string> checked;
  for (const pass::ObjectProgram& object : objects) {
    for (const pass::Pass& p : object.program->passes) {
      for (const auto& [name_read, origin] : textures_read_by(p)) {
        const std::string* name = &name_read;
        if (!checked.insert(*name).second || (ranges && ranges->count(*name) != 0)) continue;
        try {
          std::optional<scene::TextureImage> texture = resolve_texture(*name);
          if (!texture)
            return located(origin, "unknown texture \"" + *name +
                                       "\": neither a built-in texture nor NAME.png, NAME.exr or NAME.tif "
                                       "in the texture folder" +
                                       (texture_directory.empty() ? std::string(" (no texture folder given)")
                                                                  : " '" + texture_directory + "'"));
          const int max_texture_size = gl::current_context_info().max_texture_size;
          if (texture->width > max_texture_size || texture->height > max_texture_size)
            return located(origin, "texture \"" + *name + "\" is " + std::to_string(texture->width) + "x" +
                                       std::to_string(texture->height) + ", over this OpenGL's limit of " +
                                       std::to_string(max_texture_size) +
                                       " texels a side (GL_MAX_TEXTURE_SIZE): give a smaller image");
          if (ranges) (*ranges)[*name] = texture_value_range(*texture);
        } catch (const UserError& failure) {
          return located(origin, failure.what());
        }
      }
    }
  }
  return std::nullopt;
}

// Runs `objects` (their textures checked) on `scene`: the limits, then the cold frame, the timed frames and the
// per-pass frame that settings ask for, into `rendering`.
std::variant<MultipassRendering, RenderFailure> run_checked(const scene::Scene& scene,
                                                            const std::vector<pass::ObjectProgram>& objects,
                                                            const MultipassSettings& settings,
                                                            const scene::TextureResolver& resolve_texture,
                                                            MultipassRendering rendering) {
  if (std::optional<std::string> over = check_execution_limits(scene, objects, settings))
    return RenderFailure{rendering.messages + *over};
  rendering.pass_count = 0;
  for (const pass::ObjectProgram& object : objects)
    rendering.pass_count += static_cast<int>(object.program->passes.size());

  gl::PassExecutor executor(scene, resolve_texture);
  gl::ExecutionOptions execution;
  execution.precision = settings.precision;
  execution.check_gl_after_every_pass = settings.check_gl_after_every_pass;
  execution.max_texture_bytes = settings.max_texture_bytes;
  execution.after_pass = settings.after_pass;
  execution.statistics = settings.statistics;
  gl::FrameResult frame;
  try {
    frame = executor.run(objects, execution);
    // Warm frames draw the same image again: only the first one is dumped and returned.
    execution.after_pass = nullptr;
    for (int timed = 0; timed < settings.timed_frames; ++timed)
      rendering.timed_frames.push_back(executor.run(objects, execution).statistics);
    if (settings.per_pass_statistics) {
      execution.statistics = gl::StatisticsLevel::per_pass;
      rendering.per_pass = executor.run(objects, execution).statistics;
    }
  } catch (const UserError& failure) {
    return RenderFailure{rendering.messages + "error: " + failure.what() + "\n"};
  }
  rendering.image = image_from_framebuffer(frame.pixels, scene.width, scene.height);
  rendering.statistics = std::move(frame.statistics);
  return rendering;
}

// Reads and places every light shader of `request` into `compiled` (light_shaders, and their lights appended to
// scene.lights, after the scene's own as the reference numbers them); false after an error (in
// compiled.messages).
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
    compile.target = settings.target;
    compile.include_directories = settings.include_directories;
    compile.lut_size = settings.lut_size;
    compile.cost_model = settings.cost_model;
    compile.texture_ranges = settings.texture_ranges;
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
    // `mpshade compile` compiles a light shader on its own (its golden pass lists); as a scene's surface it is
    // the wrong role, refused as the reference refuses it.
    const lang::ast::FunctionDef* definition = shader->front_end.program->shader;
    if (definition->shader && lang::ast::is_light_shader(*definition->shader))
      return RenderFailure{compiled.messages + light_shader_as_surface_error(source.name, *definition)};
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

int pass_count(const CompiledRequest& compiled) {
  int passes = 0;
  for (const CompiledShader& shader : compiled.shaders)
    passes += static_cast<int>(shader.selection.program.passes.size());
  return passes;
}

std::variant<MultipassRendering, RenderFailure> execute_programs(const scene::Scene& scene,
                                                                 const std::vector<pass::ObjectProgram>& objects,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture) {
  if (std::optional<std::string> problem = check_textures(objects, resolve_texture, scene.texture_directory, nullptr))
    return RenderFailure{*problem};
  return run_checked(scene, objects, settings, resolve_texture, MultipassRendering{});
}

std::variant<MultipassRendering, RenderFailure> render_multipass(const scene::SceneRequest& request,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture) {
  const auto compile_start = std::chrono::steady_clock::now();
  std::variant<CompiledRequest, RenderFailure> compiled_request = compile_request(request, settings);
  const double compile_milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - compile_start).count();
  if (auto* failure = std::get_if<RenderFailure>(&compiled_request)) return *failure;
  MultipassRendering rendering;
  rendering.messages = std::get<CompiledRequest>(compiled_request).messages;
  rendering.compile_milliseconds = compile_milliseconds;

  // Each texture is measured as it is checked; one outside [0, 1] changes what the value-range analysis may
  // assume (a table over sqrt of an HDR texture must cover its values), so the request is compiled again
  // knowing them.
  MultipassSettings measured = settings;
  if (std::optional<std::string> problem =
          check_textures(object_programs(std::get<CompiledRequest>(compiled_request)), resolve_texture,
                         request.scene.texture_directory, &measured.texture_ranges))
    return RenderFailure{rendering.messages + *problem};
  bool outside_unit_range = false;
  for (const auto& [name, range] : measured.texture_ranges)
    if (settings.texture_ranges.count(name) == 0)
      for (const ir::Interval& channel : range) outside_unit_range |= !(channel == ir::Interval{0, 1});
  if (outside_unit_range) {
    compiled_request = compile_request(request, measured);
    if (auto* failure = std::get_if<RenderFailure>(&compiled_request)) return *failure;
  }
  const CompiledRequest& compiled = std::get<CompiledRequest>(compiled_request);
  return run_checked(compiled.scene, object_programs(compiled), settings, resolve_texture, std::move(rendering));
}

}  // namespace mpshade::render
