// The shared compiler options (compiler_options.h).
#include "cli/compiler_options.h"

#include <memory>

namespace mpshade::cli {

CLI::Option* add_limits_option(CLI::App& app, std::string& limits, const std::string& help_tail) {
  return app
      .add_option("--limits", limits,
                  "Resource budgets of each pass, as ARB_fragment_program had them: any of instructions=N, "
                  "textures=T (texture units), temporaries=R, comma-separated" +
                      help_tail)
      ->type_name("KEY=N,...")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            auto parsed = select::parse_program_limits(text);
            if (const auto* problem = std::get_if<std::string>(&parsed)) return *problem;
            return "";
          },
          ""));
}

void add_target_option(CLI::App& app, std::string& target) {
  std::string help = "What the shaders compile for:";
  for (const select::Target* each : select::all_targets())
    help += " " + std::string(each->name()) + " (" + std::string(each->summary()) + ");";
  help.back() = '.';
  app.add_option("--target", target, help)->check(CLI::IsMember(select::target_names()))->capture_default_str();

  // --limits is checked as it is read, then folded into the target's name once every option is known (the order
  // of --target and --limits on the command line does not matter): "glsl" with instructions=8 becomes
  // "glsl:instructions=8", the configured target every later stage finds by that name.
  auto limits = std::make_shared<std::string>();
  add_limits_option(app, *limits,
                    "; a shader that does not fit is partitioned into several passes through textures, a varying "
                    "conditional or loop that does not fit into passes under stencil bits (target glsl only; "
                    "core/select/README.md)");
  app.parse_complete_callback([&target, limits] {
    if (limits->empty()) return;
    const select::Target* chosen = select::find_target(target);
    if (!chosen || !chosen->capabilities().takes_limits)
      throw CLI::ValidationError("--limits", "target " + target +
                                                 " takes no resource limits (its passes are fixed-function "
                                                 "operations); --limits is for --target glsl");
    target =
        select::configured_target_name(target, std::get<select::ProgramLimits>(select::parse_program_limits(*limits)));
  });
}

void add_compiler_options(CLI::App& app, CompilerOptions& options) {
  app.add_option("--lut-size", options.lut_size,
                 "Entries of each lookup table for isl+ math on varying values (default 256 at rgba8, 1024 "
                 "otherwise)")
      ->check(CLI::Range(2, 65536));
  app.add_option("--cost-model", options.cost_model,
                 "What the pass selection minimises: passes (the paper's count) or time (each pass kind's time "
                 "measured on llvmpipe, core/select/README.md)")
      ->check(CLI::IsMember({std::string(select::cost_model_name(select::CostModel::passes)),
                             std::string(select::cost_model_name(select::CostModel::estimated_time))}))
      ->capture_default_str();
}

}  // namespace mpshade::cli
