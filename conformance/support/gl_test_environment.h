// The one OSMesa context of a test process, created before the first test and shared by all.
#pragma once

#include "core/gl/offscreen_context.h"

namespace mpshade::testing {

// The process's context; created on first use. A creation failure fails the calling test with the
// library's message rather than crashing the binary.
gl::OffscreenContext& gl_context();

// The vertex shader of a full-screen triangle strip of four vertices (no vertex buffers needed).
extern const char* const full_screen_vertex_source;

// Draws the full-screen strip with whatever program and state are current.
void draw_full_screen();

}  // namespace mpshade::testing
