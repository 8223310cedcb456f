// A scene rendered by the multipass compiler: every surface shader compiled for the target (shader_compilation.h),
// every texture a pass reads checked before anything runs, then the passes executed on the OSMesa
// executor (core/gl/pass_executor.h) at one precision. `mpshade render`, `mpshade conform` and the
// conformance runner render through this one function.
#pragma once

#include <functional>
#include <optional>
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
  std::string target{select::default_target_name};  // what the shaders compile for (--target)
  Precision precision = Precision::fp32;
  int lut_size = 0;  // entries of isl+ math tables; 0 takes select::default_lut_size(precision)
  select::CostModel cost_model = select::CostModel::passes;  // what the cover minimises (--cost-model)
  std::vector<std::string> include_directories;
  bool check_gl_after_every_pass = false;
  long long max_texture_bytes = 0;  // 0: no limit
  // The estimated memory of one frame (framebuffers, texture variables, tables, read-back) may be at most this
  // (0: no limit); a larger scene is refused before any GL call (--max-memory-mb).
  long long max_memory_bytes = 0;
  // The value ranges of file textures, measured at load (render_multipass fills it from the textures it
  // resolves and compiles again when one lies outside [0, 1]); built-in textures are known to the compiler.
  ir::TextureRanges texture_ranges{};
  // Called after every pass of the first frame with the framebuffer (for --dump-passes).
  std::function<void(int pass_index, const pass::SourceOrigin&, const gl::RenderTarget&)> after_pass;
  // Frames rendered again after the first (cold) one, for steady-state timing (render --frames). The first
  // frame pays llvmpipe's shader JIT and the first touch of every texture, so rates come from these.
  int timed_frames = 0;
  // What the first and the timed frames measure: fragments per pass and a frame timer by default (the
  // conformance runner reports them); `none` for the fastest frames.
  gl::StatisticsLevel statistics = gl::StatisticsLevel::frame;
  // One more warm frame, after the timed ones, with GPU and wall time per pass (render --stats): each of
  // its passes waits for its own timer, so it is never one of the timed frames.
  bool per_pass_statistics = false;
};

struct MultipassRendering {
  image::Image image;                             // top row first (of the first frame)
  gl::FrameStatistics statistics;                 // of the first frame: cold, it includes llvmpipe's shader JIT
  std::vector<gl::FrameStatistics> timed_frames;  // settings.timed_frames warm frames, in order
  std::optional<gl::FrameStatistics> per_pass;    // the per-pass frame, when settings ask for it
  double compile_milliseconds = 0;                // front end, lowering and selection of every shader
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

// The executor's input for `compiled`: each surface shader's program, in turn on object 0, with its hidden
// parameters' values. The programs point into `compiled`, which must outlive the result.
std::vector<pass::ObjectProgram> object_programs(const CompiledRequest& compiled);
// The programs of a pass-list file (pass_list_reader.h), all on the scene's first object.
std::vector<pass::ObjectProgram> object_programs(const std::vector<pass::RunnableProgram>& programs);

// The executor's half of render_multipass: checks every texture the programs read (the error names the pass's
// source line) and the executor's limits, then runs them on `scene`'s first object in turn (with the timed and
// per-pass frames of `settings`). Requires a current gl::OffscreenContext.
std::variant<MultipassRendering, RenderFailure> execute_programs(const scene::Scene& scene,
                                                                 const std::vector<pass::ObjectProgram>& objects,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture);

// The passes the compiler emitted for a request, over all its surface shaders (MultipassRendering::pass_count;
// `mpshade perf passcount` counts this without rendering).
int pass_count(const CompiledRequest& compiled);

// Renders `request` (its scene's first object with every surface shader in turn). Requires a current
// gl::OffscreenContext. Shader, texture and scene problems are a RenderFailure; driver failures throw
// gl::GlError (an internal problem, not the user's).
std::variant<MultipassRendering, RenderFailure> render_multipass(const scene::SceneRequest& request,
                                                                 const MultipassSettings& settings,
                                                                 const scene::TextureResolver& resolve_texture);

// The executor's read-back (bottom row first) as an image (top row first).
image::Image image_from_framebuffer(const std::vector<gl::Rgba>& pixels, int width, int height);

}  // namespace mpshade::render
