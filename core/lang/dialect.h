// The two languages the front end accepts: isl (the specification, plus the older forms of the
// paper's figures) and isl+ (isl with the color-range and pixel-texture extensions; see README.md).
#pragma once

#include <optional>
#include <string_view>

namespace mpshade::lang {

enum class Dialect : unsigned char { isl, isl_plus };

inline const char* dialect_name(Dialect dialect) { return dialect == Dialect::isl ? "isl" : "isl+"; }

inline std::optional<Dialect> parse_dialect(std::string_view name) {
  if (name == "isl") return Dialect::isl;
  if (name == "isl+") return Dialect::isl_plus;
  return std::nullopt;
}

// The default when no --dialect is given: isl+ for files named *.islp, isl for everything else.
inline Dialect dialect_for_path(std::string_view path) {
  return path.size() >= 5 && path.substr(path.size() - 5) == ".islp" ? Dialect::isl_plus : Dialect::isl;
}

}  // namespace mpshade::lang
