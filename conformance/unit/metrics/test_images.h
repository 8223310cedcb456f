// Small images the metric tests build, shared with flip_oracle.py (which builds the same ones in Python).
#pragma once

#include <cstdint>

#include "core/image/image.h"

namespace mpshade::metrics::testing {

inline image::Image constant_image(int width, int height, float r, float g, float b) {
  return image::Image(width, height, {r, g, b, 1.0f});
}

// The LCG of flip_oracle.py: state ← (1103515245·state + 12345) mod 2³¹, each channel scale·state/2³¹,
// pixels in row order, channels R, G, B.
inline image::Image lcg_image(int width, int height, std::uint64_t seed, double scale) {
  image::Image result(width, height);
  std::uint64_t state = seed;
  for (image::Rgba& pixel : result.pixels()) {
    for (float* channel : {&pixel.r, &pixel.g, &pixel.b}) {
      state = (1103515245u * state + 12345u) % (1u << 31);
      *channel = static_cast<float>(scale * static_cast<double>(state) / static_cast<double>(1u << 31));
    }
  }
  return result;
}

}  // namespace mpshade::metrics::testing
