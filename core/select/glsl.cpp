// Target glsl: the IR shader as one fragment program (glsl.h).
#include "core/select/glsl.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "core/select/glsl_partition.h"
#include "core/select/math_tables.h"
#include "core/select/stencil_conditions.h"
#include "core/support/internal_error.h"

namespace mpshade::select {

namespace {

class ProgramWriter {
 public:
  explicit ProgramWriter(const ir::Shader& shader) : shader_(shader), clamps_(shader.clamp_to_unit_range) {}

  pass::FragmentProgram run() {
    program_.body = block(shader_.body, 0);
    program_.registers = static_cast<int>(shader_.variable_names.size());
    return std::move(program_);
  }

 private:
  std::vector<pass::FragmentStatement> block(const std::vector<ir::Statement>& statements, int depth) {
    std::vector<pass::FragmentStatement> result;
    for (const ir::Statement& statement : statements) {
      if (const auto* write = std::get_if<ir::FramebufferWrite>(&statement)) {
        int value = node(write->tree);
        // isl: FB holds [0, 1] after every assignment, as the reference's and gl12's stores do.
        if (clamps_ && program_.nodes[static_cast<std::size_t>(value)].operation != pass::FragmentOperation::clamp)
          value = clamped(value);
        result.emplace_back(pass::FragmentAssign{value, write->origin});
      } else if (const auto* save = std::get_if<ir::SaveVariable>(&statement)) {
        result.emplace_back(pass::FragmentSave{save->variable, save->origin});
      } else if (const auto* conditional = std::get_if<ir::Conditional>(&statement)) {
        check_depth(depth, conditional->origin);
        result.emplace_back(pass::FragmentIf{fragment_relation(conditional->relation),
                                             block(conditional->then_branch, depth + 1),
                                             block(conditional->else_branch, depth + 1), conditional->origin});
      } else if (const auto* loop = std::get_if<ir::Loop>(&statement)) {
        check_depth(depth, loop->origin);
        result.emplace_back(pass::FragmentLoop{fragment_relation(loop->relation), block(loop->body, depth + 1),
                                               loop->max_iterations, loop->origin});
      }
    }
    return result;
  }

  static void check_depth(int depth, const pass::SourceOrigin& origin) {
    if (depth >= glsl_max_varying_nesting)
      throw SelectionError(origin, "varying conditionals and loops nest " + std::to_string(depth + 1) +
                                       " deep here; target glsl takes at most " +
                                       std::to_string(glsl_max_varying_nesting) + ": flatten the nesting");
  }

