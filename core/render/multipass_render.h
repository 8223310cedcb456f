// A scene rendered by the multipass compiler: every surface shader compiled for gl12 (shader_compilation.h),
// every texture a pass reads checked before anything runs, then the passes executed on the OSMesa
// executor (core/gl/pass_executor.h) at one precision. `mpshade render`, `mpshade conform` and the
// conformance runner render through this one function.
#pragma once

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "core/gl/pass_executor.h"
#include "core/image/image.h"
#include "core/pass/pass_text.h"
#include "core/render/shader_compilation.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"

namespace mpshade::render {

struct MultipassSettings {
  Precision precision = Precision::fp32;
  int lut_size = 0;  // entries of isl+ math tables; 0 takes select::default_lut_size(precision)
  select::CostModel cost_model = select::CostModel::passes;  // what the cover minimises (--cost-model)
  std::vector<std::string> include_directories;
  bool check_gl_after_every_pass = false;
  long long max_texture_bytes = 0;  // 0: no limit
  // Called after every pass with the framebuffer (for --dump-passes).
  std::function<void(int pass_index, const pass::SourceOrigin&, const gl::RenderTarget&)> after_pass;
};

struct MultipassRendering {
  image::Image image;  // top row first
  gl::FrameStatistics statistics;
  int pass_count = 0;    // passes the compiler emitted, over all surface shaders (the executor's pre-pass aside)
  std::string messages;  // warnings from the compiler, if any
};

struct RenderFailure {
  std::string messages;  // complete "file:line:col: error: ..." lines (or "NAME: error: ..."), ready to print
};

// The compiler's half of render_multipass: every light shader lowered and placed, every surface shader of the
// first object compiled against those lights.
struct CompiledRequest {
  scene::Scene scene;                             // the request's scene, the light shaders' lights appended
  std::vector<LoweredLightShader> light_shaders;  // in the order of request.light_shaders
  std::vector<CompiledShader> shaders;            // the first object's surface shaders, in turn
  std::string messages;                           // warnings, if any
};

// Compiles `request` at `settings.precision` (lut size and include folders from settings too). Shader and
// scene problems are a RenderFailure.
std::variant<CompiledRequest, RenderFailure> compile_request(const scene::SceneRequest& request,
                                                             const MultipassSettings& settings);

// The request's scene with the lights its light shaders become appended after its own (as compile_request
// places them), for running a pass list given without its shaders (`render --passes`). Light-shader problems
// are a RenderFailure.
std::variant<scene::Scene, RenderFailure> scene_with_shaded_lights(const scene::SceneRequest& request,
                                                                   const MultipassSettings& settings);

// The executor's half of render_multipass: checks every texture the programs read (the error names the pass's
// source line), then runs them on `scene`'s first object in turn. Requires a current gl::OffscreenContext.
std::variant<MultipassRendering, RenderFailure> execute_programs(const scene::Scene& scene,
                                                                 const std::vector<pass::ObjectProgram>& objects,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture);

// The programs of a compiled request as the executor and the simulator take them (pointing into `compiled`).
std::vector<pass::ObjectProgram> object_programs(const CompiledRequest& compiled);
// The programs of a pass-list file (pass_list_reader.h), all on the scene's first object.
std::vector<pass::ObjectProgram> object_programs(const std::vector<pass::RunnableProgram>& programs);

// Renders `request` (its scene's first object with every surface shader in turn). Requires a current
// gl::OffscreenContext. Shader, texture and scene problems are a RenderFailure; driver failures throw
// gl::GlError (an internal problem, not the user's).
std::variant<MultipassRendering, RenderFailure> render_multipass(const scene::SceneRequest& request,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture);

// The executor's read-back (bottom row first) as an image (top row first).
image::Image image_from_framebuffer(const std::vector<gl::Rgba>& pixels, int width, int height);

}  // namespace mpshade::render
