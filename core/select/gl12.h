// Instruction selection for target gl12: IR shaders → pass programs, one OpenGL operation per pass
// (the seed paper's model), by the tree matcher over the rule table in gl12_rules.cpp.
#pragma once

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/ir/ir.h"
#include "core/ir/value_ranges.h"
#include "core/pass/pass.h"
#include "core/select/selection.h"
#include "core/select/target.h"
#include "core/select/tree_matcher.h"
#include "core/support/precision.h"
#include "core/support/user_error.h"

namespace mpshade::select {

// The gl12 rule table for a precision and cost model (a precision changes what a clamp costs).
RuleTable gl12_rule_table(Precision precision, CostModel cost_model);

// Whether gl12 draws the tree rooted at `root` in one geometry pass: some `geom` rule of its table covers it
// directly, not through the save-and-restore chain. The lowering's one-pass question (ir::OnePassQuestion),
// asked of the table instead of a list kept beside it.
bool gl12_draws_in_one_pass(const ir::Expressions& expressions, ir::NodeId root);

// Selects and emits the passes of a shader, after lowering its isl+ math through lookup tables
// (math_tables.h). Throws SelectionError for shaders gl12 cannot express (varying conditionals nested deeper
// than the stencil bits allow, operators with no rule, a math argument or divisor whose range has no bound, a
// function not finite over its argument's range, a divisor whose range contains 0).
SelectionResult select_gl12(const ir::Shader& shader, const SelectionOptions& options);

// Which variables that the lowering redraws at every use (ir::Shader::one_pass_variables, by index) are
// cheaper saved in a texture variable under the options' cost model: drawing the value once, one save and
// one restore per use, against one draw of the value per use. Under `passes` a restore is a pass like the
// draw it replaces, so none is (the seed paper's rule: a local variable that is one pass is re-drawn); under
// `estimated_time` a lighting value used twice is (a diffuse pass costs many restores). The compile driver
// lowers again saving these (ir::LoweringInputs::saved_one_pass_variables).
std::set<int> variables_worth_saving(const ir::Shader& shader, const SelectionOptions& options);

// gl12 behind the Target interface (target.h): what every tool compiles through.
const Target& gl12_target();

}  // namespace mpshade::select
