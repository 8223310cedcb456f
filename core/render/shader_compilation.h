// The compile pipeline every tool runs on one surface shader: front end (core/lang) → lowering
// (core/ir/lower_ast) → the cost model's choice of one-pass variables to save (lowering again if any) → the
// target's selection (core/select/target.h). `mpshade compile`, `mpshade render`, `mpshade conform`
// and the conformance runner all call this one function.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/ir/lower_ast.h"
#include "core/lang/frontend.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"
#include "core/select/gl12.h"
#include "core/select/target.h"

namespace mpshade::render {

// The most passes one shader may compile to: the 200 000 statements `repeat` may unroll (core/ir/README.md) at
// about one pass each, with room for the passes a statement can need beyond one.
inline constexpr std::size_t max_passes = 400000;

struct CompileSettings {
  std::string target{select::default_target_name};  // a target name, or a configured one (select::find_target)
  std::string dialect;                              // "", "isl" or "isl+": overrides the source's own when not empty
  std::vector<std::string> include_directories;
  Precision precision = Precision::fp32;
  int lut_size = 0;  // entries of isl+ math tables; 0 takes select::default_lut_size(precision)
  select::CostModel cost_model = select::CostModel::passes;  // what the cover minimises (--cost-model)
  lang::UniformInputs uniforms;                              // frame, time, objectmatrix, light counts
  std::vector<scene::ParameterSetting> parameters;           // NAME=VALUE, typed against the shader's formals
  bool unknown_parameters_are_errors = true;                 // false: settings naming no argument are skipped
  // What the value-range analysis may assume: Σ colour · intensity per channel over the ambient and over the
  // direct lights that no light shader colours (those bound their own terms). Unbounded: no scene known.
  pass::Colour ambient_light_sum{ir::infinite, ir::infinite, ir::infinite, ir::infinite};
  pass::Colour direct_light_sum{ir::infinite, ir::infinite, ir::infinite, ir::infinite};
  // The scene's direct lights (select::SelectionOptions::direct_light_count); nullopt without a scene.
  std::optional<int> direct_light_count = std::nullopt;
  // Lights coloured by light shaders (lowered by lower_light_shader; they must outlive the compilation).
  std::vector<ir::ShadedLight> shaded_lights;
  // A surface shader's lightVector before any setupLight (compile_settings_for: direct light 0's); unset, the
  // lowering's default (0, 0, 1, 0), as `mpshade compile` has no scene.
  std::optional<std::array<double, 4>> surface_light_vector;
  // The hull of each texture's texels (texture_value_ranges); a texture not listed is taken as [0, 1].
  ir::TextureRanges texture_ranges{};
};

// The interval per channel the value-range analysis takes for a texture: [0, 1] widened to hold every texel
// (so textures inside [0, 1] compile as before), unbounded in a channel that holds NaN or an infinity.
ir::ChannelIntervals texture_value_range(const scene::TextureImage& texture);

// texture_value_range of every built-in texture: what the compiler knows without a scene's texture folder.
ir::TextureRanges builtin_texture_ranges();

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

// A light shader lowered for the lights of a surface shader's lighting built-ins (ir::ShadedLight).
struct LoweredLightShader {
  lang::FrontEndResult front_end;  // owns the AST the lowered shader's closures read
  ir::LoweredShader lowered;
  scene::Light light;  // the light it becomes: its kind, placement and `shader`
};

// Reads `spec`'s light shader and places the light it becomes (`light`; `lowered` still empty). A shader that
// is not a light shader is an error appended to `messages`; nullopt then.
std::optional<LoweredLightShader> read_light_shader(const scene::LightShaderSpec& spec, const CompileSettings& settings,
                                                    std::string& messages);

// Lowers a light shader read by read_light_shader (with `settings` of the scene that includes its light, so
// that numdirectlights and numambientlights count it): its shadermatrix is the light's placement and
// lightVector starts as that placement's row 2 (distant) or 3 (point). Parameters come from `settings` (names it
// lacks are skipped). One gl12 cannot use (ir::light_shader_problem) is an error appended to `messages`; false
// then.
bool lower_light_shader(LoweredLightShader& light, const CompileSettings& settings, std::string& messages);

// The settings a scene implies for its first object: frame, time, objectmatrix, light counts and the
// lights' sums, parameters (unknown parameter names are errors only when the object has one surface shader).
// `scene.lights` must include the lights light shaders become.
CompileSettings compile_settings_for(const scene::Scene& scene, Precision precision);

}  // namespace mpshade::render
