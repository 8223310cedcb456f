// mpshade: the command-line entry point. Parses the command line, runs one subcommand, maps failures
// to exit codes (docs/ARCHITECTURE.md, "Errors"): 2 for usage errors (with a one-line hint), 1 for user
// errors (mpshade::UserError) and driver failures (gl::GlError), 3 for internal errors and for any other
// exception, since an exception no handler expected is a bug of mpshade, not a mistake of the user.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/gl/gl_error.h"
#include "core/support/build_info.h"
#include "core/support/internal_error.h"
#include "core/support/resource_limits.h"
#include "core/support/user_error.h"

namespace {

// CLI11 reports usage errors in several shapes; we print one "error:" line and one hint line.
int report_usage_error(const CLI::App& app, const CLI::ParseError& error) {
  // The deepest subcommand that was being parsed owns the options the user got wrong ("mpshade perf check").
  const CLI::App* failed = &app;
  std::string where = "mpshade";
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : failed->get_subcommands()) {
      if (!sub->parsed()) continue;
      failed = sub;
      where += " " + sub->get_name();
      deeper = true;
      break;
    }
  }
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
      add_check_command(app), add_compile_command(app), add_render_command(app),       add_ref_command(app),
      add_diff_command(app),  add_conform_command(app), add_compare_runs_command(app), add_sweep_command(app),
      add_perf_command(app),  add_info_command(app),    add_triage_command(app),
  };

  // The input and memory bounds (core/support/resource_limits.h) apply to every subcommand alike.
  const CLI::Validator positive_megabytes(
      [](const std::string& text) -> std::string {
        double value = 0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !(value > 0) || value > 1e9)
          return "expected a number of MiB above 0 (and at most 1e9), got '" + text + "'";
        return "";
      },
      "MIB");
  for (const Command& command : commands) {
    command.app
        ->add_option_function<double>(
            "--max-input-mb",
            [](double megabytes) { mpshade::set_max_input_bytes(static_cast<std::uint64_t>(megabytes * (1 << 20))); },
            "Refuse input files larger than this, in MiB (default " +
                std::to_string(mpshade::default_max_input_bytes >> 20) + ")")
        ->check(positive_megabytes);
    command.app
        ->add_option_function<double>(
            "--max-memory-mb",
            [](double megabytes) { mpshade::set_max_memory_bytes(static_cast<std::uint64_t>(megabytes * (1 << 20))); },
            "Refuse images and tables estimated to need more memory than this, in MiB (default " +
                std::to_string(mpshade::default_max_memory_bytes >> 20) + ")")
        ->check(positive_megabytes);
  }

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
  } catch (const mpshade::UserError& error) {
    // Subcommands report their expected failures themselves; one that escapes is still the user's.
    std::fprintf(stderr, "mpshade: error: %s\n", error.what());
    return exit_failure;
  } catch (const mpshade::gl::GlError& error) {
    std::fprintf(stderr, "mpshade: error: OpenGL failed: %s\n", error.what());
    return exit_failure;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "mpshade: error: out of memory\nhint: give a smaller --size or table, or free memory; the "
                 "estimates behind --max-memory-mb did not foresee this (please report it)\n");
    return exit_failure;
  } catch (const std::exception& error) {
    std::fprintf(stderr,
                 "mpshade: internal error: unexpected exception: %s (this is a bug in mpshade; please report it "
                 "with the input that caused it)\n",
                 error.what());
    return exit_internal_error;
  }
}
