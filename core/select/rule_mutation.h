// Test-only hooks of the gl12 selector for the mutation-score harness (conformance/mutation): rewrite the rule
// table as it is built, and rewrite the passes a rule's action emits, so that a mutant changes the pass program
// (which GL and the pass simulator both run). Nothing is set in the product: each hook costs one test of an
// empty std::function.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>
#include <vector>

#include "core/pass/pass.h"
#include "core/select/tree_matcher.h"

namespace mpshade::select {

struct RuleMutationHooks {
  // Called on the gl12 rule table each time it is built (gl12_rules.cpp), before any selection uses it.
  std::function<void(RuleTable& table)> table;
  // Called when a rule is reduced (its name), whether or not it emits a pass of its own.
  std::function<void(std::string_view rule)> reduced;
  // Called once on each pass a rule emitted itself (not on the passes of its operands' rules); `rule` is the rule's
  // name, or control_flow_emission for the passes a statement emits outside any rule (stencil clears, relation
  // passes, loop queries, variable saves). The pass may be rewritten in place.
  std::function<void(std::string_view rule, pass::Pass& emitted)> emitted;
};
inline constexpr std::string_view control_flow_emission = "control flow";

// Installs the hooks (empty members: none), returning the ones they replace.
RuleMutationHooks set_rule_mutation_hooks(RuleMutationHooks hooks);

// The gl12 table builder calls this on every table it builds.
void mutate_rule_table(RuleTable& table);

// The passes one rule emits: made where a rule's (or a statement's) emission starts; when it ends, the `emitted`
// hook sees every pass pushed onto `passes` meanwhile that no emission nested inside it pushed.
class RuleEmission {
 public:
  RuleEmission(std::string_view rule, std::vector<pass::Pass>& passes);
  ~RuleEmission();
  RuleEmission(const RuleEmission&) = delete;
  RuleEmission& operator=(const RuleEmission&) = delete;

 private:
  bool active_ = false;
};

}  // namespace mpshade::select
