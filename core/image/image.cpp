// The float RGBA image: construction and checked pixel access.
#include "core/image/image.h"

#include <string>

#include "core/support/internal_error.h"

namespace mpshade::image {

Image::Image(int width, int height, Rgba fill) : width_(width), height_(height) {
  MPSHADE_ASSERT(width > 0 && height > 0,
                 "image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  pixels_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

Rgba& Image::at(int x, int y) {
  MPSHADE_ASSERT(x >= 0 && x < width_ && y >= 0 && y < height_,
                 "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside a " + std::to_string(width_) +
                     "x" + std::to_string(height_) + " image");
  return pixels_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
}

const Rgba& Image::at(int x, int y) const { return const_cast<Image*>(this)->at(x, y); }

}  // namespace mpshade::image
