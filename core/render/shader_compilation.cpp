// The one compile pipeline (see shader_compilation.h).
#include "core/render/shader_compilation.h"

#include <algorithm>
#include <cmath>

#include "core/render/shader_reading.h"
#include "core/scene/scene_settings.h"
#include "core/support/internal_error.h"

namespace mpshade::render {

namespace {

void append_diagnostics(const lang::FrontEndResult& result, std::string& messages) {
  messages += result.diagnostics->render_all();
}

// A --param value typed against the shader formal `declaration`: 1 number (float), 4 (color) or 16
// (matrix, row-major); strings as written.
std::optional<lang::Value> parameter_value(const scene::ParameterSetting& setting,
                                           const lang::ast::VarDecl& declaration, std::string& error) {
  lang::BaseType base = declaration.declared.base;
  if (declaration.declared.is_array()) {
    error = "array parameters cannot be set as NAME=VALUE";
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

// Binds `settings.parameters` to the formals of `shader` (uniform ones as shader arguments, the others as
// parameter values). Settings naming no formal are skipped unless `unknown_are_errors`. False after an
// error appended to `messages`.
bool bind_parameters(const lang::FrontEndResult& front_end, const std::string& path, const CompileSettings& settings,
                     bool unknown_are_errors, ir::LoweringInputs& inputs, std::string& messages) {
  const lang::ast::FunctionDef* shader = front_end.program->shader;
  for (const scene::ParameterSetting& setting : settings.parameters) {
    const lang::ast::VarDecl* formal = nullptr;
    for (const auto& parameter : shader->parameters)
      if (parameter->name == setting.name) formal = parameter.get();
    if (!formal && !unknown_are_errors) continue;
    if (!formal) {
      append_diagnostics(front_end, messages);
      messages += path + ": error: parameter " + setting.name + ": shader '" + shader->name + "' has no parameter '" +
                  setting.name + "'\n";
      return false;
    }
    std::string error;
    std::optional<lang::Value> value = parameter_value(setting, *formal, error);
    if (!value) {
      append_diagnostics(front_end, messages);
      messages.append(path).append(": error: parameter ").append(setting.name).append("=").append(setting.value);
      messages.append(": ").append(error).append("\n");
      return false;
    }
    if (formal->declared.data_class == lang::DataClass::uniform) {
      inputs.uniforms.shader_arguments[setting.name] = *value;
    } else {
      inputs.parameters[setting.name] = *value;
    }
  }
  return true;
}

lang::FrontEndOptions front_end_options(const CompileSettings& settings) {
  lang::FrontEndOptions options;
  if (!settings.dialect.empty()) options.dialect = lang::parse_dialect(settings.dialect);
  options.preprocess.include_directories = settings.include_directories;
  options.uniforms = settings.uniforms;
  return options;
}

lang::Value matrix_value(const scene::Matrix4& m) {
  lang::Value value = lang::Value::identity_matrix();
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) value.numbers[i * 4 + j] = m[static_cast<int>(i)][static_cast<int>(j)];
  return value;
}

// The lowering's one-pass question, asked of the target.
ir::OnePassQuestion one_pass_question(const select::Target& target) {
  return [&target](const ir::Expressions& expressions, ir::NodeId root) {
    return target.draws_in_one_pass(expressions, root);
  };
}

}  // namespace

std::optional<LoweredLightShader> read_light_shader(const scene::LightShaderSpec& spec, const CompileSettings& settings,
                                                    std::string& messages) {
  LoweredLightShader result{read_shader(spec.source, front_end_options(settings)), {}, {}};
  lang::FrontEndResult& front_end = result.front_end;
  const std::string& path = spec.source.name;
  if (!front_end.ok()) {
    append_diagnostics(front_end, messages);
    return std::nullopt;
  }
  const lang::ast::FunctionDef* shader = front_end.program->shader;
  if (!shader || !shader->shader || !lang::ast::is_light_shader(*shader->shader)) {
    append_diagnostics(front_end, messages);
    messages += path + ": error: " +
                (shader ? "'" + shader->name + "' is not a light shader" : std::string("defines no shader")) +
                " (a light needs an ambientlight, distantlight or pointlight shader)\n";
    return std::nullopt;
  }
  result.light = scene::place_light_shader(spec, light_kind_of(*shader->shader));
  return result;
}

bool lower_light_shader(LoweredLightShader& result, const CompileSettings& settings, std::string& messages) {
  lang::FrontEndResult& front_end = result.front_end;
  const std::string& path = result.light.shader->name;
  const select::Target* target = select::find_target(settings.target);
  if (!target) {
    messages += path + ": error: unknown target '" + settings.target + "' (the targets are " +
                select::target_names_text() + ")\n";
    return false;
  }
  ir::LoweringInputs inputs;
  inputs.uniforms = settings.uniforms;
  inputs.drawable_in_one_pass = one_pass_question(*target);
  if (!bind_parameters(front_end, path, settings, false, inputs, messages)) return false;
  // Spec XI: a light shader's shadermatrix is its light's; lightVector starts as its row 2 or 3.
  const scene::Light& light = result.light;
  inputs.parameters["shadermatrix"] = matrix_value(light.shadermatrix);
  const std::array<double, 4> vector = scene::light_vector_of(light);
  inputs.parameters["lightVector"] = lang::Value::of_color(vector[0], vector[1], vector[2], vector[3]);
  std::optional<ir::LoweredShader> lowered =
      ir::lower_shader(*front_end.program, *front_end.sources, inputs, *front_end.diagnostics);
  if (lowered) {
    if (std::optional<ir::LightShaderProblem> problem = ir::light_shader_problem(*lowered)) {
      if (problem->range.valid()) {
        front_end.diagnostics->error(problem->range, problem->message);
      } else {
        append_diagnostics(front_end, messages);
        messages += path + ": error: " + problem->message + "\n";
        return false;
      }
      lowered.reset();
    }
  }
  append_diagnostics(front_end, messages);
  if (!lowered) return false;
  result.lowered = std::move(*lowered);
  return true;
}

ir::ChannelIntervals texture_value_range(const scene::TextureImage& texture) {
  ir::ChannelIntervals range;
  for (std::size_t c = 0; c < 4; ++c) {
    double low = 0, high = 1;
    bool finite = true;
    for (const scene::Texel& texel : texture.texels) {
      const double value = texel[c];
      finite = finite && std::isfinite(value);
      low = std::min(low, value);
      high = std::max(high, value);
    }
    range[c] = finite ? ir::Interval{low, high} : ir::Interval{-ir::infinite, ir::infinite};
  }
  return range;
}

ir::TextureRanges builtin_texture_ranges() {
  // Measured once: the built-in textures never change.
  static const ir::TextureRanges ranges = [] {
    ir::TextureRanges measured;
    for (std::string_view name : scene::builtin_texture_names())
      measured[std::string(name)] = texture_value_range(*scene::builtin_texture(name));
    return measured;
  }();
  return ranges;
}

CompileSettings compile_settings_for(const scene::Scene& scene, Precision precision) {
  CompileSettings settings;
  settings.precision = precision;
  settings.uniforms.frame = scene.frame;
  settings.uniforms.time = scene.time();
  settings.uniforms.objectmatrix.emplace();
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      (*settings.uniforms.objectmatrix)[i * 4 + j] =
          scene.objects.at(0).object_to_world[static_cast<int>(i)][static_cast<int>(j)];
  double ambient = 0, direct = 0;
  settings.ambient_light_sum = {0, 0, 0, 1};
  settings.direct_light_sum = {0, 0, 0, 1};
  for (const scene::Light& light : scene.lights) {
    bool is_ambient = light.kind == scene::LightKind::ambient;
    (is_ambient ? ambient : direct) += 1;
    // A light shader's light bounds its own term: its colour is imported as a tree the range analysis
    // follows, or folded into the pass as the constant it is.
    if (light.shader) continue;
    pass::Colour& sum = is_ambient ? settings.ambient_light_sum : settings.direct_light_sum;
    sum[0] += light.colour.x * light.intensity;
    sum[1] += light.colour.y * light.intensity;
    sum[2] += light.colour.z * light.intensity;
  }
  settings.uniforms.numambientlights = ambient;
  settings.uniforms.numdirectlights = direct;
  settings.direct_light_count = static_cast<int>(direct);
  // A surface shader's lightVector before any setupLight is setupLight(0)'s: direct light 0's, as the
  // reference has it (refrender/README.md), or (0, 0, 0, 0) without a direct light.
  settings.surface_light_vector = {0, 0, 0, 0};
  for (const scene::Light& light : scene.lights) {
    if (light.kind == scene::LightKind::ambient) continue;
    settings.surface_light_vector = scene::light_vector_of(light);
    break;
  }
  settings.parameters = scene.parameters;
  // With several shaders a parameter may belong to any of them; with one it must name one of its arguments.
  settings.unknown_parameters_are_errors = scene.objects.at(0).surface_shaders.size() == 1;
  return settings;
}

std::optional<CompiledShader> compile_shader(const scene::ShaderSource& source, const CompileSettings& settings,
                                             std::string& messages) {
  CompiledShader compiled{read_shader(source, front_end_options(settings)), {}, {}};
  lang::FrontEndResult& front_end = compiled.front_end;
  const std::string& path = source.name;
  if (!front_end.ok()) {
    append_diagnostics(front_end, messages);
    return std::nullopt;
  }
  const lang::ast::FunctionDef* shader = front_end.program->shader;
  if (!shader) {
    append_diagnostics(front_end, messages);
    messages += path + ": error: defines no shader\n";
    return std::nullopt;
  }

  const select::Target* target = select::find_target(settings.target);
  if (!target) {
    messages += path + ": error: unknown target '" + settings.target + "' (the targets are " +
                select::target_names_text() + ")\n";
    return std::nullopt;
  }
  ir::LoweringInputs inputs;
  inputs.uniforms = settings.uniforms;
  inputs.drawable_in_one_pass = one_pass_question(*target);
  inputs.shaded_lights = settings.shaded_lights;
  if (settings.surface_light_vector) {
    const std::array<double, 4>& vector = *settings.surface_light_vector;
    inputs.parameters["lightVector"] = lang::Value::of_color(vector[0], vector[1], vector[2], vector[3]);
  }
  if (!bind_parameters(front_end, path, settings, settings.unknown_parameters_are_errors, inputs, messages))
    return std::nullopt;

  std::optional<ir::LoweredShader> lowered =
      ir::lower_shader(*front_end.program, *front_end.sources, inputs, *front_end.diagnostics);
  append_diagnostics(front_end, messages);
  if (!lowered) return std::nullopt;
  compiled.lowered = std::move(*lowered);
  try {
    select::SelectionOptions selection;
    selection.precision = settings.precision;
    selection.lut_size = settings.lut_size;
    selection.ambient_light_sum = settings.ambient_light_sum;
    selection.direct_light_sum = settings.direct_light_sum;
    selection.direct_light_count = settings.direct_light_count;
    selection.texture_ranges = builtin_texture_ranges();
    for (const auto& [name, range] : settings.texture_ranges) selection.texture_ranges[name] = range;
    selection.cost_model = settings.cost_model;
    // A one-pass variable is redrawn at each use; where the cost model finds a save plus restores cheaper,
    // lower again saving it. The second lowering reads the same AST with the same inputs, so it reports
    // nothing the first did not: its diagnostics are dropped.
    inputs.saved_one_pass_variables = target->variables_worth_saving(compiled.lowered.shader, selection);
    if (!inputs.saved_one_pass_variables.empty()) {
      lang::Diagnostics repeated(*front_end.sources);
      std::optional<ir::LoweredShader> relowered =
          ir::lower_shader(*front_end.program, *front_end.sources, inputs, repeated);
      MPSHADE_ASSERT(relowered.has_value(), "a shader that lowered once failed to lower again saving variables");
      compiled.lowered = std::move(*relowered);
    }
    compiled.selection = target->select(compiled.lowered.shader, selection);
    const std::vector<pass::Pass>& passes = compiled.selection.program.passes;
    if (passes.size() > max_passes) {
      pass::SourceOrigin last;
      std::visit([&](const auto& p) { last = p.origin; }, passes[max_passes]);
      throw select::SelectionError(last, "the shader needs " + std::to_string(passes.size()) +
                                             " passes, over the limit of " + std::to_string(max_passes) + " (pass " +
                                             std::to_string(max_passes) +
                                             " comes from here): shorten the loop or the program");
    }
  } catch (const select::SelectionError& error) {
    // GCC style with the statement's source line and caret when the lowering knows the statement.
    const pass::SourceOrigin& origin = error.origin();
    auto statement = compiled.lowered.statement_ranges.find({origin.file, origin.line});
    if (statement != compiled.lowered.statement_ranges.end()) {
      lang::Diagnostic diagnostic{lang::Severity::error, statement->second, error.what(), {}};
      messages += front_end.diagnostics->render(diagnostic);
    } else {
      messages += (origin.file.empty() ? path : origin.file) + ":" + std::to_string(origin.line) +
                  ": error: " + error.what() + "\n";
    }
    return std::nullopt;
  }
  return compiled;
}

}  // namespace mpshade::render
