// Single mutants of the compiler's rule table and of the executor's GL state, generated (never hand-picked) from
// what the rules emit and what the executor sets: their mutation points, the alternative values of each, and the
// hooks (core/select/rule_mutation.h, core/gl/state_mutation.h) that install one mutant or record which points a
// case exercises.
//
// Three sites:
// - rule table: the two operands of a rule's pattern swapped (gl12_rule_table's rules with two distinct operands);
// - emitted pass: a field of a pass one rule's action emits (or a statement's control flow: stencil clears,
//   relation passes, loop queries, saves) set to another value: blend equation and factors, colour mask, the
//   pass dropped (clamp copies included), a texture lookup's coordinates moved, and on control-flow passes the
//   stencil comparison and operations and the alpha test's comparison and reference. The pass program changes,
//   so GL and the pass simulator both run the mutant: the compiler oracle (a) should see it;
// - executor state: a value the executor passes to GL (glBlendEquation, glBlendFunc, glColorMask, glStencilFunc,
//   glStencilOp, glAlphaFunc, glDepthFunc, glDepthMask, glEnable(GL_BLEND), glClampColor) replaced wherever it
//   has a given value. The pass list is untouched: the executor oracle (b) should see it.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/pass/pass.h"
#include "core/select/tree_matcher.h"

namespace mpshade::conformance::mutation {

enum class Site { rule_table, emitted_pass, executor_state };
std::string_view site_name(Site site);  // "rule table", "emitted pass", "executor state"

enum class Field {
  operands_swapped,  // rule table
  pass_dropped,      // emitted pass: replaced by a pass that does nothing (a clear of no stencil bit)
  texel_offset,      // emitted pass: a texture lookup's (s, t) moved by 1/64
  blend_enabled,
  blend_equation,
  blend_source,
  blend_destination,
  mask_red,
  mask_green,
  mask_blue,
  mask_alpha,
  stencil_comparison,
  stencil_fail,
  stencil_depth_fail,
  stencil_pass,
  alpha_comparison,
  alpha_reference,
  depth_comparison,
  depth_write,
  fragment_clamp,  // executor: glClampColor(GL_CLAMP_FRAGMENT_COLOR)
};

// Where a mutant changes something, and the value it finds there.
struct Point {
  Site site = Site::emitted_pass;
  std::string rule;       // rule table, emitted pass: the rule's name (emitted pass: or "control flow")
  std::string pass_kind;  // emitted pass: geometry, copy, relation, query, clear, save
  Field field = Field::pass_dropped;
  double from = 0;          // an enumerator's index, a bool, or the alpha reference; 0 for swaps, drops and offsets
  std::string key() const;  // unique per point: how coverage names it, "SITE|RULE|KIND|FIELD|FROM"
  friend bool operator==(const Point&, const Point&) = default;
};
// The point a key names; nullopt for a string no Point::key() gives.
std::optional<Point> parse_point(std::string_view key);

struct Mutant {
  Point point;
  double to = 0;  // the value the mutant puts there (1 for swaps, drops and offsets)
  // "emitted pass · fb: Add(fb, geom) — blend src + dst · geometry · blend.source one → zero"
  std::string name() const;
};

// The values a mutant may put at a point: every other enumerator, the other bool, the alpha reference ± 0.25.
std::vector<double> alternatives(const Point& point);

// The rule-table points of a table: each rule deriving fb whose pattern's root is a binary operator that does not
// commute, with two operands that differ.
std::vector<Point> rule_table_points(const select::RuleTable& table);

// Records the points each case exercises, and installs one mutant, in the process running cases (a worker).
class Hooks {
 public:
  // Records into `exercised` (cleared by the caller between cases) every point a compile or render reaches.
  static void record(std::set<std::string>* exercised);
  static void install(const Mutant& mutant);
  static void clear();
};

}  // namespace mpshade::conformance::mutation
