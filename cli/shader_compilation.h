// The compile pipeline both `mpshade compile` and `mpshade render` run on one shader file: front end
// (core/lang) → lowering (core/ir/lower_ast) → gl12 selection (core/select), with diagnostics printed as
// `mpshade check` prints them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/ir/lower_ast.h"
#include "core/lang/frontend.h"
#include "core/scene/scene.h"
#include "core/select/gl12.h"

namespace mpshade::cli {

struct CompileSettings {
  std::string dialect;  // "", "isl" or "isl+"
  std::vector<std::string> include_directories;
  Precision precision = Precision::fp32;
  int lut_size = 0;              // --lut-size: entries of isl+ math tables; 0 takes select::default_lut_size(precision)
  lang::UniformInputs uniforms;  // frame, time, objectmatrix, light counts
  std::vector<scene::ParameterSetting> parameters;  // --param NAME=VALUE, typed against the shader's formals
  bool unknown_parameters_are_errors = true;        // false: settings naming no argument are skipped
};

struct CompiledShader {
  lang::FrontEndResult front_end;  // owns the AST the hidden parameters' closures read
  ir::LoweredShader lowered;
  select::SelectionResult selection;
};

// Compiles `path`. Prints every diagnostic to stderr (warnings too); returns nullopt after an error,
// which is then already printed (`command` names the subcommand for errors without a source location).
std::optional<CompiledShader> compile_shader_file(const std::string& path, const CompileSettings& settings,
                                                  const char* command);

}  // namespace mpshade::cli
