// The compile pipeline every tool runs on one surface shader: front end (core/lang) → lowering
// (core/ir/lower_ast) → the cost model's choice of one-pass variables to save (lowering again if any) → gl12
// selection (core/select). `mpshade compile`, `mpshade render`, `mpshade conform`
// and the conformance runner all call this one function.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/ir/lower_ast.h"
#include "core/lang/frontend.h"
#include "core/scene/scene.h"
#include "core/select/gl12.h"

namespace mpshade::render {

struct CompileSettings {
  std::string dialect;  // "", "isl" or "isl+": overrides the source's own when not empty
  std::vector<std::string> include_directories;
  Precision precision = Precision::fp32;
  int lut_size = 0;  // entries of isl+ math tables; 0 takes select::default_lut_size(precision)
  select::CostModel cost_model = select::CostModel::passes;  // what the cover minimises (--cost-model)
  lang::UniformInputs uniforms;                              // frame, time, objectmatrix, light counts
  std::vector<scene::ParameterSetting> parameters;           // NAME=VALUE, typed against the shader's formals
  bool unknown_parameters_are_errors = true;                 // false: settings naming no argument are skipped
};

struct CompiledShader {
  lang::FrontEndResult front_end;  // owns the AST the hidden parameters' closures read
  ir::LoweredShader lowered;
  select::SelectionResult selection;
};

// Compiles `source`. Every diagnostic (warnings too) is appended to `messages` as complete lines
// ("file:line:col: error: ..."; errors without a source location read "NAME: error: ..."); returns
// nullopt after an error.
std::optional<CompiledShader> compile_shader(const scene::ShaderSource& source, const CompileSettings& settings,
                                             std::string& messages);

// The settings a scene implies for its first object: frame, time, objectmatrix, light counts, parameters
// (unknown parameter names are errors only when the object has one surface shader).
CompileSettings compile_settings_for(const scene::Scene& scene, Precision precision);

}  // namespace mpshade::render
