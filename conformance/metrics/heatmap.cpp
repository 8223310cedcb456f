// The magma-like heatmap (definition in heatmap.h).
#include "conformance/metrics/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/image/srgb.h"

namespace mpshade::metrics {

namespace {

// matplotlib's magma sampled at 0, 1/8, …, 1, as 8-bit sRGB.
constexpr std::array<std::uint32_t, 9> magma_samples = {0x000004, 0x1D1147, 0x51127C, 0x822681, 0xB63679,
                                                        0xE65164, 0xFB8861, 0xFEC287, 0xFCFDBF};

double channel_of(std::uint32_t colour, int channel) { return ((colour >> (16 - 8 * channel)) & 0xFF) / 255.0; }

}  // namespace

std::array<double, 3> heatmap_colour(double v) {
  const double clamped = std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
  const double position = clamped * (magma_samples.size() - 1);
  const std::size_t lower = std::min(static_cast<std::size_t>(position), magma_samples.size() - 2);
  const double fraction = position - static_cast<double>(lower);
  std::array<double, 3> colour{};
  for (int channel = 0; channel < 3; ++channel) {
    const double from = channel_of(magma_samples[lower], channel), to = channel_of(magma_samples[lower + 1], channel);
    colour[channel] = from + fraction * (to - from);
  }
  return colour;
}

image::Image heatmap_image(const Plane& error_map) {
  image::Image result(error_map.width, error_map.height);
  for (std::size_t index = 0; index < error_map.values.size(); ++index) {
    const std::array<double, 3> colour = heatmap_colour(error_map.values[index]);
    result.pixels()[index] = {static_cast<float>(image::srgb_decode(colour[0])),
                              static_cast<float>(image::srgb_decode(colour[1])),
                              static_cast<float>(image::srgb_decode(colour[2])), 1.0f};
  }
  return result;
}

}  // namespace mpshade::metrics