  // The node for the IR tree at `id`, its operands first (so every operand comes before its user).
  int node(ir::NodeId id) {
    const ir::Node& in = shader_.expressions[id];
    pass::FragmentNode out;
    for (std::size_t k = 0; k < in.operands.size(); ++k) out.operands[k] = node(in.operands[k]);
    using pass::FragmentOperation;
    switch (in.kind) {
      case ir::Kind::Framebuffer: out.operation = FragmentOperation::framebuffer; break;
      case ir::Kind::Constant: out.source = pass::ConstantColour{in.colour, -1}; break;
      case ir::Kind::Parameter: out.source = pass::ConstantColour{{0, 0, 0, 1}, in.index}; break;
      case ir::Kind::Texture: out.source = pass::TextureLookup{in.texture, in.matrix, in.colour}; break;
      case ir::Kind::Project: out.source = pass::ProjectiveLookup{in.texture, in.matrix}; break;
      case ir::Kind::Environment: out.source = pass::EnvironmentLookup{in.texture}; break;
      case ir::Kind::Ambient: out.source = pass::Lighting{pass::LightingTerm::ambient, 0, in.lights}; break;
      case ir::Kind::Diffuse: out.source = pass::Lighting{pass::LightingTerm::diffuse, 0, in.lights}; break;
      case ir::Kind::Specular: out.source = pass::Lighting{pass::LightingTerm::specular, in.exponent, in.lights}; break;
      case ir::Kind::Variable:
        out.operation = FragmentOperation::variable;
        out.index = in.index;
        break;
      case ir::Kind::Add: out.operation = FragmentOperation::add; break;
      case ir::Kind::Subtract: out.operation = FragmentOperation::subtract; break;
      case ir::Kind::Multiply: out.operation = FragmentOperation::multiply; break;
      case ir::Kind::Minimum: out.operation = FragmentOperation::minimum; break;
      case ir::Kind::Maximum: out.operation = FragmentOperation::maximum; break;
      case ir::Kind::Blend: out.operation = FragmentOperation::blend; break;
      case ir::Kind::Over: out.operation = FragmentOperation::over; break;
      case ir::Kind::Under: out.operation = FragmentOperation::under; break;
      case ir::Kind::Masked:
        out.operation = FragmentOperation::masked;
        out.mask = in.mask;
        break;
      case ir::Kind::Lookup:
        out.operation = FragmentOperation::lookup;
        out.index = in.index;
        break;
      case ir::Kind::Transform:
        out.operation = FragmentOperation::transform;
        out.matrix = in.matrix;
        out.bias = in.bias;
        break;
      case ir::Kind::ScaleBias:
        out.operation = FragmentOperation::scale_bias;
        out.colour = in.colour;
        out.bias = in.bias;
        break;
      case ir::Kind::Clamp: out.operation = FragmentOperation::clamp; break;
      case ir::Kind::DependentRead:
        out.operation = FragmentOperation::dependent_read;
        out.texture = in.texture;
        break;
      case ir::Kind::Function:
      case ir::Kind::Divide: MPSHADE_UNREACHABLE("isl+ math left after lower_math_through_tables");
    }
    const bool uniform_leaf =
        out.operation == FragmentOperation::source && std::holds_alternative<pass::ConstantColour>(out.source);
    const bool in_unit_range = out.operation == FragmentOperation::framebuffer ||
                               out.operation == FragmentOperation::variable ||
                               out.operation == FragmentOperation::clamp;
    program_.nodes.push_back(std::move(out));
    const int k = static_cast<int>(program_.nodes.size() - 1);
    // isl clamps every varying result where it is produced (spec I.B, VII.A; refrender/interpreter.cpp), which
    // gl12 gets from each pass's fragment clamp: here each operation and varying read is clamped explicitly. A
    // uniform constant is not a varying result (2 · texture is clamp(2·t), not clamp(1·t)); FB and registers
    // already hold clamped values.
    return clamps_ && !uniform_leaf && !in_unit_range ? clamped(k) : k;
  }

  int clamped(int k) {
    pass::FragmentNode clamp;
    clamp.operation = pass::FragmentOperation::clamp;
    clamp.operands[0] = k;
    program_.nodes.push_back(std::move(clamp));
    return static_cast<int>(program_.nodes.size() - 1);
  }

  const ir::Shader& shader_;
  const bool clamps_;
  pass::FragmentProgram program_;
};

class GlslTarget final : public Target {
 public:
  explicit GlslTarget(ProgramLimits limits = {}) : limits_(limits), name_(configured_target_name("glsl", limits)) {}
  std::string_view name() const override { return name_; }
  std::string_view summary() const override {
    return "one generated GLSL fragment program a surface shader: the single-pass baseline; with --limits, "
           "partitioned into passes that fit";
  }
  TargetCapabilities capabilities() const override {
    TargetCapabilities capabilities;
    capabilities.max_varying_nesting = glsl_max_varying_nesting;
    capabilities.whole_shader_in_one_pass = limits_.unlimited();
    capabilities.takes_limits = true;
    return capabilities;
  }
  // A saved variable is a register, never dearer than drawing the value again: nothing is redrawn.
  bool draws_in_one_pass(const ir::Expressions&, ir::NodeId) const override { return false; }
  std::set<int> variables_worth_saving(const ir::Shader&, const SelectionOptions&) const override { return {}; }
  SelectionResult select(const ir::Shader& shader, const SelectionOptions& options) const override {
    return select_glsl(shader, options, limits_);
  }
  const Target* with_limits(const ProgramLimits& limits) const override {
    // One target per distinct budget, made on first use and kept (find_target hands out plain pointers).
    static std::mutex guard;
    static std::map<std::string, std::unique_ptr<GlslTarget>> configured;
    const std::lock_guard<std::mutex> lock(guard);
    std::unique_ptr<GlslTarget>& target = configured[program_limits_text(limits)];
    if (!target) target = std::make_unique<GlslTarget>(limits);
    return target.get();
  }

