// The list of targets, and the selection vocabulary's few functions (selection.h).
#include "core/select/target.h"

#include <algorithm>

#include "core/select/combiners.h"
#include "core/select/gl12.h"
#include "core/select/glsl.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

std::string_view cost_model_name(CostModel model) {
  switch (model) {
    case CostModel::passes: return "passes";
    case CostModel::estimated_time: return "time";
  }
  MPSHADE_UNREACHABLE("CostModel");
}

std::optional<CostModel> parse_cost_model(std::string_view name) {
  for (CostModel model : {CostModel::passes, CostModel::estimated_time})
    if (cost_model_name(model) == name) return model;
  return std::nullopt;
}

int default_lut_size(Precision precision) { return precision == Precision::rgba8 ? 256 : 1024; }

const std::vector<const Target*>& all_targets() {
  static const std::vector<const Target*> targets = {&gl12_target(), &glsl_target(), &combiners_target()};
  return targets;
}

const Target* find_target(std::string_view name) {
  const std::size_t colon = name.find(':');
  for (const Target* target : all_targets()) {
    if (target->name() == name) return target;
    if (colon != std::string_view::npos && target->name() == name.substr(0, colon)) {
      auto limits = parse_program_limits(name.substr(colon + 1), ':');
      const auto* parsed = std::get_if<ProgramLimits>(&limits);
      return parsed && !parsed->unlimited() ? target->with_limits(*parsed) : nullptr;
    }
  }
  return nullptr;
}

std::string configured_target_name(std::string_view target, const ProgramLimits& limits) {
  if (limits.unlimited()) return std::string(target);
  return std::string(target) + ":" + program_limits_text(limits, ':');
}

std::string target_options_text(std::string_view configured_name) {
  if (configured_name == default_target_name) return "";
  const std::size_t colon = configured_name.find(':');
  std::string text = " --target " + std::string(configured_name.substr(0, colon));
  if (colon == std::string_view::npos) return text;
  std::string limits(configured_name.substr(colon + 1));
  std::replace(limits.begin(), limits.end(), ':', ',');
  return text + " --limits " + limits;
}

std::vector<std::string> target_names() {
  std::vector<std::string> names;
  for (const Target* target : all_targets()) names.emplace_back(target->name());
  return names;
}

std::string target_names_text() {
  std::string text;
  for (const std::string& name : target_names()) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace mpshade::select
