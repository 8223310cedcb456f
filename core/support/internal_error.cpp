// Formats internal errors so that they read "internal error: FILE:LINE: check 'COND' failed: DETAIL".
#include "core/support/internal_error.h"

namespace mpshade {

namespace {
std::string format_internal_error(const char* file, int line, const std::string& condition, const std::string& detail) {
  std::string message = "internal error: ";
  message += file;
  message += ":" + std::to_string(line) + ": check '" + condition + "' failed";
  if (!detail.empty()) message += ": " + detail;
  message += " (this is a bug in mpshade; please report it with the input that caused it)";
  return message;
}
}  // namespace

InternalError::InternalError(const char* file, int line, const std::string& condition, const std::string& detail)
    : message_(format_internal_error(file, line, condition, detail)), file_(file), line_(line) {}

void raise_internal_error(const char* file, int line, const char* condition, const std::string& detail) {
  throw InternalError(file, line, condition, detail);
}

}  // namespace mpshade
