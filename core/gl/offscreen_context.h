// The process's one offscreen OpenGL context: OSMesa on Mesa's llvmpipe, GL 4.5 compatibility profile.
//
// All rendering goes into framebuffer objects (core/gl/render_target.h), so the context's own window
// buffer is a single pixel. Creating a second context in one process is a usage error: every tool
// reuses the one context across shaders, scenes and test cases.
#pragma once

#include <memory>
#include <string>

namespace mpshade::gl {

struct ContextInfo {
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;   // GL_VERSION
  std::string vendor;    // GL_VENDOR
  std::string glsl_version;
  int max_texture_size = 0;
  int max_renderbuffer_size = 0;
  int max_texture_image_units = 0;  // GL_MAX_TEXTURE_IMAGE_UNITS: samplers one fragment program may read
  int max_texture_units = 0;        // GL_MAX_TEXTURE_UNITS: fixed-function texture units (texture-environment stages)
  int max_fragment_uniform_components = 0;  // GL_MAX_FRAGMENT_UNIFORM_COMPONENTS: one fragment program's uniforms
};

class OffscreenContext {
 public:
  // Creates the context and makes it current on this thread; throws GlError naming the library and
  // the call that failed (e.g. OSMesaCreateContextAttribs) when OSMesa cannot provide GL 4.5.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  const ContextInfo& info() const { return info_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  ContextInfo info_;
};

// The limits and names of the process's context; requires one to exist (an internal error otherwise). Lets
// callers check user-reachable GL limits (GL_MAX_TEXTURE_SIZE) before any GL call that would fail on them.
const ContextInfo& current_context_info();

}  // namespace mpshade::gl
