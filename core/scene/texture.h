// Texture images of the scene: the built-in procedural textures and the texel layout every oracle shares.
//
// A texture is a grid of RGBA fp32 texels, row 0 at t = 0 (the bottom, OpenGL's convention), column 0
// at s = 0. Sampling (texel centres at (i + 0.5)/width, nearest or bilinear, repeat or clamp) follows
// OpenGL and is implemented by the executor (GL itself) and the reference (refrender); the scene only
// owns the texels. Built-in textures make tests self-contained; their exact definitions are in
// core/scene/README.md ("Built-in textures") and the tests check them against those definitions.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mpshade::scene {

enum class TextureWrap { repeat, clamp_to_edge };
enum class TextureFilter { nearest, linear };

using Texel = std::array<float, 4>;

struct TextureImage {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<Texel> texels;  // width × height, row-major, bottom row first
  TextureWrap wrap = TextureWrap::repeat;
  TextureFilter filter = TextureFilter::linear;

  const Texel& at(int column, int row) const {
    return texels[static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(column)];
  }
};

// Resolves a texture name of a shader to its texels (built-in first, then files); nullopt if unknown.
using TextureResolver = std::function<std::optional<TextureImage>(const std::string& name)>;

// The built-in texture of that name, or nullopt if there is none.
std::optional<TextureImage> builtin_texture(std::string_view name);
// The names builtin_texture accepts, in the order of core/scene/README.md.
const std::vector<std::string_view>& builtin_texture_names();

// The hash behind the `noise` texture: a 32-bit integer mix (exact definition in the README), exposed
// so tests can rebuild the lattice independently.
unsigned noise_lattice_hash(unsigned x, unsigned y, unsigned seed);

}  // namespace mpshade::scene
