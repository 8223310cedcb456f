// Varying control flow in the stencil buffer, shared by every target that splits a varying conditional or loop
// across passes (gl12 always; glsl when a partition under --limits cuts one): which bit a nesting level owns, the
// stencil test under which a level's passes run, and the tests that set a level's bit from its relation.
#pragma once

#include <string>
#include <vector>

#include "core/ir/ir.h"
#include "core/pass/pass.h"

namespace mpshade::select {

// Set by the executor's pre-pass at the object's visible pixels (core/gl/pass_executor.h): every pass tests it.
inline constexpr unsigned coverage_stencil_bit = 0x80;
// Bits 0–6 hold one nesting level each; bit 7 is the coverage bit.
inline constexpr int stencil_max_varying_nesting = 7;

// The pixels the current statements run at: stencil EQUAL `reference` under `mask`.
struct StencilCondition {
  unsigned reference = coverage_stencil_bit;
  unsigned mask = coverage_stencil_bit;
  int depth = 0;  // nesting level of the varying conditionals and loops split so far

  // Where the level's bit `bit` is set (a then branch, a loop body), and where it is clear (an else branch).
  StencilCondition where_set(unsigned bit) const { return {reference | bit, mask | bit, depth + 1}; }
  StencilCondition where_clear(unsigned bit) const { return {reference, mask | bit, depth + 1}; }
};

// The stencil state that runs a pass at `condition`'s pixels and changes no bit.
pass::Stencil test_only(const StencilCondition& condition);

// The bit of the level that nests inside `condition`; throws SelectionError at `origin` when every bit is taken.
// `target` names the target in the message ("gl12", "glsl:instructions=20").
unsigned nesting_bit(const StencilCondition& condition, const pass::SourceOrigin& origin, const std::string& target);

// The comparison that passes exactly where `comparison` fails (for values that are not NaN).
pass::Comparison negated(pass::Comparison comparison);

// The IR's relation in the fragment-program form (pass.h FragmentRelation).
pass::FragmentRelation fragment_relation(const ir::Relation& relation);

// One pass of a relation's evaluation into `bit` (the bit cleared before the first): where `comparison` holds of
// FB, at the pixels `stencil` passes, the bit is inverted. The first relation runs at the condition's pixels and
// sets the bit where it holds; `&& b` runs where the bit is set and clears it where b fails (the negated
// comparison holds); `|| b` runs where the bit is clear and sets it where b holds. So (a && b) || c is a, then
// && b, then || c, left to right, as ir::Relation combines them.
struct RelationTest {
  pass::FragmentComparison comparison;
  pass::Stencil stencil;
};
std::vector<RelationTest> relation_tests(const pass::FragmentRelation& relation, const StencilCondition& condition,
                                         unsigned bit);

}  // namespace mpshade::select
