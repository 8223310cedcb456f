// The exit statuses every mpshade subcommand uses, so scripts can tell a failed check from a typo.
#pragma once

#include <cstdio>
#include <string>

namespace mpshade::cli {

enum ExitCode : int {
  exit_success = 0,         // everything asked for was done and every check passed
  exit_failure = 1,         // a user error in an input (shader, scene, image) or a failed check
  exit_usage = 2,           // bad command line: unknown option, missing argument, bad option value
  exit_internal_error = 3,  // a bug in mpshade (core/support/internal_error.h)
};

// A usage error found after parsing (two options that exclude each other, a missing input): the one "error:"
// line and the one "hint:" line every subcommand prints, as main() does for CLI11's own parse errors.
inline int report_usage_error(const std::string& subcommand, const std::string& message) {
  std::fprintf(stderr, "mpshade %s: error: %s\nhint: run 'mpshade %s --help' for the options it takes\n",
               subcommand.c_str(), message.c_str(), subcommand.c_str());
  return exit_usage;
}

}  // namespace mpshade::cli
