// Varying control flow in the stencil buffer (stencil_conditions.h).
#include "core/select/stencil_conditions.h"

#include "core/select/selection.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

pass::Stencil test_only(const StencilCondition& condition) {
  return {true, pass::Comparison::equal,      condition.reference,          condition.mask,
          0,    pass::StencilOperation::keep, pass::StencilOperation::keep, pass::StencilOperation::keep};
}

unsigned nesting_bit(const StencilCondition& condition, const pass::SourceOrigin& origin, const std::string& target) {
  if (condition.depth >= stencil_max_varying_nesting)
    throw SelectionError(origin, "varying conditionals and loops nested " + std::to_string(condition.depth + 1) +
                                     " deep, each in passes of its own, need " + std::to_string(condition.depth + 1) +
                                     " stencil bits; " + target + " has " +
                                     std::to_string(stencil_max_varying_nesting) +
                                     " (8 stencil bits, one marks the object): nest at most " +
                                     std::to_string(stencil_max_varying_nesting) + " deep");
  return 1u << condition.depth;
}

pass::Comparison negated(pass::Comparison comparison) {
  using C = pass::Comparison;
  switch (comparison) {
    case C::never: return C::always;
    case C::less: return C::greater_equal;
    case C::less_equal: return C::greater;
    case C::equal: return C::not_equal;
    case C::greater_equal: return C::less;
    case C::greater: return C::less_equal;
    case C::not_equal: return C::equal;
    case C::always: return C::never;
  }
  MPSHADE_UNREACHABLE("pass::Comparison");
}

pass::FragmentRelation fragment_relation(const ir::Relation& relation) {
  pass::FragmentRelation result{{relation.channel, relation.comparison, relation.value, relation.parameter_slot}, {}};
  for (const ir::CombinedRelation& more : relation.combined)
    result.combined.emplace_back(
        more.connective == ir::Connective::all_of,
        pass::FragmentComparison{more.channel, more.comparison, more.value, more.parameter_slot});
  return result;
}

std::vector<RelationTest> relation_tests(const pass::FragmentRelation& relation, const StencilCondition& condition,
                                         unsigned bit) {
  auto inverting = [&](unsigned reference, unsigned read_mask) {
    return pass::Stencil{true,
                         pass::Comparison::equal,
                         reference,
                         read_mask,
                         bit,
                         pass::StencilOperation::keep,
                         pass::StencilOperation::keep,
                         pass::StencilOperation::invert};
  };
  std::vector<RelationTest> tests{{relation.first, inverting(condition.reference, condition.mask)}};
  for (const auto& [all_of, next] : relation.combined) {
    pass::FragmentComparison comparison = next;
    if (all_of) comparison.comparison = negated(next.comparison);
    tests.push_back(
        {comparison, inverting(all_of ? condition.reference | bit : condition.reference, condition.mask | bit)});
  }
  return tests;
}

}  // namespace mpshade::select
