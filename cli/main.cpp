// mpshade: the command-line entry point. Parses the command line, runs one subcommand, maps failures
// to exit codes: 2 for usage errors (with a one-line hint), 3 for internal errors, 1 for everything else.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/support/build_info.h"
#include "core/support/internal_error.h"

namespace {

// CLI11 reports usage errors in several shapes; we print one "error:" line and one hint line.
int report_usage_error(const CLI::App& app, const CLI::ParseError& error) {
  const CLI::App* failed = &app;
  // The deepest subcommand that was being parsed owns the options the user got wrong.
  for (const CLI::App* sub : app.get_subcommands()) {
    if (sub->parsed()) failed = sub;
  }
  std::string where = failed == &app ? "mpshade" : "mpshade " + failed->get_name();
  std::fprintf(stderr, "%s: error: %s\n", where.c_str(), error.what());
  std::fprintf(stderr, "hint: run '%s --help' for the options it takes\n", where.c_str());
  return mpshade::cli::exit_usage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mpshade::cli;
  CLI::App app{
      "mpshade: compiles ISL shaders into OpenGL rendering passes, runs them on OSMesa at rgba8, fp16 and\n"
      "fp32, and checks every image against a scalar CPU reference.",
      "mpshade"};
  // At most one subcommand; "none" is reported by us after parsing, so that CLI11 first names any
  // unexpected argument (its "subcommand required" check would otherwise hide it).
  app.require_subcommand(0, 1);
  app.fallthrough(false);
  app.set_version_flag(
      "--version", std::string("mpshade ") + mpshade::build_version() + " (commit " + mpshade::build_commit() + ")");
  app.footer("Run 'mpshade SUBCOMMAND --help' for the options of one subcommand.");

  std::vector<Command> commands = {
      add_check_command(app), add_compile_command(app), add_render_command(app), add_ref_command(app),
      add_diff_command(app),  add_conform_command(app), add_sweep_command(app),  add_perf_command(app),
      add_info_command(app),  add_triage_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    return report_usage_error(app, error);
  }

  try {
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    std::fprintf(stderr, "mpshade: error: no subcommand given\nhint: run 'mpshade --help'\n");
    return exit_usage;
  } catch (const mpshade::InternalError& error) {
    std::fprintf(stderr, "mpshade: %s\n", error.what());
    return exit_internal_error;
  } catch (const std::exception& error) {
    // Every expected failure is reported by the subcommand itself; reaching here is still not a crash.
    std::fprintf(stderr, "mpshade: error: %s\n", error.what());
    return exit_failure;
  }
}
