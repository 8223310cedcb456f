// The selector's mutation hooks: the installed hooks, and the stack of open emissions that attributes each
// emitted pass to the innermost rule that pushed it.
#include "core/select/rule_mutation.h"

#include <string>
#include <utility>

namespace mpshade::select {

namespace {

RuleMutationHooks& installed() {
  static RuleMutationHooks hooks;
  return hooks;
}

struct OpenEmission {
  std::string rule;
  std::vector<pass::Pass>* passes = nullptr;
  std::size_t start = 0;
  std::vector<std::pair<std::size_t, std::size_t>> nested;  // [begin, end) pushed by emissions inside this one
};
std::vector<OpenEmission>& open_emissions() {
  static std::vector<OpenEmission> stack;
  return stack;
}

}  // namespace

RuleMutationHooks set_rule_mutation_hooks(RuleMutationHooks hooks) {
  open_emissions().clear();
  return std::exchange(installed(), std::move(hooks));
}

void mutate_rule_table(RuleTable& table) {
  if (installed().table) installed().table(table);
}

RuleEmission::RuleEmission(std::string_view rule, std::vector<pass::Pass>& passes) {
  const RuleMutationHooks& hooks = installed();
  if (hooks.reduced) hooks.reduced(rule);
  if (!hooks.emitted) return;
  active_ = true;
  open_emissions().push_back({std::string(rule), &passes, passes.size(), {}});
}

RuleEmission::~RuleEmission() {
  if (!active_) return;
  OpenEmission emission = std::move(open_emissions().back());
  open_emissions().pop_back();
  // A dry run may have shrunk the list (gl12.cpp's emit_region re-emits a region after saving its input).
  const std::size_t end = emission.passes->size();
  for (std::size_t index = emission.start; index < end; ++index) {
    bool nested = false;
    for (const auto& [begin, stop] : emission.nested) nested = nested || (index >= begin && index < stop);
    if (!nested) installed().emitted(emission.rule, (*emission.passes)[index]);
  }
  if (!open_emissions().empty() && emission.start < end)
    open_emissions().back().nested.emplace_back(emission.start, end);
}

}  // namespace mpshade::select
