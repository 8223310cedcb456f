// mpshade ref: renders the scene (scene options or a test file) with the fp64 reference
// (refrender/reference_render.h) and
// writes a linear binary32 RGBA EXR (and, on request, a display PNG). The G-buffer comes from OpenGL
// (only the attributes the shaders read, at binary32) or, with --ray-cast, from the analytic ray caster
// (fp64 throughout).
//
// Every user error (a bad scene option, a shader with errors, an unknown parameter or texture, an
// unreadable texture file) is one "mpshade ref: error:" message naming the option or file, exit 1. Outputs are
// checked before any work (core/support/output_file.h: no device, folder or input overwritten) and written
// atomically; when one of them cannot be written the message says which were.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "cli/scene_options.h"
#include "core/gl/offscreen_context.h"
#include "core/image/image_io.h"
#include "core/support/output_file.h"
#include "core/textures/texture_files.h"
#include "refrender/reference_render.h"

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

int run_ref(const RefOptions& options, bool scene_flags) {
  if (!options.scene.test_file.empty() && scene_flags) {
    std::fprintf(stderr,
                 "mpshade ref: error: a test file gives the scene itself: give TESTFILE or --shader and the scene "
                 "options, not both\nhint: run 'mpshade ref --help'\n");
    return exit_usage;
  }
  if (options.scene.test_file.empty() && options.scene.shader_paths.empty()) {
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

  if (std::optional<std::string> problem =
          check_outputs({{"-o", options.output_path}, {"--png", options.png_path}}, scene_input_files(options.scene)))
    return report_error(*problem);
  auto built = build_scene(options.scene);
  if (const std::string* error = std::get_if<std::string>(&built)) return report_error(*error);
  scene::SceneRequest& request = std::get<scene::SceneRequest>(built);
  const scene::Scene& scene = request.scene;

  reference::ReferenceSettings settings;
  settings.ray_cast = options.ray_cast;
  std::variant<reference::ReferenceRendering, reference::ReferenceFailure> rendered;
  {
    std::optional<gl::OffscreenContext> context;  // the G-buffer is rasterised by OpenGL
    if (!options.ray_cast) context.emplace();
    rendered = reference::render_reference(request, settings, textures::texture_resolver(scene.texture_directory));
  }
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered)) {
    std::fputs(failure->messages.c_str(), stderr);
    return report_error("nothing rendered");
  }
  std::fputs(std::get<reference::ReferenceRendering>(rendered).messages.c_str(), stderr);
  const reference::Rendering& rendering = std::get<reference::ReferenceRendering>(rendered).rendering;

  image::Image picture = rendering.to_image();
  if (std::optional<std::string> unwritten = write_outputs(
          {{{"-o", options.output_path}, [&](const std::filesystem::path& path) { image::write_exr(picture, path); }},
           {{"--png", options.png_path}, [&](const std::filesystem::path& path) { image::write_png(picture, path); }}}))
    return report_error(*unwritten);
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
  return Command{app, [options, app] { return run_ref(*options, scene_flags_given(*app)); }};
}

}  // namespace mpshade::cli
