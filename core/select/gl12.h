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
#include "core/select/tree_matcher.h"
#include "core/support/precision.h"
#include "core/support/user_error.h"

namespace mpshade::select {

// What a rule's cost counts. passes: every pass costs 1 (the paper's measure). estimated_time: each pass
// kind costs the wall time one such pass adds to a frame on this machine's llvmpipe, measured by
// perf/pass_kind_benchmark (core/select/README.md, "Cost models").
enum class CostModel { passes, estimated_time };

// "passes" / "time" (the names of mpshade compile|render --cost-model), and back; nullopt for any other.
std::string_view cost_model_name(CostModel model);
std::optional<CostModel> parse_cost_model(std::string_view name);

struct SelectionOptions {
  Precision precision = Precision::fp32;
  CostModel cost_model = CostModel::passes;
  // Entries of each lookup table that isl+ math on varying values is computed through (mpshade render and
  // compile --lut-size); 0 takes default_lut_size(precision).
  int lut_size = 0;
  // What the value-range analysis may assume about the scene (core/ir/value_ranges.h): Σ colour ·
  // intensity per channel over the ambient and over the direct lights. Unbounded when the scene is unknown.
  pass::Colour ambient_light_sum{ir::infinite, ir::infinite, ir::infinite, ir::infinite};
  pass::Colour direct_light_sum{ir::infinite, ir::infinite, ir::infinite, ir::infinite};
  // The value ranges of the textures the shader reads (ir::RangeInputs::texture_ranges).
  ir::TextureRanges texture_ranges{};
};

// The table size isl+ math gets without --lut-size: 256 at rgba8 (a finer table cannot be indexed more
// finely than the 1/255 steps of its argument), 1024 at fp16 and fp32 (core/select/README.md, "isl+ math").
int default_lut_size(Precision precision);

// A shader the target cannot run, with the source line responsible (a user error, not a bug).
class SelectionError : public UserError {
 public:
  SelectionError(pass::SourceOrigin origin, const std::string& message)
      : UserError(message), origin_(std::move(origin)) {}
  const pass::SourceOrigin& origin() const { return origin_; }

 private:
  pass::SourceOrigin origin_;
};

struct SelectionResult {
  pass::PassProgram program;
  std::string explanation;  // per framebuffer statement: the IR tree and the chosen cover with costs
};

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

// Stencil bits available to varying conditionals and loops: 8 minus the executor's coverage bit.
inline constexpr int gl12_max_varying_nesting = 7;

}  // namespace mpshade::select
