// OpenGL's texture sampling rules on the CPU, in fp64: the reference's and the simulator's `texture()`.
//
// The rules are those of the OpenGL 4.5 specification, section 8.14 (minification without mipmaps):
// with u = s·width, nearest takes texel ⌊u⌋; linear takes texels ⌊u − ½⌋ and ⌊u − ½⌋ + 1 with weight
// frac(u − ½); indices then wrap (repeat: modulo the size; clamp-to-edge: clamped into [0, size − 1]).
// The same in t. conformance/unit/refrender/texture_sampling_test.cpp checks llvmpipe against this.
#pragma once

#include <array>

#include "core/scene/texture.h"

namespace mpshade::reference {

using Colour = std::array<double, 4>;

// Samples with the image's own filter and wrap mode.
Colour sample_texture(const scene::TextureImage& image, double s, double t);
// Samples with the given filter and wrap mode.
Colour sample_texture(const scene::TextureImage& image, double s, double t, scene::TextureFilter filter,
                      scene::TextureWrap wrap);

}  // namespace mpshade::reference
