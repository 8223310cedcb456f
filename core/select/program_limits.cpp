// Parsing and writing resource budgets (program_limits.h).
#include "core/select/program_limits.h"

#include <array>
#include <charconv>

namespace mpshade::select {

namespace {

struct Key {
  std::string_view name;
  int ProgramLimits::*field;
};
constexpr std::array<Key, 3> keys = {Key{"instructions", &ProgramLimits::instructions},
                                     Key{"textures", &ProgramLimits::textures},
                                     Key{"temporaries", &ProgramLimits::temporaries}};
constexpr int largest_limit = 1000000;
constexpr std::string_view keys_hint =
    "the keys are instructions, textures and temporaries, e.g. "
    "instructions=8,textures=2,temporaries=4";

}  // namespace

std::variant<ProgramLimits, std::string> parse_program_limits(std::string_view text, char separator) {
  ProgramLimits limits;
  std::array<bool, keys.size()> seen{};
  if (text.empty()) return "no limit given; " + std::string(keys_hint);
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(separator, start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view item = text.substr(start, end - start);
    const std::size_t equals = item.find('=');
    if (equals == std::string_view::npos)
      return "'" + std::string(item) + "' is not KEY=NUMBER; " + std::string(keys_hint);
    const std::string_view name = item.substr(0, equals), value = item.substr(equals + 1);
    std::size_t k = 0;
    while (k < keys.size() && keys[k].name != name) ++k;
    if (k == keys.size()) return "unknown limit '" + std::string(name) + "'; " + std::string(keys_hint);
    if (seen[k]) return "'" + std::string(name) + "' is given twice";
    seen[k] = true;
    int number = 0;
    const auto [rest, failure] = std::from_chars(value.data(), value.data() + value.size(), number);
    if (failure != std::errc() || rest != value.data() + value.size() || number < 1 || number > largest_limit)
      return std::string(name) + "=" + std::string(value) + ": expected a whole number from 1 to " +
             std::to_string(largest_limit);
    limits.*keys[k].field = number;
    start = end + 1;
  }
  return limits;
}

std::string program_limits_text(const ProgramLimits& limits, char separator) {
  std::string text;
  for (const Key& key : keys) {
    const int value = limits.*key.field;
    if (value == 0) continue;
    if (!text.empty()) text += separator;
    text += std::string(key.name) + "=" + std::to_string(value);
  }
  return text;
}

}  // namespace mpshade::select
