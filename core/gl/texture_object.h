// A scene texture uploaded to OpenGL as an RGBA32F texture with the image's filter and wrap mode.
//
// Scene textures are always binary32 on the GPU: they are inputs, exact by definition; the precision
// under test is that of the framebuffer and of the variables the compiler saves (DESIGN.md).
#pragma once

#include "core/scene/texture.h"

namespace mpshade::gl {

class TextureObject {
 public:
  explicit TextureObject(const scene::TextureImage& image);
  ~TextureObject();
  TextureObject(const TextureObject&) = delete;
  TextureObject& operator=(const TextureObject&) = delete;

  // Binds the texture to texture unit `unit`.
  void bind(int unit) const;
  unsigned id() const { return texture_; }

 private:
  unsigned texture_ = 0;
};

}  // namespace mpshade::gl
