// Uploads texel images with the OpenGL sampler state their filter and wrap mode name.
#include "core/gl/texture_object.h"

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"

namespace mpshade::gl {

TextureObject::TextureObject(const scene::TextureImage& image) {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT, image.texels.data());
  GLint filter = image.filter == scene::TextureFilter::nearest ? GL_NEAREST : GL_LINEAR;
  GLint wrap = image.wrap == scene::TextureWrap::repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  glBindTexture(GL_TEXTURE_2D, 0);
  check_gl_errors("TextureObject: uploading texture '" + image.name + "'");
}

TextureObject::~TextureObject() { glDeleteTextures(1, &texture_); }

void TextureObject::bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  glBindTexture(GL_TEXTURE_2D, texture_);
}

}  // namespace mpshade::gl
