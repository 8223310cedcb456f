// Creates the OSMesa context, checks it is the GL the executor needs, and switches off colour clamping.
#include "core/gl/offscreen_context.h"

#include <atomic>
#include <vector>

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"
#include "core/gl/internal_program.h"
#include "core/support/internal_error.h"

namespace mpshade::gl {

namespace {
std::atomic<bool> context_exists{false};
const ContextInfo* current_info = nullptr;

std::string gl_string(GLenum name) {
  const GLubyte* text = glGetString(name);
  return text ? reinterpret_cast<const char*>(text) : std::string();
}
}  // namespace

struct OffscreenContext::State {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> window_pixel = std::vector<unsigned char>(4);
};

OffscreenContext::OffscreenContext() : state_(std::make_unique<State>()) {
  if (context_exists.exchange(true)) {
    throw GlError("OffscreenContext: a context already exists in this process; reuse it");
  }
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  state_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (state_->context == nullptr) {
    context_exists = false;
    throw GlError(
        "libOSMesa: OSMesaCreateContextAttribs failed to create an OpenGL 4.5 compatibility-profile "
        "context (is libosmesa6 from Mesa >= 20 installed? run ./ci/setup; LIBGL_ALWAYS_SOFTWARE and "
        "GALLIUM_DRIVER=llvmpipe select the software rasteriser)");
  }
  if (!OSMesaMakeCurrent(state_->context, state_->window_pixel.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(state_->context);
    context_exists = false;
    throw GlError("libOSMesa: OSMesaMakeCurrent failed for the 1x1 window buffer");
  }
  info_.renderer = gl_string(GL_RENDERER);
  info_.version = gl_string(GL_VERSION);
  info_.vendor = gl_string(GL_VENDOR);
  info_.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &info_.max_texture_size);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &info_.max_renderbuffer_size);
  glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &info_.max_texture_image_units);
  glGetIntegerv(GL_MAX_TEXTURE_UNITS, &info_.max_texture_units);
  glGetIntegerv(GL_MAX_FRAGMENT_UNIFORM_COMPONENTS, &info_.max_fragment_uniform_components);
  current_info = &info_;

  // Values outside [0,1] must reach float framebuffers untouched: clamping is the compiler's decision
  // (isl clamps explicitly), never the driver's.
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
  glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  check_gl_errors("OffscreenContext: glClampColor");
}

OffscreenContext::~OffscreenContext() {
  if (state_ && state_->context) release_shared_programs();  // while the context is still current
  if (state_ && state_->context) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(state_->context);
  }
  current_info = nullptr;
  context_exists = false;
}

const ContextInfo& current_context_info() {
  MPSHADE_ASSERT(current_info != nullptr, "current_context_info() without an OffscreenContext");
  return *current_info;
}

}  // namespace mpshade::gl
