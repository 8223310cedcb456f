// Runs a pass list on OSMesa: the GL oracle of the three (docs/ARCHITECTURE.md, "Three oracles").
//
// One frame: clear, then per object a depth pre-pass that also marks the object's visible pixels in the
// coverage stencil bit, then the object's passes in order, each with exactly the GL state it carries.
// Pixel operations and fragment lighting are small fixed internal programs, one operation each, never a
// fused shader: the point is to execute and measure the multipass ISA itself.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/gl/render_target.h"
#include "core/pass/pass.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"

namespace mpshade::gl {

// The stencil bit the pre-pass sets on the current object's visible pixels; bounding-box passes test it.
// Varying conditionals may use the other seven bits.
inline constexpr unsigned coverage_stencil_bit = 0x80;

// What a frame measures besides its image (perf/README.md, "Where the executor's time goes").
enum class StatisticsLevel {
  none,      // no queries but a query pass's own: the frame as fast as the GL runs it
  frame,     // fragments per pass (occlusion queries, read after the frame) and one GPU timer over the frame
  per_pass,  // also GPU and wall time per pass: each pass then waits for its timer (llvmpipe rasterises a batch of
             // passes tile by tile, so a pass's time exists only if the pass is its own batch)
};

// The most lights one lighting pass sums (the internal lighting program's uniform arrays). Callers refuse
// larger scenes before running (core/render/multipass_render.cpp); the executor asserts it.
inline constexpr int max_lights_per_pass = 8;

struct PassStatistics {
  int pass_index = 0;
  std::string kind;  // "geom", "copy", "copytex", "query", "clear", "shader", "prepass"
  pass::SourceOrigin origin;
  long long pixels_touched = 0;  // fragments that passed every test (occlusion query); level frame and up
  double gpu_milliseconds = 0;   // GL_TIME_ELAPSED; level per_pass only
  double wall_milliseconds = 0;  // host clock around the pass, waiting for it; level per_pass only
};

struct FrameStatistics {
  std::vector<PassStatistics> passes;  // every pass run, loop iterations included, at every level
  long long pixels_touched = 0;        // level frame and up
  double gpu_milliseconds = 0;         // level frame and up: the frame's timer, or the sum over the passes
  double wall_milliseconds = 0;        // the whole of run(): clear, passes and read-back
  long long texture_bytes = 0;         // texture variables, lookup tables and the copy scratch texture
};

struct ExecutionOptions {
  Precision precision = Precision::fp32;
  StatisticsLevel statistics = StatisticsLevel::per_pass;
  pass::Colour background{0, 0, 0, 0};
  bool check_gl_after_every_pass = false;
  // Texture variables, lookup tables and the copy scratch may use at most this many bytes (0: no
  // limit); a program over it is refused before any pass runs, naming the save that crosses it.
  long long max_texture_bytes = 0;
  // Called after every pass with its index and the framebuffer (for --dump-passes).
  std::function<void(int pass_index, const pass::SourceOrigin&, const RenderTarget&)> after_pass;
};

struct FrameResult {
  std::vector<Rgba> pixels;  // bottom row first
  FrameStatistics statistics;
};

// The vertex stage of every program that draws the mesh in a pass (an invariant position, so that depth EQUAL
// matches the pre-pass) and of every program that draws an object's screen rectangle (uniform `rectangle`:
// x0, y0, x1, y1 in normalised device coordinates). Public for perf/bare_gl.h, whose bare-OpenGL frames
// must rasterise exactly the executor's fragments.
const char* mesh_pass_vertex_source();
const char* rectangle_pass_vertex_source();

class PassExecutor {
 public:
  // Requires a current OffscreenContext. Textures are resolved on first use and kept across frames, as are the
  // framebuffer, the copy scratch and the texture variables (a frame allocates nothing it had before).
  PassExecutor(const scene::Scene& scene, scene::TextureResolver resolve_texture);
  ~PassExecutor();
  PassExecutor(const PassExecutor&) = delete;
  PassExecutor& operator=(const PassExecutor&) = delete;

  // Renders one frame. Throws GlError for driver failures and UserError naming the pass for
  // inputs the scene cannot satisfy (an unknown texture, a loop past its iteration bound).
  FrameResult run(const std::vector<pass::ObjectProgram>& objects, const ExecutionOptions& options);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mpshade::gl
