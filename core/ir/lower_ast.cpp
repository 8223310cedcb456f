// Lowering of the typed AST to the IR by partial evaluation (see lower_ast.h); the Lowerer's jobs are in
// lower_values.cpp, lower_math.cpp, lower_lighting.cpp and lower_statements.cpp (lowering.h).
#include "core/ir/lower_ast.h"

#include "core/ir/lowering.h"

namespace mpshade::ir {

using lowering::Lowerer;
using lowering::LoweringFailure;

std::vector<pass::Colour> LoweredShader::hidden_parameter_values(const ParameterValues& values) const {
  ParameterValues merged = parameters;
  for (const auto& [name, value] : values) merged[name] = value;
  std::vector<pass::Colour> colours;
  for (const HiddenParameter& hidden : hidden_parameters) {
    try {
      colours.push_back(hidden.compute(merged));
    } catch (const LoweringFailure& failure) {
      throw UserError(hidden.origin.file + ":" + std::to_string(hidden.origin.line) + ": " + failure.message);
    }
  }
  return colours;
}

namespace {

// Whether the tree at `root` calls a lighting built-in or reads a varying variable.
bool reads_lights_or_variables(const Shader& shader, NodeId root) {
  const Node& node = shader.expressions[root];
  if (node.kind == Kind::Ambient || node.kind == Kind::Diffuse || node.kind == Kind::Specular ||
      node.kind == Kind::Variable)
    return true;
  return std::any_of(node.operands.begin(), node.operands.end(),
                     [&](NodeId operand) { return reads_lights_or_variables(shader, operand); });
}

}  // namespace

std::optional<LightShaderProblem> light_shader_problem(const LoweredShader& light) {
  auto range_of = [&](const pass::SourceOrigin& origin) {
    auto found = light.statement_ranges.find({origin.file, origin.line});
    return found == light.statement_ranges.end() ? lang::SourceRange{} : found->second;
  };
  if (light.light_vector_assignment)
    return LightShaderProblem{*light.light_vector_assignment,
                              "mpshade does not render a light shader that assigns lightVector (its lighting pass "
                              "places the light where the scene puts it); move the light with [light-shader at "
                              "X,Y,Z] or --light FILE@X,Y,Z instead"};
  const std::vector<Statement>& body = light.shader.body;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const auto* write = std::get_if<FramebufferWrite>(&body[i]);
    if (!write || i > 0) {
      pass::SourceOrigin origin = std::visit([](const auto& statement) { return statement.origin; }, body[i]);
      return LightShaderProblem{range_of(origin),
                                "mpshade renders a light shader whose colour is one framebuffer expression; this one "
                                "needs a varying if or while, or saves FB in a varying variable (compute the "
                                "colour in one expression, e.g. FB *= project(...) * 0.5)"};
    }
    if (reads_lights_or_variables(light.shader, write->tree))
      return LightShaderProblem{range_of(write->origin),
                                "mpshade does not render a light shader that calls ambient(), diffuse() or "
                                "specular() or reads a varying variable"};
  }
  return std::nullopt;
}

std::optional<LoweredShader> lower_shader(const lang::TypedProgram& program, const lang::SourceManager& sources,
                                          const LoweringInputs& inputs, lang::Diagnostics& diagnostics) {
  try {
    return Lowerer(program, sources, inputs).run();
  } catch (const LoweringFailure& failure) {
    diagnostics.error(failure.range, failure.message);
    return std::nullopt;
  }
}

}  // namespace mpshade::ir
