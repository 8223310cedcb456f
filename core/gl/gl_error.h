// OpenGL failures as exceptions that say which call failed and why.
#pragma once

#include <stdexcept>
#include <string>

namespace mpshade::gl {

// A failure of the OpenGL implementation or of its set-up (no context, incomplete framebuffer, a
// glGetError code after a call). The message names the library or the GL call.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The symbolic name of a glGetError code, e.g. "GL_INVALID_ENUM".
std::string gl_error_name(unsigned code);

// Throws GlError naming `what` when glGetError reports errors (all pending codes are drained).
void check_gl_errors(const std::string& what);

}  // namespace mpshade::gl
