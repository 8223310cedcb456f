// The built-in procedural textures, each written straight from its definition in core/scene/README.md.
#include "core/scene/texture.h"

#include <cmath>
#include <functional>

namespace mpshade::scene {

namespace {

using TexelFunction = std::function<Texel(int column, int row)>;

TextureImage make_texture(std::string name, int width, int height, TextureWrap wrap, const TexelFunction& texel) {
  TextureImage image{std::move(name), width, height, {}, wrap, TextureFilter::linear};
  image.texels.reserve(static_cast<size_t>(width) * static_cast<size_t>(height));
  for (int row = 0; row < height; ++row)
    for (int column = 0; column < width; ++column) image.texels.push_back(texel(column, row));
  return image;
}

Texel grey(float value) { return {value, value, value, 1}; }

constexpr int ramp_width = 4096;
constexpr int pattern_size = 64;
constexpr int square_size = 8;
constexpr int noise_size = 256;
constexpr int noise_cells = 16;
constexpr int bricks_size = 256;
constexpr int brick_width = 32;
constexpr int brick_height = 16;
constexpr int mortar_width = 2;
constexpr int sky_size = 256;

float noise_lattice_value(int x, int y) {
  unsigned wrapped_x = static_cast<unsigned>(((x % noise_cells) + noise_cells) % noise_cells);
  unsigned wrapped_y = static_cast<unsigned>(((y % noise_cells) + noise_cells) % noise_cells);
  // The top 24 bits of the hash as a fraction in [0, 1): exact in binary32.
  return static_cast<float>(noise_lattice_hash(wrapped_x, wrapped_y, 0) >> 8) / 16777216.0f;
}

Texel noise_texel(int column, int row) {
  double x = (column + 0.5) * noise_cells / noise_size, y = (row + 0.5) * noise_cells / noise_size;
  int cell_x = static_cast<int>(std::floor(x)), cell_y = static_cast<int>(std::floor(y));
  double fx = x - cell_x, fy = y - cell_y;
  double wx = fx * fx * (3 - 2 * fx), wy = fy * fy * (3 - 2 * fy);
  double bottom = noise_lattice_value(cell_x, cell_y) * (1 - wx) + noise_lattice_value(cell_x + 1, cell_y) * wx;
  double top = noise_lattice_value(cell_x, cell_y + 1) * (1 - wx) + noise_lattice_value(cell_x + 1, cell_y + 1) * wx;
  return grey(static_cast<float>(bottom * (1 - wy) + top * wy));
}

Texel bricks_texel(int column, int row) {
  int course = row / brick_height;
  int shifted = column + (course % 2 == 1 ? brick_width / 2 : 0);
  bool mortar = shifted % brick_width < mortar_width || row % brick_height < mortar_width;
  return mortar ? Texel{0.8f, 0.8f, 0.8f, 1} : Texel{0.6f, 0.2f, 0.1f, 1};
}

Texel sky_texel(int column, int row) {
  // A sphere map: texel centre → point on the unit disc → mirror-ball normal → reflected view ray.
  double x = 2 * (column + 0.5) / sky_size - 1, y = 2 * (row + 0.5) / sky_size - 1;
  double r2 = x * x + y * y;
  if (r2 > 1) return {0, 0, 0, 1};
  double nz = std::sqrt(1 - r2);
  double rx = 2 * nz * x, ry = 2 * nz * y, rz = 2 * nz * nz - 1;
  const double sun[3] = {0.3, 0.6, 0.7416198487095663};  // normalised (0.3, 0.6, √(1 − 0.45))
  if (rx * sun[0] + ry * sun[1] + rz * sun[2] > 0.995) return {3.0f, 3.0f, 2.7f, 1};
  if (ry < 0) return {0.35f, 0.3f, 0.25f, 1};
  auto mix = [ry](double horizon, double zenith) { return static_cast<float>(horizon + (zenith - horizon) * ry); };
  return {mix(0.85, 0.2), mix(0.9, 0.45), mix(1.0, 0.9), 1};
}

}  // namespace

unsigned noise_lattice_hash(unsigned x, unsigned y, unsigned seed) {
  // "lowbias32" integer mix of x + 65536·y + 0x9E3779B9·seed (all arithmetic modulo 2^32).
  unsigned h = x + 65536u * y + 0x9E3779B9u * seed;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

const std::vector<std::string_view>& builtin_texture_names() {
  static const std::vector<std::string_view> names = {"ramp",   "checker", "grid",  "noise",
                                                      "bricks", "sky",     "white", "black"};
  return names;
}

std::optional<TextureImage> builtin_texture(std::string_view name) {
  if (name == "ramp")
    return make_texture("ramp", ramp_width, 1, TextureWrap::clamp_to_edge,
                        [](int column, int) { return grey(static_cast<float>((column + 0.5) / ramp_width)); });
  if (name == "checker")
    return make_texture("checker", pattern_size, pattern_size, TextureWrap::repeat, [](int column, int row) {
      return grey(static_cast<float>((column / square_size + row / square_size) % 2));
    });
  if (name == "grid")
    return make_texture("grid", pattern_size, pattern_size, TextureWrap::repeat, [](int column, int row) {
      return grey(column % square_size == 0 || row % square_size == 0 ? 1.0f : 0.0f);
    });
  if (name == "noise") return make_texture("noise", noise_size, noise_size, TextureWrap::repeat, noise_texel);
  if (name == "bricks") return make_texture("bricks", bricks_size, bricks_size, TextureWrap::repeat, bricks_texel);
  if (name == "sky") return make_texture("sky", sky_size, sky_size, TextureWrap::clamp_to_edge, sky_texel);
  if (name == "white")
    return make_texture("white", 1, 1, TextureWrap::repeat, [](int, int) { return Texel{1, 1, 1, 1}; });
  if (name == "black")
    return make_texture("black", 1, 1, TextureWrap::repeat, [](int, int) { return Texel{0, 0, 0, 1}; });
  return std::nullopt;
}

}  // namespace mpshade::scene
