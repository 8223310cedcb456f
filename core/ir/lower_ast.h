// Lowering: the typed AST of core/lang → an IR shader, by partial evaluation.
//
// The uniform part of the shader runs here, at compile time (spec III: uniform changes take effect when the
// shader is recompiled): uniform variables hold values, a uniform `if` takes one branch, `repeat` unrolls,
// user functions are inlined, and frame, time, objectmatrix and the light counts come from the scene
// (`LoweringInputs::uniforms`). The varying part is emitted through ir::ShaderBuilder: FB assignments with
// every operator and channel mask, `v = FB`, varying if/else and isl+ while on relations `FB[ch] op value`,
// the geometry-pass built-ins, lookup/transform/blend/over/under on FB, and the older forms of the paper's
// figures (all of which the checker has already normalised).
//
// Parameter values (spec VI) stay symbolic where the pass program can carry them: a parameter colour drawn
// as a constant, and the value a varying relation compares against, become hidden parameters (seed 002).
// Each `HiddenParameter` keeps a function that recomputes its colour from the current parameter values,
// so the host recomputes them per frame without compiling again. Parameter values that shape the pass
// list itself (a texture matrix, a specular exponent, a parameter `if`) are taken at the parameter values
// given in `LoweringInputs::parameters` (defaults otherwise); such a program is valid for those values, and
// `LoweredShader::fixed_parameter_uses` lists every such use so the host knows to lower again.
//
// What gl12 cannot lower is a user error at file:line:col in the Diagnostics, never a crash.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/ir/ir.h"
#include "core/lang/checker.h"
#include "core/lang/diagnostics.h"
#include "core/lang/fold.h"
#include "core/lang/value.h"

namespace mpshade::ir {

// Current values of the shader's parameter-class arguments by name, and of the predefined parameters
// `shadermatrix` (default identity) and `lightVector` (default color(0, 0, 1, 0)).
using ParameterValues = std::map<std::string, lang::Value>;

struct LoweredShader;

// A light whose colour an ISL light shader computes (lowered already, in the surface shader's dialect, to
// at most one framebuffer statement: light_shader_problem() is empty for it). The surface shader's ambient(),
// diffuse() and specular() build that light's term from it: a uniform colour becomes the lighting pass's
// light colour; a varying one is imported as a tree and multiplied with the light's term at unit colour.
struct ShadedLight {
  bool ambient = false;                   // an ambientlight shader; else a distant or point light
  int number = 0;                         // among the scene's lights of its kind (ISL's lightnum)
  const LoweredShader* shader = nullptr;  // the light shader, lowered
  pass::Colour start{1, 1, 1, 1};         // FB as the light shader begins: colour · intensity, alpha 1
};

struct LoweringInputs {
  // frame, time, objectmatrix, numambientlights, numdirectlights; uniform shader arguments by name. Unset
  // scene inputs take the values of an empty scene: frame 0, time 0, identity, no lights.
  lang::UniformInputs uniforms;
  ParameterValues parameters;  // parameter-class arguments; absent ones take their defaults
  // Statements executed (after unrolling and inlining) before lowering gives up: repeat(1e9) is an error.
  long long statement_budget = 200'000;
  // One-pass `v = FB` sites (indices into Shader::one_pass_variables of a lowering without this set) to save
  // in a texture rather than draw again at each use: what select::variables_worth_saving chose.
  std::set<int> saved_one_pass_variables;
  // The target's one-pass question; empty: only a leaf (a constant, a texture, a lighting term, a variable) is.
  OnePassQuestion drawable_in_one_pass;
  // The scene's lights that light shaders colour (the other lights keep their colour · intensity). The
  // lowering reads them only when these are set: the light counts in `uniforms` must be set too.
  std::vector<ShadedLight> shaded_lights;
};

// A host-side parameter colour: slot i of the pass program's hidden parameters.
struct HiddenParameter {
  std::string description;  // what it computes, e.g. "clamp(parameter expression)" or "relation bias"
  pass::SourceOrigin origin;
  // The colour from the current parameter values (the AST the lowering read must still be alive).
  std::function<pass::Colour(const ParameterValues&)> compute;
};

struct LoweredShader {
  Shader shader;
  std::vector<HiddenParameter> hidden_parameters;  // index = ConstantColour::parameter_slot / bias slot
  ParameterValues parameters;                      // the parameter values the lowering used
  // Where a parameter value shaped the pass list itself (a parameter `if`, a texture or transform matrix, a
  // specular exponent, a repeat count), e.g. "shader.isl:4: parameter condition": when one of these
  // parameters changes, the host must lower again; hidden parameters alone do not cover it. Empty: the
  // pass list is valid for every parameter value.
  std::vector<std::string> fixed_parameter_uses;
  // The source range of the first statement on each (file, line) a pass origin names, so that errors found
  // later (selection, execution) can be reported GCC style with the source line and a caret.
  std::map<std::pair<std::string, int>, lang::SourceRange> statement_ranges;
  // A light shader that assigns lightVector moves its light: where (the assignment), if it does.
  std::optional<lang::SourceRange> light_vector_assignment;

  // Every hidden parameter's colour for `values` (entries missing from `values` keep the lowering's).
  std::vector<pass::Colour> hidden_parameter_values(const ParameterValues& values) const;
  std::vector<pass::Colour> hidden_parameter_values() const { return hidden_parameter_values(parameters); }
};

// Why gl12 cannot use `light` (a lowered light shader) as a ShadedLight, as "at RANGE: message"; nullopt
// when it can: its colour must be one framebuffer expression (no varying if or while, no saved varying
// variable) that calls no lighting built-in, and it must leave lightVector alone.
struct LightShaderProblem {
  lang::SourceRange range;  // invalid when no statement is to blame
  std::string message;
};
std::optional<LightShaderProblem> light_shader_problem(const LoweredShader& light);

// Lowers the shader of `program` (which checked without errors). Reports what gl12 cannot lower as errors
// in `diagnostics` and returns nullopt then. `sources` names the files of the pass origins.
std::optional<LoweredShader> lower_shader(const lang::TypedProgram& program, const lang::SourceManager& sources,
                                          const LoweringInputs& inputs, lang::Diagnostics& diagnostics);

}  // namespace mpshade::ir
