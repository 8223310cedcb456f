// The one OSMesa context of a test process, created before the first test and shared by all.
#pragma once

#include "core/gl/offscreen_context.h"

namespace mpshade::testing {

// The process's context; created on first use. A creation failure fails the calling test with the
// library's message rather than crashing the binary.
gl::OffscreenContext& gl_context();

}  // namespace mpshade::testing
