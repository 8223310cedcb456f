// Parsing of the textual scene settings shared by the command line (--size, --light, --param, …) and
// the test-file reader, so both accept exactly the same spellings and report the same errors.
//
// Each parser returns the value or an error message that says what was expected; callers prefix it
// with the option name or the file:line it came from.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "core/scene/scene.h"

namespace mpshade::scene {

template <typename T>
using Parsed = std::variant<T, std::string>;  // the value, or what was wrong

struct ImageSize {
  int width = 0;
  int height = 0;
};

// "WxH" with 1 ≤ W, H ≤ 16384, e.g. "64x64".
Parsed<ImageSize> parse_image_size(std::string_view text);
// "NAME=VALUE" with NAME an identifier; the value is kept as text until bound to the shader.
Parsed<ParameterSetting> parse_parameter_setting(std::string_view text);
// One of the geometry names.
Parsed<GeometryKind> parse_geometry_setting(std::string_view text);
// A light: "ambient[:R,G,B]", "distant:X,Y,Z[:R,G,B]" (direction toward the light) or
// "point:X,Y,Z[:R,G,B]" (position); the colour defaults to 1,1,1 (0.1,0.1,0.1 for ambient).
Parsed<Light> parse_light_setting(std::string_view text);
// Comma-separated numbers, exactly `count` of them, e.g. "1,0.5,0".
Parsed<std::vector<double>> parse_numbers(std::string_view text, size_t count);

}  // namespace mpshade::scene
