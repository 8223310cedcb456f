// The shared compiler options (compiler_options.h).
#include "cli/compiler_options.h"

namespace mpshade::cli {

void add_target_option(CLI::App& app, std::string& target) {
  std::string help = "What the shaders compile for:";
  for (const select::Target* each : select::all_targets())
    help += " " + std::string(each->name()) + " (" + std::string(each->summary()) + ");";
  help.back() = '.';
  app.add_option("--target", target, help)->check(CLI::IsMember(select::target_names()))->capture_default_str();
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
