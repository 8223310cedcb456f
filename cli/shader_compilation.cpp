// The compile pipeline shared by compile and render (see shader_compilation.h).
#include "cli/shader_compilation.h"

#include <cstdio>

#include "core/scene/scene_settings.h"

namespace mpshade::cli {

namespace {

void print_diagnostics(const lang::FrontEndResult& result, const char* command) {
  std::string text = result.diagnostics->render_all();
  if (text.empty()) return;
  if (!result.program) {
    std::fprintf(stderr, "mpshade %s: %s", command, text.c_str());
  } else {
    std::fputs(text.c_str(), stderr);
  }
}

// A --param value typed against the shader formal `declaration`: 1 number (float), 4 (color) or 16
// (matrix, row-major); strings as written.
std::optional<lang::Value> parameter_value(const scene::ParameterSetting& setting,
                                           const lang::ast::VarDecl& declaration, std::string& error) {
  lang::BaseType base = declaration.declared.base;
  if (declaration.declared.is_array()) {
    error = "array parameters cannot be set from the command line";
    return std::nullopt;
  }
  if (base == lang::BaseType::string) return lang::Value::of_string(setting.value);
  std::size_t count = base == lang::BaseType::color ? 4 : base == lang::BaseType::matrix ? 16 : 1;
  auto numbers = scene::parse_numbers(setting.value, count);
  if (const auto* problem = std::get_if<std::string>(&numbers)) {
    if (count == 4) {  // a float converts to a color (replicated), as in ISL
      auto single = scene::parse_numbers(setting.value, 1);
      if (const auto* one = std::get_if<std::vector<double>>(&single))
        return lang::convert_value(lang::Value::of_float((*one)[0]), base);
    }
    error = std::string(lang::base_type_name(base)) + " expects " + std::to_string(count) + " numbers: " + *problem;
    return std::nullopt;
  }
  const auto& v = std::get<std::vector<double>>(numbers);
  lang::Value value;
  value.base = base;
  for (std::size_t i = 0; i < count; ++i) value.numbers[i] = v[i];
  return value;
}

}  // namespace

std::optional<CompiledShader> compile_shader_file(const std::string& path, const CompileSettings& settings,
                                                  const char* command) {
  lang::FrontEndOptions options;
  if (!settings.dialect.empty()) options.dialect = lang::parse_dialect(settings.dialect);
  options.preprocess.include_directories = settings.include_directories;
  options.uniforms = settings.uniforms;
  CompiledShader compiled{lang::parse_and_check(path, options), {}, {}};
  lang::FrontEndResult& front_end = compiled.front_end;
  if (!front_end.ok()) {
    print_diagnostics(front_end, command);
    return std::nullopt;
  }
  const lang::ast::FunctionDef* shader = front_end.program->shader;
  if (!shader) {
    print_diagnostics(front_end, command);
    std::fprintf(stderr, "mpshade %s: error: %s defines no shader\n", command, path.c_str());
    return std::nullopt;
  }

  ir::LoweringInputs inputs;
  inputs.uniforms = settings.uniforms;
  for (const scene::ParameterSetting& setting : settings.parameters) {
    const lang::ast::VarDecl* formal = nullptr;
    for (const auto& parameter : shader->parameters)
      if (parameter->name == setting.name) formal = parameter.get();
    if (!formal && !settings.unknown_parameters_are_errors) continue;
    if (!formal) {
      print_diagnostics(front_end, command);
      std::fprintf(stderr, "mpshade %s: error: --param %s: shader '%s' has no parameter '%s'\n", command,
                   setting.name.c_str(), shader->name.c_str(), setting.name.c_str());
      return std::nullopt;
    }
    std::string error;
    std::optional<lang::Value> value = parameter_value(setting, *formal, error);
    if (!value) {
      print_diagnostics(front_end, command);
      std::fprintf(stderr, "mpshade %s: error: --param %s=%s: %s\n", command, setting.name.c_str(),
                   setting.value.c_str(), error.c_str());
      return std::nullopt;
    }
    if (formal->declared.data_class == lang::DataClass::uniform) {
      inputs.uniforms.shader_arguments[setting.name] = *value;
    } else {
      inputs.parameters[setting.name] = *value;
    }
  }

  std::optional<ir::LoweredShader> lowered =
      ir::lower_shader(*front_end.program, *front_end.sources, inputs, *front_end.diagnostics);
  print_diagnostics(front_end, command);
  if (!lowered) return std::nullopt;
  compiled.lowered = std::move(*lowered);
  try {
    select::SelectionOptions selection;
    selection.precision = settings.precision;
    selection.lut_size = settings.lut_size;
    compiled.selection = select::select_gl12(compiled.lowered.shader, selection);
  } catch (const select::SelectionError& error) {
    // GCC style with the statement's source line and caret when the lowering knows the statement.
    const pass::SourceOrigin& origin = error.origin();
    auto statement = compiled.lowered.statement_ranges.find({origin.file, origin.line});
    if (statement != compiled.lowered.statement_ranges.end()) {
      lang::Diagnostic diagnostic{lang::Severity::error, statement->second, error.what(), {}};
      std::fputs(front_end.diagnostics->render(diagnostic).c_str(), stderr);
    } else {
      std::fprintf(stderr, "%s:%d: error: %s\n", origin.file.empty() ? path.c_str() : origin.file.c_str(), origin.line,
                   error.what());
    }
    return std::nullopt;
  }
  return compiled;
}

}  // namespace mpshade::cli
