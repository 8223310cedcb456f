// Names and OpenGL formats of the framebuffer precisions.
#include "core/support/precision.h"

#include "core/support/internal_error.h"

namespace mpshade {

namespace {
// Values of the OpenGL enums, spelled here so that this vocabulary header needs no GL headers.
constexpr unsigned gl_rgba8 = 0x8058;
constexpr unsigned gl_rgba16f = 0x881A;
constexpr unsigned gl_rgba32f = 0x8814;
}  // namespace

std::string_view precision_name(Precision precision) {
  switch (precision) {
    case Precision::rgba8: return "rgba8";
    case Precision::fp16: return "fp16";
    case Precision::fp32: return "fp32";
  }
  MPSHADE_UNREACHABLE("unknown Precision value");
}

std::optional<Precision> parse_precision(std::string_view name) {
  for (Precision precision : all_precisions) {
    if (precision_name(precision) == name) return precision;
  }
  return std::nullopt;
}

unsigned precision_gl_internal_format(Precision precision) {
  switch (precision) {
    case Precision::rgba8: return gl_rgba8;
    case Precision::fp16: return gl_rgba16f;
    case Precision::fp32: return gl_rgba32f;
  }
  MPSHADE_UNREACHABLE("unknown Precision value");
}

long long bytes_per_texel(Precision precision) {
  switch (precision) {
    case Precision::rgba8: return 4;
    case Precision::fp16: return 8;
    case Precision::fp32: return 16;
  }
  return 16;
}

std::ostream& operator<<(std::ostream& out, Precision precision) { return out << precision_name(precision); }

bool precision_is_float(Precision precision) { return precision != Precision::rgba8; }

}  // namespace mpshade