 private:
  ProgramLimits limits_;
  std::string name_;
};

}  // namespace

SelectionResult select_glsl(const ir::Shader& shader, const SelectionOptions& options, const ProgramLimits& limits) {
  // The program computes in binary32 registers: its math tables are built as for an fp32 framebuffer (no
  // store between statements clamps a value), with the table size the real precision asks for.
  SelectionOptions registers = options;
  registers.precision = Precision::fp32;
  registers.lut_size = options.lut_size > 0 ? options.lut_size : default_lut_size(options.precision);
  const ir::Shader expressible = lower_math_through_tables(shader, registers);

  SelectionResult result;
  pass::PassProgram& program = result.program;
  program.lookup_tables = expressible.lookup_tables;
  program.clamp_fragment_colours = expressible.clamp_to_unit_range;
  program.tables_in_binary32 = true;
  pass::ShaderPass whole{ProgramWriter(expressible).run(), {}, {}};
  // The pass is the whole shader: it is reported at the shader's first statement.
  for (const pass::FragmentStatement& statement : whole.program.body) {
    std::visit([&](const auto& first) { whole.origin = first.origin; }, statement);
    break;
  }
  whole.state.depth = {true, pass::Comparison::equal, false};
  if (limits.unlimited()) {
    program.passes.emplace_back(std::move(whole));
    result.explanation = "target glsl: the whole shader is one fragment program\n" + ir::format_shader(expressible);
    return result;
  }
  const std::string target_name = configured_target_name("glsl", limits);
  const ResourceContext context{options.direct_light_count};
  const ProgramResources resources = measure_program(whole.program, context);
  const std::string exceeded = exceeded_limit(resources, limits);
  const std::string cost = "instructions " + std::to_string(resources.instructions) + ", textures " +
                           std::to_string(resources.textures) + ", temporaries " +
                           std::to_string(resources.temporaries);
  if (exceeded.empty()) {
    program.passes.emplace_back(std::move(whole));
    result.explanation = "target " + target_name + ": the whole shader is one fragment program (" + cost +
                         "), within the limits\n" + ir::format_shader(expressible);
    return result;
  }
  PartitionedProgram partitioned = partition_program(whole.program, limits, context);
  program.passes = std::move(partitioned.passes);
  program.texture_variable_count = partitioned.texture_variables;
  program.stencil_bits_used = partitioned.stencil_bits_used;
  int shader_passes = 0;
  for (const pass::Pass& p : program.passes) shader_passes += std::holds_alternative<pass::ShaderPass>(p) ? 1 : 0;
  std::string saved;
  for (int reg : partitioned.saved_registers)
    saved += (saved.empty() ? "" : ", ") + shader.variable_names.at(static_cast<std::size_t>(reg));
  result.explanation =
      "target " + target_name + ": the whole shader as one fragment program (" + cost + ") has " + exceeded +
      "; partitioned into " + std::to_string(program.passes.size()) + " passes (" + std::to_string(shader_passes) +
      " fragment programs, " + std::to_string(partitioned.cuts) + " cut subtrees" +
      (partitioned.split_control_flow > 0 ? ", " + std::to_string(partitioned.split_control_flow) +
                                                " varying conditionals and loops split under stencil bits"
                                          : "") +
      (saved.empty() ? "" : ", variables kept in textures: " + saved) + "):\n" + partitioned.description +
      ir::format_shader(expressible);
  return result;
}

const Target& glsl_target() {
  static const GlslTarget target;
  return target;
}

}  // namespace mpshade::select
