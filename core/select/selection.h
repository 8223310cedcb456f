// The vocabulary every target's instruction selection shares: what a cover's cost counts, the options of a
// selection, its result, and the user error for a shader a target cannot run.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/ir/ir.h"
#include "core/ir/value_ranges.h"
#include "core/pass/pass.h"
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
  // The scene's direct (distant and point) lights, for what a lighting term over every light costs under target
  // glsl's --limits (glsl_partition.h); nullopt when the scene is unknown (mpshade compile).
  std::optional<int> direct_light_count = std::nullopt;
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

}  // namespace mpshade::select
