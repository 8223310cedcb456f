// The three framebuffer precisions and what each does to a value written into it.
//
// These are the semantics every oracle agrees on (docs/ARCHITECTURE.md, "Precision semantics"):
// rgba8 clamps to [0,1] and rounds to k/255; fp16 stores IEEE binary16; fp32 stores IEEE binary32.
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace mpshade {

enum class Precision { rgba8, fp16, fp32 };

inline constexpr std::array<Precision, 3> all_precisions = {Precision::rgba8, Precision::fp16, Precision::fp32};

// "rgba8", "fp16", "fp32".
std::string_view precision_name(Precision precision);
// Parses a name as printed by precision_name; nullopt for anything else.
std::optional<Precision> parse_precision(std::string_view name);
// The OpenGL sized internal format: GL_RGBA8, GL_RGBA16F or GL_RGBA32F.
unsigned precision_gl_internal_format(Precision precision);
// Whether the format can hold values outside [0,1] (fp16 and fp32 can; rgba8 cannot).
bool precision_is_float(Precision precision);
// Bytes of one RGBA texel in the format (4, 8, 16): for memory budgets and estimates.
long long bytes_per_texel(Precision precision);
// Prints the name (for test output and messages).
std::ostream& operator<<(std::ostream& out, Precision precision);

}  // namespace mpshade
