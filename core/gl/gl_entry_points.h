// OpenGL entry points that Debian's libOSMesa does not export as symbols, fetched through
// OSMesaGetProcAddress on first use (the rest link directly; see gl_api.h).
#pragma once

#include <cstdint>

namespace mpshade::gl {

// glGetQueryObjectui64v(query, GL_QUERY_RESULT): waits for and returns a query's 64-bit result.
std::uint64_t query_result(unsigned query);

}  // namespace mpshade::gl
