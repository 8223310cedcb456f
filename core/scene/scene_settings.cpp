// The scene-setting parsers: strict (the whole text must be consumed), with messages that say what fits.
#include "core/scene/scene_settings.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace mpshade::scene {

namespace {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

std::optional<double> parse_number(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  double value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace

Parsed<std::vector<double>> parse_numbers(std::string_view text, size_t count) {
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    size_t comma = text.find(',', start);
    std::string_view piece =
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    std::optional<double> value = parse_number(piece);
    if (!value) return "expected " + std::to_string(count) + " comma-separated numbers, got " + quoted(text);
    values.push_back(*value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    return "expected " + std::to_string(count) + " comma-separated numbers, got " + std::to_string(values.size()) +
           " in " + quoted(text);
  return values;
}

Parsed<ImageSize> parse_image_size(std::string_view text) {
  size_t x = text.find('x');
  auto dimension = [](std::string_view part) -> std::optional<int> {
    if (part.empty() || part.size() > 5) return std::nullopt;
    int value = 0;
    auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (error != std::errc() || end != part.data() + part.size() || value < 1 || value > 16384) return std::nullopt;
    return value;
  };
  if (x == std::string_view::npos) return "expected WIDTHxHEIGHT such as 64x64, got " + quoted(text);
  std::optional<int> width = dimension(text.substr(0, x)), height = dimension(text.substr(x + 1));
  if (!width || !height) return "expected WIDTHxHEIGHT with each between 1 and 16384, got " + quoted(text);
  return ImageSize{*width, *height};
}

Parsed<ParameterSetting> parse_parameter_setting(std::string_view text) {
  size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0)
    return "expected NAME=VALUE such as threshold=0.5, got " + quoted(text);
  std::string_view name = text.substr(0, equals);
  bool identifier = std::isalpha(static_cast<unsigned char>(name.front())) || name.front() == '_';
  for (char c : name) identifier = identifier && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!identifier) return "parameter name " + quoted(name) + " is not an identifier";
  if (equals + 1 >= text.size()) return "parameter " + quoted(name) + " has no value after '='";
  return ParameterSetting{std::string(name), std::string(text.substr(equals + 1))};
}

Parsed<GeometryKind> parse_geometry_setting(std::string_view text) {
  if (std::optional<GeometryKind> kind = parse_geometry(text)) return *kind;
  return "unknown geometry " + quoted(text) + "; choose one of " + geometry_names();
}

Parsed<Light> parse_light_setting(std::string_view text) {
  size_t colon = text.find(':');
  std::string_view kind = text.substr(0, colon);
  std::string_view rest = colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
  size_t second = rest.find(':');
  std::string_view place = rest.substr(0, second);
  std::string_view colour_text = second == std::string_view::npos ? std::string_view() : rest.substr(second + 1);
  auto colour = [&](Vec3 fallback) -> Parsed<Vec3> {
    if (colour_text.empty()) return fallback;
    Parsed<std::vector<double>> rgb = parse_numbers(colour_text, 3);
    if (auto* error = std::get_if<std::string>(&rgb)) return "light colour: " + *error;
    const auto& v = std::get<std::vector<double>>(rgb);
    return Vec3{v[0], v[1], v[2]};
  };
  if (kind == "ambient") {
    colour_text = rest;  // ambient has no placement: "ambient:R,G,B"
    Parsed<Vec3> c = colour({0.1, 0.1, 0.1});
    if (auto* error = std::get_if<std::string>(&c)) return *error;
    Light light;
    light.kind = LightKind::ambient;
    light.colour = std::get<Vec3>(c);
    return light;
  }
  if (kind != "distant" && kind != "point")
    return "unknown light " + quoted(text) + "; write ambient[:R,G,B], distant:X,Y,Z[:R,G,B] or point:X,Y,Z[:R,G,B]";
  Parsed<std::vector<double>> xyz = parse_numbers(place, 3);
  if (auto* error = std::get_if<std::string>(&xyz)) return std::string(kind) + " light placement: " + *error;
  const auto& p = std::get<std::vector<double>>(xyz);
  Parsed<Vec3> c = colour({1, 1, 1});
  if (auto* error = std::get_if<std::string>(&c)) return *error;
  if (kind == "distant") {
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) return "distant light direction must not be 0,0,0";
    return distant_light_toward({p[0], p[1], p[2]}, std::get<Vec3>(c));
  }
  return point_light_at({p[0], p[1], p[2]}, std::get<Vec3>(c));
}

}  // namespace mpshade::scene
