// The internal-error channel: a broken invariant of mpshade itself, never a user mistake.
//
// User errors (bad shaders, bad options) are diagnostics with the user's file:line:col, or a UserError
// (core/support/user_error.h). An internal
// error is a bug in mpshade: it names mpshade's own source file and line and the failed condition, so
// that the report can be acted on, and the command exits with status 3 (see cli/exit_codes.h).
#pragma once

#include <string>

namespace mpshade {

// Not a std::exception on purpose: handlers of user errors (`catch (const UserError&)`, and any broad
// `catch (const std::exception&)`) must never catch a bug and report it as the user's mistake. Only
// main() and the test harnesses catch InternalError, and they exit 3 (or abort) with what() as the report.
class InternalError {
 public:
  InternalError(const char* file, int line, const std::string& condition, const std::string& detail);
  const char* what() const noexcept { return message_.c_str(); }
  const char* file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string message_;
  const char* file_;
  int line_;
};

// Throws InternalError for the given location; [[noreturn]] so that callers need no dummy returns.
[[noreturn]] void raise_internal_error(const char* file, int line, const char* condition, const std::string& detail);

}  // namespace mpshade

// MPSHADE_ASSERT(condition, detail): checked in every build type, because a silently wrong image is
// worse than a stopped run. `detail` is any expression convertible to std::string.
#define MPSHADE_ASSERT(condition, detail)                                                        \
  do {                                                                                           \
    if (!(condition)) ::mpshade::raise_internal_error(__FILE__, __LINE__, #condition, (detail)); \
  } while (false)

#define MPSHADE_UNREACHABLE(detail) ::mpshade::raise_internal_error(__FILE__, __LINE__, "unreachable", (detail))
