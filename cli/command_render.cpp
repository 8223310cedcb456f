// mpshade render: compile each --shader (or a test file's surface shaders) for the target and run the passes on
// the OSMesa executor at the chosen precision (core/render/multipass_render.h); write the image as EXR (atomically),
// optionally a PNG through the display transform, per-pass statistics as JSON (--stats) and the framebuffer after every
// pass (--dump-passes).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/compiler_options.h"
#include "cli/exit_codes.h"
#include "cli/scene_options.h"
#include "core/gl/gl_error.h"
#include "core/gl/offscreen_context.h"
#include "core/gl/pass_executor.h"
#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/pass/pass_list_reader.h"
#include "core/render/multipass_render.h"
#include "core/support/internal_error.h"
#include "core/support/output_file.h"
#include "core/support/quantiles.h"
#include "core/support/resource_limits.h"
#include "core/support/user_error.h"
#include "core/textures/texture_files.h"

namespace mpshade::cli {

namespace {

struct RenderOptions {
  SceneOptions scene;
  std::string precision;
  std::string target = "gl12";
  CompilerOptions compiler;
  bool check_gl = false;
  double max_texture_mb = 0;
  int frames = 1;
  std::string stats_path;
  std::string dump_directory;
  std::string output;
  std::string png;
  std::vector<std::string> include_directories;
  std::string passes;  // --passes FILE: run this pass list instead of compiling the shaders
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade render: error: %s\n", message.c_str());
  return exit_failure;
}

nlohmann::json spread_json(const Quantiles& q) { return {{"median", q.median}, {"min", q.min}, {"max", q.max}}; }

// Per-pass figures of one frame, the frame's work (the same every frame), the timed warm frames' spread and
// the rate from their median, and the cold first frame and the compile time on their own.
nlohmann::json statistics_json(const render::MultipassRendering& rendering, const scene::Scene& scene,
                               Precision precision, const std::string& target) {
  const gl::FrameStatistics& cold = rendering.statistics;
  const gl::FrameStatistics& last = rendering.timed_frames.empty() ? cold : rendering.timed_frames.back();
  nlohmann::json passes = nlohmann::json::array();
  MPSHADE_ASSERT(rendering.per_pass.has_value(), "render --stats without the per-pass frame");
  for (const gl::PassStatistics& p : rendering.per_pass->passes) {
    passes.push_back({{"pass", p.pass_index},
                      {"kind", p.kind},
                      {"file", p.origin.file},
                      {"line", p.origin.line},
                      {"pixels", p.pixels_touched},
                      {"gpu_ms", p.gpu_milliseconds},
                      {"wall_ms", p.wall_milliseconds}});
  }
  nlohmann::json timed = nlohmann::json::array();
  std::vector<double> wall, gpu;
  for (const gl::FrameStatistics& frame : rendering.timed_frames) {
    timed.push_back(
        {{"wall_ms", frame.wall_milliseconds}, {"gpu_ms", frame.gpu_milliseconds}, {"pixels", frame.pixels_touched}});
    wall.push_back(frame.wall_milliseconds);
    gpu.push_back(frame.gpu_milliseconds);
  }
  const Quantiles wall_spread = quantiles_of(wall), gpu_spread = quantiles_of(gpu);
  const double mpix = static_cast<double>(last.pixels_touched) / 1e6;
  const double median_seconds = wall_spread.median / 1e3;
  return {{"target", target},
          {"precision", std::string(precision_name(precision))},
          {"width", scene.width},
          {"height", scene.height},
          {"passes", passes},
          {"frame",
           {{"pass_count", last.passes.size()},
            {"pixels", last.pixels_touched},
            {"mpix_filled", mpix},
            {"texture_bytes", last.texture_bytes},
            {"timed_frames", rendering.timed_frames.size()},
            {"wall_ms", spread_json(wall_spread)},
            {"gpu_ms", spread_json(gpu_spread)},
            {"mpix_per_second", median_seconds > 0 ? mpix / median_seconds : 0.0},
            {"frames_per_second", median_seconds > 0 ? 1 / median_seconds : 0.0}}},
          {"timed", timed},
          {"cold_frame", {{"wall_ms", cold.wall_milliseconds}, {"gpu_ms", cold.gpu_milliseconds}}},
          {"compile_ms", rendering.compile_milliseconds}};
}

// --passes: the scene of the request (its light shaders' lights placed) runs the given list.
std::variant<render::MultipassRendering, render::RenderFailure> render_pass_list(
    const std::string& path, const scene::SceneRequest& request, const render::MultipassSettings& settings,
    std::vector<pass::RunnableProgram>& programs) {
  auto read = pass::read_pass_list_file(path);
  if (const auto* problem = std::get_if<std::string>(&read)) return render::RenderFailure{*problem + "\n"};
  programs = std::move(std::get<std::vector<pass::RunnableProgram>>(read));
  auto placed = render::scene_with_shaded_lights(request, settings);
  if (const auto* failure = std::get_if<render::RenderFailure>(&placed)) return *failure;
  const scene::Scene& scene = std::get<scene::Scene>(placed);
  return render::execute_programs(scene, render::object_programs(programs), settings,
                                  textures::texture_resolver(scene.texture_directory));
}

int run_render(const RenderOptions& options, bool scene_flags) {
  Precision precision = *parse_precision(options.precision);
  if (!options.scene.test_file.empty() && scene_flags)
    return report_usage_error(
        "render", "a test file gives the scene itself: give TESTFILE or --shader and the scene options, not both");
  if (options.scene.test_file.empty() && options.scene.shader_paths.empty() && options.passes.empty())
    return report_usage_error("render", "no --shader, --passes or TESTFILE given: nothing to render");
  auto built = build_scene(options.scene);
  if (const auto* problem = std::get_if<std::string>(&built)) return error(*problem);
  scene::SceneRequest& request = std::get<scene::SceneRequest>(built);
  scene::Scene& scene = request.scene;

  std::vector<std::filesystem::path> inputs = scene_input_files(options.scene);
  if (!options.passes.empty()) inputs.emplace_back(options.passes);
  if (std::optional<std::string> problem =
          check_outputs({{"-o", options.output}, {"--png", options.png}, {"--stats", options.stats_path}}, inputs))
    return error(*problem);
  if (!options.dump_directory.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(options.dump_directory, ignored);
    if (!std::filesystem::is_directory(options.dump_directory, ignored))
      return error("--dump-passes '" + options.dump_directory + "': cannot create the folder");
  }

  render::MultipassSettings settings;
  settings.target = options.target;
  settings.precision = precision;
  settings.lut_size = options.compiler.lut_size;
  settings.cost_model = options.compiler.parsed_cost_model();
  settings.include_directories = options.include_directories;
  settings.check_gl_after_every_pass = options.check_gl;
  settings.max_texture_bytes = static_cast<long long>(options.max_texture_mb * 1024 * 1024);
  settings.timed_frames = options.frames;
  // Without --stats nothing is reported: the frames run without queries. With it, the timed frames count
  // fragments and time the frame, and one more frame times each pass.
  settings.statistics = options.stats_path.empty() ? gl::StatisticsLevel::none : gl::StatisticsLevel::frame;
  settings.per_pass_statistics = !options.stats_path.empty();
  settings.max_memory_bytes = static_cast<long long>(max_memory_bytes());
  int dumped = 0;
  if (!options.dump_directory.empty()) {
    settings.after_pass = [&](int pass_index, const pass::SourceOrigin& origin, const gl::RenderTarget& target) {
      char name[96];
      std::snprintf(name, sizeof name, "%04d_pass%03d_line%d.exr", dumped++, pass_index, origin.line);
      image::write_exr(render::image_from_framebuffer(target.read_pixels(), target.width(), target.height()),
                       std::filesystem::path(options.dump_directory) / name);
    };
  }

  try {
    gl::OffscreenContext context;
    std::vector<pass::RunnableProgram> given;  // --passes: the programs run instead of the compiler's
    auto rendered = options.passes.empty() ? render::render_multipass(
                                                 request, settings, textures::texture_resolver(scene.texture_directory))
                                           : render_pass_list(options.passes, request, settings, given);
    if (const auto* failure = std::get_if<render::RenderFailure>(&rendered)) {
      std::fputs(failure->messages.c_str(), stderr);
      std::fprintf(stderr, "mpshade render: error: nothing rendered\n");
      return exit_failure;
    }
    const render::MultipassRendering& rendering = std::get<render::MultipassRendering>(rendered);
    std::fputs(rendering.messages.c_str(), stderr);
    std::optional<std::string> unwritten = write_outputs(
        {{{"-o", options.output}, [&](const std::filesystem::path& path) { image::write_exr(rendering.image, path); }},
         {{"--png", options.png}, [&](const std::filesystem::path& path) { image::write_png(rendering.image, path); }},
         {{"--stats", options.stats_path}, [&](const std::filesystem::path& path) {
            write_file_atomically(path, statistics_json(rendering, scene, precision, options.target).dump(2) + "\n");
          }}});
    if (unwritten) return error(*unwritten);
  } catch (const UserError& failure) {
    return error(failure.what());
  }
  return exit_success;
}

}  // namespace

Command add_render_command(CLI::App& parent) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* app = parent.add_subcommand("render", "Render a scene with the multipass compiler on OpenGL (OSMesa)");
  app->footer(
      "Compiles each --shader (or the surface shaders of TESTFILE) for --target and runs its passes on llvmpipe:\n"
      "one cold frame (it pays llvmpipe's shader JIT; its image is the one written), then --frames warm\n"
      "frames, whose median gives the rates in --stats. --passes FILE runs a pass-list file (mpshade compile -o,\n"
      "any target) on the scene instead of compiling: an unedited list draws what render draws for the same\n"
      "shader and target, bit for bit.\n"
      "Exit status: 0 rendered, 1 a shader, scene or output error (nothing written, or the error says which outputs\n"
      "were), 2 usage errors, 3 an internal error of mpshade.");
  add_scene_options(*app, options->scene);
  app->add_option("--precision", options->precision, "Framebuffer precision: rgba8, fp16 or fp32")
      ->required()
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}));
  add_target_option(*app, options->target);
  add_compiler_options(*app, options->compiler);
  app->add_flag("--check-gl", options->check_gl, "Check for GL errors after every pass");
  app->add_option("--max-texture-mb", options->max_texture_mb,
                  "Texture memory limit for texture variables and tables, in MiB (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--frames", options->frames,
                  "Frames timed after the first (cold) one; --stats reports their median, min and max")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--stats", options->stats_path,
                  "Write warm-frame timing, the cold frame, the compile time and per-pass statistics (of one more "
                  "frame, in which each pass waits for its own timer) as JSON")
      ->type_name("OUT.json");
  app->add_option("--dump-passes", options->dump_directory, "Write the framebuffer after every pass as EXR into DIR")
      ->type_name("DIR");
  app->add_option("-I", options->include_directories, "Folder searched by #include after the including file's")
      ->type_name("DIR")
      ->allow_extra_args(false);
  app->add_option("--passes", options->passes,
                  "Run this pass-list file (mpshade compile -o) on the scene instead of compiling its shaders")
      ->type_name("FILE.passes");
  app->add_option("-o", options->output, "Output image (EXR)")->required()->type_name("OUT.exr");
  app->add_option("--png", options->png, "Also write a PNG through the display transform")->type_name("OUT.png");
  return Command{app, [options, app] { return run_render(*options, scene_flags_given(*app)); }};
}

}  // namespace mpshade::cli
