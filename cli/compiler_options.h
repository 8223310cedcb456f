// The compiler options `mpshade compile` and `mpshade render` share: how isl+ math is tabulated and what the
// pass selection minimises, declared once so that both commands spell and check them alike.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "core/select/gl12.h"
#include "core/select/target.h"

namespace mpshade::cli {

struct CompilerOptions {
  int lut_size = 0;  // 0: select::default_lut_size(precision)
  std::string cost_model = "passes";

  select::CostModel parsed_cost_model() const { return *select::parse_cost_model(cost_model); }
};

// Declares --target on `app`: one of select::target_names() (checked by CLI11), the help listing every target
// with its summary; and --limits (resource budgets per pass, select::ProgramLimits), which after parsing turns
// `target` into the configured name ("glsl:instructions=8", select::configured_target_name). Bad limits, or
// limits for a target that takes none (gl12), are usage errors naming --limits.
void add_target_option(CLI::App& app, std::string& target);
// Declares --limits alone (checked by select::parse_program_limits), its help ending in `help_tail`: what
// add_target_option adds, and what `mpshade perf partition` takes.
CLI::Option* add_limits_option(CLI::App& app, std::string& limits, const std::string& help_tail);

// Declares --lut-size and --cost-model on `app`, checked by CLI11 (bad values are usage errors, exit 2).
void add_compiler_options(CLI::App& app, CompilerOptions& options);

}  // namespace mpshade::cli
