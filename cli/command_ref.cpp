// mpshade ref: renders the scene with the fp64 reference interpreter (refrender/interpreter.h) and
// writes a linear binary32 RGBA EXR (and, on request, a display PNG). The G-buffer comes from OpenGL
// (only the attributes the shaders read, at binary32) or, with --ray-cast, from the analytic ray caster
// (fp64 throughout).
//
// Every user error (a bad scene option, a shader with errors, an unknown parameter or texture, an
// unreadable texture file) is one "mpshade ref: error:" message naming the option or file, exit 1, and
// no output file is left behind (core/image writes atomically; a PNG after a failed EXR is never begun,
// and the EXR is removed when the PNG cannot be written).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "cli/scene_options.h"
#include "core/gl/gbuffer.h"
#include "core/gl/offscreen_context.h"
#include "core/image/image_io.h"
#include "core/lang/frontend.h"
#include "core/textures/texture_files.h"
#include "refrender/interpreter.h"
#include "refrender/surface_samples.h"

namespace mpshade::cli {

namespace {

struct RefOptions {
  SceneOptions scene;
  std::string output_path;
  std::string png_path;
  bool ray_cast = false;
};

int report_error(const std::string& message) {
  std::fprintf(stderr, "mpshade ref: error: %s\n", message.c_str());
  return exit_failure;
}

bool has_extension(const std::string& path, const char* extension) {
  std::string found = std::filesystem::path(path).extension().string();
  for (char& c : found) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return found == extension;
}

// Runs the front end on one file, printing its diagnostics; nullopt (after printing) when it has errors.
std::optional<lang::FrontEndResult> load_shader(const std::string& path, const std::string& dialect,
                                                const char* option) {
  lang::FrontEndOptions front_end;
  if (!dialect.empty()) front_end.dialect = lang::parse_dialect(dialect);
  lang::FrontEndResult result = lang::parse_and_check(path, front_end);
  std::string diagnostics = result.diagnostics->render_all();
  if (!result.program) {
    // A whole-file problem (unreadable): one line naming the option and the file.
    std::fprintf(stderr, "mpshade ref: %s '%s': %s", option, path.c_str(), diagnostics.c_str());
    return std::nullopt;
  }
  std::fputs(diagnostics.c_str(), stderr);
  if (!result.ok()) {
    std::fprintf(stderr, "mpshade ref: error: %s '%s' has errors\n", option, path.c_str());
    return std::nullopt;
  }
  if (!result.program->shader) {
    report_error(std::string(option) + " '" + path + "' defines no shader");
    return std::nullopt;
  }
  return result;
}

int run_ref(const RefOptions& options) {
  if (options.scene.shader_paths.empty()) {
    std::fprintf(stderr, "mpshade ref: error: no --shader given\nhint: run 'mpshade ref --help'\n");
    return exit_usage;
  }
  if (!has_extension(options.output_path, ".exr")) {
    std::fprintf(stderr,
                 "mpshade ref: error: -o '%s': the output is an OpenEXR file (NAME.exr)\n"
                 "hint: run 'mpshade ref --help'\n",
                 options.output_path.c_str());
    return exit_usage;
  }
  if (!options.png_path.empty() && !has_extension(options.png_path, ".png")) {
    std::fprintf(stderr, "mpshade ref: error: --png '%s': expected a NAME.png file\nhint: run 'mpshade ref --help'\n",
                 options.png_path.c_str());
    return exit_usage;
  }

  auto built = build_scene(options.scene);
  if (const std::string* error = std::get_if<std::string>(&built)) return report_error(*error);
  SceneRequest& request = std::get<SceneRequest>(built);
  scene::Scene& scene = request.scene;

  // Light shaders: each file becomes a light of its shader's kind (placed by "@X,Y,Z": a distant light's
  // direction toward the light, a point light's position), numbered after the lights given as settings.
  std::vector<lang::FrontEndResult> light_programs;
  reference::LightShaders light_shaders(scene.lights.size(), nullptr);
  for (const LightShaderSpec& light : request.light_shaders) {
    std::optional<lang::FrontEndResult> shader = load_shader(light.path, options.scene.dialect, "--light");
    if (!shader) return exit_failure;
    const lang::ast::FunctionDef& definition = *shader->program->shader;
    if (!reference::is_light_shader_program(*shader->program))
      return report_error("--light '" + light.path + "': '" + definition.name + "' is a " +
                          lang::ast::shader_kind_name(*definition.shader) +
                          " shader, not a light shader (ambientlight, distantlight or pointlight)");
    scene::Light placed;
    switch (*definition.shader) {
      case lang::ast::ShaderKind::ambientlight: placed.kind = scene::LightKind::ambient; break;
      case lang::ast::ShaderKind::pointlight:
        placed = light.placement ? scene::point_light_at(*light.placement) : scene::Light{};
        placed.kind = scene::LightKind::point;
        break;
      default:
        placed = light.placement ? scene::distant_light_toward(*light.placement) : scene::Light{};
        placed.kind = scene::LightKind::distant;
        break;
    }
    placed.shader_path = light.path;
    scene.lights.push_back(placed);
    light_programs.push_back(std::move(*shader));
  }
  for (const lang::FrontEndResult& program : light_programs) light_shaders.push_back(&*program.program);

  std::vector<lang::FrontEndResult> shaders;
  for (const std::string& path : options.scene.shader_paths) {
    std::optional<lang::FrontEndResult> shader = load_shader(path, options.scene.dialect, "--shader");
    if (!shader) return exit_failure;
    if (reference::is_light_shader_program(*shader->program))
      return report_error("--shader '" + path + "': '" + shader->program->shader->name + "' is a " +
                          lang::ast::shader_kind_name(*shader->program->shader->shader) +
                          " shader; --shader takes surface shaders (give light shaders with --light)");
    shaders.push_back(std::move(*shader));
  }
  reference::ObjectShaders surfaces(1);
  gl::AttributeSet wanted;
  for (const lang::FrontEndResult& shader : shaders) {
    surfaces[0].push_back(&*shader.program);
    gl::AttributeSet a = reference::required_attributes(*shader.program);
    wanted.position |= a.position, wanted.normal |= a.normal, wanted.texcoord |= a.texcoord;
  }
  for (const lang::FrontEndResult& light : light_programs) {
    gl::AttributeSet a = reference::required_attributes(*light.program);
    wanted.position |= a.position, wanted.normal |= a.normal, wanted.texcoord |= a.texcoord;
  }

  reference::Rendering rendering;
  try {
    reference::SurfaceSamples samples;
    if (options.ray_cast) {
      samples = reference::ray_cast_samples(scene);
    } else {
      gl::OffscreenContext context;
      samples = reference::widen_gbuffer(gl::rasterize_gbuffer(scene, wanted));
    }
    rendering = reference::interpret(scene, surfaces, samples, textures::texture_resolver(scene.texture_directory),
                                     light_shaders);
  } catch (const reference::InterpreterError& error) {
    return report_error(error.what());
  }

  image::Image picture = rendering.to_image();
  try {
    image::write_exr(picture, options.output_path);
  } catch (const image::ImageFileError& error) {
    return report_error(std::string("-o: ") + error.what());
  }
  if (!options.png_path.empty()) {
    try {
      image::write_png(picture, options.png_path);
    } catch (const image::ImageFileError& error) {
      std::error_code ignored;
      std::filesystem::remove(options.output_path, ignored);
      return report_error(std::string("--png: ") + error.what());
    }
  }
  std::printf("mpshade ref: wrote %s (%dx%d, %s G-buffer): %lld NaN pixels, %lld infinite pixels",
              options.output_path.c_str(), rendering.width, rendering.height, options.ray_cast ? "ray-cast" : "GL",
              rendering.nan_pixels, rendering.infinite_pixels);
  if (rendering.while_bound_hits > 0)
    std::printf(", %lld while loops stopped at the bound of %d iterations", rendering.while_bound_hits,
                reference::while_iteration_bound);
  std::printf("\n");
  return exit_success;
}

}  // namespace

Command add_ref_command(CLI::App& parent) {
  auto options = std::make_shared<RefOptions>();
  CLI::App* app = parent.add_subcommand("ref", "Render a shader or test with the scalar fp64 reference interpreter");
  app->footer(
      "Writes linear RGBA binary32 OpenEXR (values unclamped, NaN and infinity kept) and, with --png, a display\n"
      "image through the OpenColorIO display transform. Exit status: 0 on success, 1 for a bad input (scene\n"
      "option, shader, parameter, texture), 2 for usage errors, 3 for an internal error of mpshade.");
  add_scene_options(*app, options->scene);
  app->add_option("-o,--output", options->output_path, "Output image OUT.exr")->required()->type_name("OUT.exr");
  app->add_option("--png", options->png_path, "Also write a display PNG")->type_name("OUT.png");
  app->add_flag("--ray-cast", options->ray_cast,
                "Take the G-buffer from the analytic ray caster instead of OpenGL rasterisation");
  return Command{app, [options] { return run_ref(*options); }};
}

}  // namespace mpshade::cli
