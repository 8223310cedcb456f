// Lazily creates the shared OSMesa context for GoogleTest suites.
#include "conformance/support/gl_test_environment.h"

#include <memory>

#include "core/gl/gl_api.h"

namespace mpshade::testing {

gl::OffscreenContext& gl_context() {
  static std::unique_ptr<gl::OffscreenContext> context = std::make_unique<gl::OffscreenContext>();
  return *context;
}

const char* const full_screen_vertex_source =
    "#version 450 core\nconst vec2 corners[4] = vec2[](vec2(-1,-1), vec2(1,-1), vec2(-1,1), vec2(1,1));\n"
    "void main() { gl_Position = vec4(corners[gl_VertexID], 0, 1); }\n";

void draw_full_screen() {
  GLuint vertex_array = 0;
  glGenVertexArrays(1, &vertex_array);
  glBindVertexArray(vertex_array);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vertex_array);
}

}  // namespace mpshade::testing
