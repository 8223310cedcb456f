// How a subcommand plugs into the mpshade command line.
//
// Each subcommand lives in its own cli/command_NAME.cpp and exports one add_NAME_command function that
// declares its options on a CLI11 subcommand and returns the action to run after a successful parse.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace mpshade::cli {

struct Command {
  CLI::App* app = nullptr;   // the subcommand, owned by the parent CLI::App
  std::function<int()> run;  // returns an ExitCode (cli/exit_codes.h)
};

Command add_check_command(CLI::App& parent);
Command add_compile_command(CLI::App& parent);
Command add_render_command(CLI::App& parent);
Command add_ref_command(CLI::App& parent);
Command add_diff_command(CLI::App& parent);
Command add_conform_command(CLI::App& parent);
Command add_compare_runs_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_perf_command(CLI::App& parent);
Command add_info_command(CLI::App& parent);
Command add_triage_command(CLI::App& parent);

}  // namespace mpshade::cli
