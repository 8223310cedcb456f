// Creates and reads the framebuffer objects of each precision.
#include "core/gl/render_target.h"

#include <string>

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"

namespace mpshade::gl {

namespace {
std::string framebuffer_status_name(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_COMPLETE: return "complete";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    default: return "status " + std::to_string(status);
  }
}
}  // namespace

RenderTarget::RenderTarget(Precision precision, int width, int height)
    : precision_(precision), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw GlError("RenderTarget: size must be positive");
  glGenTextures(1, &colour_texture_);
  glBindTexture(GL_TEXTURE_2D, colour_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(precision_gl_internal_format(precision)), width, height, 0, GL_RGBA,
               GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);

  glGenRenderbuffers(1, &depth_stencil_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_stencil_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);

  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_texture_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_stencil_);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  check_gl_errors(std::string("RenderTarget: creating a ") + std::string(precision_name(precision)) + " framebuffer");
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError(std::string("RenderTarget: ") + std::string(precision_name(precision)) + " framebuffer of " +
                  std::to_string(width) + "x" + std::to_string(height) +
                  " is incomplete: " + framebuffer_status_name(status));
  }
}

RenderTarget::~RenderTarget() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteRenderbuffers(1, &depth_stencil_);
  glDeleteTextures(1, &colour_texture_);
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

std::vector<Rgba> RenderTarget::read_pixels() const {
  std::vector<Rgba> pixels(static_cast<size_t>(width_) * static_cast<size_t>(height_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, pixels.data());
  check_gl_errors("RenderTarget::read_pixels: glReadPixels");
  return pixels;
}

Rgba RenderTarget::read_pixel(int x, int y) const {
  Rgba pixel;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glReadPixels(x, y, 1, 1, GL_RGBA, GL_FLOAT, &pixel);
  check_gl_errors("RenderTarget::read_pixel: glReadPixels");
  return pixel;
}

int RenderTarget::stencil_bits() const {
  GLint bits = 0;
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE,
                                        &bits);
  check_gl_errors("RenderTarget::stencil_bits");
  return bits;
}

}  // namespace mpshade::gl
