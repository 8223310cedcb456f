// The list of targets, and the selection vocabulary's few functions (selection.h).
#include "core/select/target.h"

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
  for (const Target* target : all_targets())
    if (target->name() == name) return target;
  return nullptr;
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
