// Stage "fold": evaluates the uniform part of a checked program at compile time (spec III: changes to
// uniform data take effect when the shader is recompiled). It runs the shader as the compiler will
// unroll it: uniform ifs take one branch, uniform repeats run their count, user functions are called.
// Parameter expressions stay symbolic (the host recomputes them when a parameter changes); only their
// uniform sub-expressions are folded. The tree is not modified: values live in the FoldResult.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/lang/checker.h"
#include "core/lang/diagnostics.h"
#include "core/lang/value.h"

namespace mpshade::lang {

// What the scene and application know at compile time. Unknown inputs leave what depends on them
// unfolded (the compiler then asks for them; `mpshade check` folds without a scene).
struct UniformInputs {
  std::optional<double> numambientlights;
  std::optional<double> numdirectlights;
  std::optional<double> frame;
  std::optional<double> time;
  std::optional<std::array<double, 16>> objectmatrix;
  std::map<std::string, Value> shader_arguments;  // uniform shader parameters set by the application
  std::size_t step_budget = 5'000'000;            // evaluation steps before folding gives up (repeat(1e9))
};

struct FoldResult {
  // Uniform expressions that had the same value every time they were evaluated.
  std::unordered_map<const ast::Expr*, Value> values;
  // Uniform expressions evaluated with different values (inside an unrolled repeat, or a function
  // called with different arguments): the compiler evaluates them per unrolled instance.
  std::unordered_set<const ast::Expr*> varies;
  bool complete = true;  // false when the step budget ran out

  const Value* value_of(const ast::Expr& expr) const {
    auto found = values.find(&expr);
    return found == values.end() ? nullptr : &found->second;
  }
};

// Folds `program` (which must have checked without errors). Reports what only evaluation can find:
// a framebuffer channel index outside 0..3 (error), division by zero, out-of-range array indexes
// (warnings: the spec calls them undefined).
FoldResult fold_uniforms(const TypedProgram& program, const UniformInputs& inputs, Diagnostics& diagnostics);

}  // namespace mpshade::lang
