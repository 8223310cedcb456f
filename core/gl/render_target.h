// An offscreen framebuffer object at one precision: a colour texture plus a depth/stencil buffer.
//
// This is the "SIMD register file" of the multipass model: every pass reads and writes it. The colour
// attachment is a texture so that CopyTexPass and dependent reads can sample it.
#pragma once

#include <vector>

#include "core/support/precision.h"

namespace mpshade::gl {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
};

class RenderTarget {
 public:
  // Requires a current OffscreenContext. Throws GlError when the framebuffer is incomplete.
  RenderTarget(Precision precision, int width, int height);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  // Binds the framebuffer for drawing and reading and sets the viewport to cover it.
  void bind() const;
  // Reads the whole colour attachment as RGBA floats, bottom row first (OpenGL order).
  std::vector<Rgba> read_pixels() const;
  // Reads one pixel (x from the left, y from the bottom).
  Rgba read_pixel(int x, int y) const;
  // Bits of stencil the depth/stencil attachment really has.
  int stencil_bits() const;

  Precision precision() const { return precision_; }
  int width() const { return width_; }
  int height() const { return height_; }
  unsigned colour_texture() const { return colour_texture_; }

 private:
  Precision precision_;
  int width_;
  int height_;
  unsigned framebuffer_ = 0;
  unsigned colour_texture_ = 0;
  unsigned depth_stencil_ = 0;
};

}  // namespace mpshade::gl
