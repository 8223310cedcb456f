// The exit statuses every mpshade subcommand uses, so scripts can tell a failed check from a typo.
#pragma once

namespace mpshade::cli {

enum ExitCode : int {
  exit_success = 0,         // everything asked for was done and every check passed
  exit_failure = 1,         // a user error in an input (shader, scene, image) or a failed check
  exit_usage = 2,           // bad command line: unknown option, missing argument, bad option value
  exit_internal_error = 3,  // a bug in mpshade (core/support/internal_error.h)
};

}  // namespace mpshade::cli
