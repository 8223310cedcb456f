// Looks up unexported GL entry points once and calls them.
#include "core/gl/gl_entry_points.h"

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"

namespace mpshade::gl {

std::uint64_t query_result(unsigned query) {
  using Function = void (*)(GLuint, GLenum, GLuint64*);
  static const Function get_query_object = reinterpret_cast<Function>(OSMesaGetProcAddress("glGetQueryObjectui64v"));
  if (get_query_object == nullptr)
    throw GlError("libOSMesa: OSMesaGetProcAddress(\"glGetQueryObjectui64v\") returned no function");
  GLuint64 value = 0;
  get_query_object(query, GL_QUERY_RESULT, &value);
  return value;
}

}  // namespace mpshade::gl
