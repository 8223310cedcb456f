// What mpshade compiles for. A target is its instruction selection (a rule table and the emitter that turns a
// cover into passes), its answer to the lowering's one question ("can one pass draw this tree?") and its
// capabilities; the IR and the lowering know no target. Every tool finds a target by name here
// (`--target`), so adding one is adding an entry to the list in target.cpp.
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/ir/ir.h"
#include "core/select/program_limits.h"
#include "core/select/selection.h"

namespace mpshade::select {

// What one pass of a target can do, for documentation, `mpshade info` and the tools that compare targets.
struct TargetCapabilities {
  // Varying conditionals and loops nested deeper than this are refused (gl12: one stencil bit per level).
  int max_varying_nesting = 0;
  // Whether one pass runs a whole surface shader (glsl), or one operation (gl12).
  bool whole_shader_in_one_pass = false;
  // Whether the target's passes are gl12's with some folded together (combiners): never more than gl12's, which
  // the pass-count gate checks on every corpus test.
  bool never_more_passes_than_gl12 = false;
  // Whether the target takes resource budgets per pass (`--limits`, Target::with_limits).
  bool takes_limits = false;
};

class Target {
 public:
  virtual ~Target() = default;
  // The name `--target` takes, e.g. "gl12".
  virtual std::string_view name() const = 0;
  // One line for `--help` and `mpshade info`.
  virtual std::string_view summary() const = 0;
  virtual TargetCapabilities capabilities() const = 0;
  // The lowering's one-pass question (ir::OnePassQuestion): whether `v = FB` with this value is drawn again at
  // each use rather than saved.
  virtual bool draws_in_one_pass(const ir::Expressions& expressions, ir::NodeId root) const = 0;
  // The one-pass variables (by index) that the cost model finds cheaper saved than redrawn; the compile driver
  // lowers again saving them.
  virtual std::set<int> variables_worth_saving(const ir::Shader& shader, const SelectionOptions& options) const = 0;
  // The passes of a shader. Throws SelectionError for a shader the target cannot run, naming its source line.
  virtual SelectionResult select(const ir::Shader& shader, const SelectionOptions& options) const = 0;
  // The same target with every pass held to `limits` (not unlimited), named configured_target_name(name(),
  // limits); nullptr for a target that takes no limits.
  virtual const Target* with_limits(const ProgramLimits& limits) const {
    static_cast<void>(limits);
    return nullptr;
  }
};

// Every target, the default (gl12) first.
const std::vector<const Target*>& all_targets();
// The target named `name`, or a configured one ("glsl:instructions=8:textures=2", configured_target_name);
// nullptr when there is none.
const Target* find_target(std::string_view name);
// The names of every target, in order ("gl12", "glsl", …): the choices of `--target`.
std::vector<std::string> target_names();
// "gl12, glsl": for messages that list the choices.
std::string target_names_text();

inline constexpr std::string_view default_target_name = "gl12";

// The name reports, baselines and find_target use for `target` held to `limits`: "glsl:instructions=8:textures=2"
// (the limits that are set, ':'-separated so that a comma-separated list of targets stays one), or the plain name.
std::string configured_target_name(std::string_view target, const ProgramLimits& limits);
// The command-line options that select a configured target: " --target glsl --limits instructions=8,textures=2"
// (empty for the default target), for the commands a report prints to reproduce a case.
std::string target_options_text(std::string_view configured_name);

}  // namespace mpshade::select
