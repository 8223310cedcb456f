// mpshade compile: compile an ISL shader into its list of OpenGL passes (for --target, gl12 by default) and print them
// in the stable text format of core/pass/pass_text.h (the golden-file format); --explain adds the IR and the cover
// chosen for each framebuffer statement with its costs; -o writes the runnable pass-list file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/compiler_options.h"
#include "cli/exit_codes.h"
#include "core/pass/pass_text.h"
#include "core/render/shader_compilation.h"
#include "core/scene/scene_settings.h"
#include "core/support/output_file.h"
#include "core/support/user_error.h"

namespace mpshade::cli {

namespace {

struct CompileOptions {
  std::string file;
  std::string target = "gl12";
  std::string precision = "fp32";
  bool explain = false;
  std::string dialect;
  std::vector<std::string> include_directories;
  CompilerOptions compiler;
  int frame = 0;
  std::vector<std::string> parameters;
  std::string output;  // -o FILE.passes: the runnable pass-list file instead of the listing on stdout
};

int run_compile(const CompileOptions& options) {
  render::CompileSettings settings;
  settings.target = options.target;
  settings.dialect = options.dialect;
  settings.include_directories = options.include_directories;
  settings.precision = *parse_precision(options.precision);
  settings.lut_size = options.compiler.lut_size;
  settings.cost_model = options.compiler.parsed_cost_model();
  if (options.frame < 0) {
    std::fprintf(stderr, "mpshade compile: error: --frame %d: frames count from 0\n", options.frame);
    return exit_failure;
  }
  if (!options.output.empty())
    if (std::optional<std::string> problem = check_outputs({{"-o", options.output}}, {options.file})) {
      std::fprintf(stderr, "mpshade compile: error: %s\n", problem->c_str());
      return exit_failure;
    }
  scene::Scene defaults;
  settings.uniforms.frame = options.frame;
  settings.uniforms.time = options.frame / defaults.frames_per_second;
  for (const std::string& text : options.parameters) {
    auto parsed = scene::parse_parameter_setting(text);
    if (const auto* error = std::get_if<std::string>(&parsed)) {
      std::fprintf(stderr, "mpshade compile: error: --param '%s': %s\n", text.c_str(), error->c_str());
      return exit_failure;
    }
    settings.parameters.push_back(std::get<scene::ParameterSetting>(parsed));
  }
  std::string messages;
  std::optional<render::CompiledShader> compiled =
      render::compile_shader(scene::ShaderSource{options.file, std::nullopt, ""}, settings, messages);
  std::fputs(messages.c_str(), stderr);
  if (!compiled) return exit_failure;
  if (options.explain) {
    std::printf("# IR\n%s", ir::format_shader(compiled->lowered.shader).c_str());
    for (std::size_t i = 0; i < compiled->lowered.hidden_parameters.size(); ++i) {
      const ir::HiddenParameter& hidden = compiled->lowered.hidden_parameters[i];
      pass::Colour c = compiled->lowered.hidden_parameter_values()[i];
      std::printf("# hidden parameter %zu: %s (line %d) = (%.9g, %.9g, %.9g, %.9g)\n", i, hidden.description.c_str(),
                  hidden.origin.line, c[0], c[1], c[2], c[3]);
    }
    for (const ir::OnePassVariable& variable : compiled->lowered.shader.one_pass_variables)
      std::printf("# one-pass variable %s (line %d), %d use%s: %s\n", variable.name.c_str(), variable.origin.line,
                  variable.uses, variable.uses == 1 ? "" : "s",
                  variable.saved ? "saved, since a save and restores cost less than drawing it again at each use"
                                 : "drawn again at each use");
    for (const std::string& use : compiled->lowered.fixed_parameter_uses)
      std::printf("# fixed at the current parameter values (lower again when they change): %s\n", use.c_str());
    std::printf("# covers\n%s# passes\n", compiled->selection.explanation.c_str());
  }
  if (!options.output.empty()) {
    // The file form carries the table entries and hidden-parameter values too, so render --passes can run it.
    std::string text = pass::format_pass_list(
        {pass::RunnableProgram{compiled->selection.program, compiled->lowered.hidden_parameter_values()}});
    try {
      write_file_atomically(options.output, text);
    } catch (const UserError& failure) {
      std::fprintf(stderr, "mpshade compile: error: -o: %s\n", failure.what());
      return exit_failure;
    }
    return exit_success;
  }
  std::fputs(pass::format_pass_program(compiled->selection.program).c_str(), stdout);
  return exit_success;
}

}  // namespace

Command add_compile_command(CLI::App& parent) {
  auto options = std::make_shared<CompileOptions>();
  CLI::App* app = parent.add_subcommand("compile", "Compile a shader into its list of OpenGL passes");
  app->footer(
      "Prints one line per pass (core/pass/pass_text.h), stable and diffable. Uniform inputs: --frame (time =\n"
      "frame / 24) and --param NAME=VALUE for the shader's arguments; the scene has no lights here.\n"
      "-o FILE.passes writes the runnable pass-list file instead, for any target (the listing plus table entries\n"
      "and parameter values, every number exact), which render --passes and triage --passes run, e.g. after\n"
      "editing a pass by hand (core/pass/README.md describes the format).\n"
      "Exit status: 0 compiled, 1 the shader has an error or the target cannot express it, 2 usage errors.");
  app->add_option("FILE", options->file, "ISL shader file")->required()->type_name("FILE");
  add_target_option(*app, options->target);
  app->add_option("--precision", options->precision, "Framebuffer precision: rgba8, fp16 or fp32")
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}))
      ->capture_default_str();
  app->add_flag("--explain", options->explain, "Also print the IR and each statement's chosen cover with its costs");
  app->add_option("--dialect", options->dialect, "isl or isl+ (default: isl+ for .islp files, else isl)")
      ->check(CLI::IsMember({"isl", "isl+"}));
  app->add_option("-I", options->include_directories, "Folder searched by #include after the including file's")
      ->type_name("DIR")
      ->allow_extra_args(false);
  add_compiler_options(*app, options->compiler);
  app->add_option("--frame", options->frame, "Frame number (time = frame / 24)")->capture_default_str();
  app->add_option("--param", options->parameters, "Shader argument NAME=VALUE (repeatable)");
  app->add_option("-o", options->output, "Write the pass-list file (for render/triage --passes), not stdout")
      ->type_name("FILE.passes");
  return Command{app, [options] { return run_compile(*options); }};
}

}  // namespace mpshade::cli
