// Turns glGetError codes into GlError exceptions with readable names.
#include "core/gl/gl_error.h"

#include "core/gl/gl_api.h"

namespace mpshade::gl {

std::string gl_error_name(unsigned code) {
  switch (code) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    default:
      return "GL error 0x" + [code] {
        static const char digits[] = "0123456789ABCDEF";
        std::string hex;
        for (int shift = 12; shift >= 0; shift -= 4) hex += digits[(code >> shift) & 0xF];
        return hex;
      }();
  }
}

void check_gl_errors(const std::string& what) {
  std::string names;
  // glGetError returns one pending code at a time; a bounded loop guards against a broken driver
  // that never stops reporting.
  for (int drained = 0; drained < 32; ++drained) {
    GLenum code = glGetError();
    if (code == GL_NO_ERROR) break;
    if (!names.empty()) names += ", ";
    names += gl_error_name(code);
  }
  if (!names.empty()) throw GlError(what + ": " + names);
}

}  // namespace mpshade::gl
