// The user-error channel: a problem in what the user gave (a file, an option, a scene, a limit the input
// exceeds), reported with the user's file:line:col or the option's name and what to do about it; exit 1.
//
// Every exception mpshade throws for a user's mistake derives from UserError (ImageFileError, SelectionError,
// InterpreterError, …), so that a handler that turns failures into "error: ..." lines catches exactly these.
// Internal errors (core/support/internal_error.h) deliberately do not derive from std::exception, so that no
// handler written for user errors, not even a broad `catch (const std::exception&)`, can swallow a bug.
#pragma once

#include <stdexcept>
#include <string>

namespace mpshade {

class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mpshade
