// Framebuffer store emulation for rgba8, binary16 (round toward zero, as llvmpipe) and binary32.
#include "refrender/format_emulation.h"

#include <cmath>

#include "core/support/internal_error.h"

namespace mpshade::reference {

double binary16_toward_zero(float value) {
  if (std::isnan(value) || std::isinf(value)) return value;
  double magnitude = std::abs(static_cast<double>(value));
  constexpr double largest_finite = 65504;
  if (magnitude >= largest_finite) return std::copysign(largest_finite, value);
  // binary16 has 10 fraction bits; below 2^-14 the spacing is fixed at 2^-24 (subnormals).
  int exponent = magnitude > 0 ? std::ilogb(magnitude) : -14;
  if (exponent < -14) exponent = -14;
  double spacing = std::ldexp(1.0, exponent - 10);
  return std::copysign(std::trunc(magnitude / spacing) * spacing, value);
}

double unorm8_store(float value) {
  if (std::isnan(value)) return 0;
  double clamped = std::fmin(1.0, std::fmax(0.0, static_cast<double>(value)));
  return std::floor(clamped * 255.0 + 0.5) / 255.0;
}

double emulate_framebuffer_store(Precision precision, float value) {
  switch (precision) {
    case Precision::rgba8: return unorm8_store(value);
    case Precision::fp16: return binary16_toward_zero(value);
    case Precision::fp32: return value;
  }
  MPSHADE_UNREACHABLE("unknown Precision");
}

}  // namespace mpshade::reference
