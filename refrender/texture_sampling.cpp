// The OpenGL sampling rules (GL 4.5 §8.14) written out for the reference, in fp64.
#include "refrender/texture_sampling.h"

#include <cmath>

namespace mpshade::reference {

namespace {

int wrap_index(long long index, int size, scene::TextureWrap wrap) {
  if (wrap == scene::TextureWrap::repeat) {
    long long wrapped = index % size;
    return static_cast<int>(wrapped < 0 ? wrapped + size : wrapped);
  }
  if (index < 0) return 0;
  if (index >= size) return size - 1;
  return static_cast<int>(index);
}

// ⌊x⌋ as an integer index; NaN and huge coordinates map to index 0 so they cannot overflow (the
// result is then whatever texel 0 holds, as a GPU gives some texel: never undefined behaviour).
long long floor_index(double x) {
  if (!(std::abs(x) < 1e15)) return 0;
  return static_cast<long long>(std::floor(x));
}

Colour texel(const scene::TextureImage& image, int column, int row) {
  const scene::Texel& value = image.at(column, row);
  return {value[0], value[1], value[2], value[3]};
}

}  // namespace

Colour sample_texture(const scene::TextureImage& image, double s, double t) {
  return sample_texture(image, s, t, image.filter, image.wrap);
}

Colour sample_texture(const scene::TextureImage& image, double s, double t, scene::TextureFilter filter,
                      scene::TextureWrap wrap) {
  double u = s * image.width, v = t * image.height;
  if (filter == scene::TextureFilter::nearest) {
    return texel(image, wrap_index(floor_index(u), image.width, wrap), wrap_index(floor_index(v), image.height, wrap));
  }
  long long i0 = floor_index(u - 0.5), j0 = floor_index(v - 0.5);
  double alpha = (u - 0.5) - std::floor(u - 0.5), beta = (v - 0.5) - std::floor(v - 0.5);
  if (!std::isfinite(alpha)) alpha = 0;
  if (!std::isfinite(beta)) beta = 0;
  int column0 = wrap_index(i0, image.width, wrap), column1 = wrap_index(i0 + 1, image.width, wrap);
  int row0 = wrap_index(j0, image.height, wrap), row1 = wrap_index(j0 + 1, image.height, wrap);
  Colour a = texel(image, column0, row0), b = texel(image, column1, row0);
  Colour c = texel(image, column0, row1), d = texel(image, column1, row1);
  Colour result{};
  for (size_t k = 0; k < 4; ++k) {
    result[k] =
        (1 - alpha) * (1 - beta) * a[k] + alpha * (1 - beta) * b[k] + (1 - alpha) * beta * c[k] + alpha * beta * d[k];
  }
  return result;
}

}  // namespace mpshade::reference
