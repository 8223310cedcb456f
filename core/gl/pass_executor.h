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

// The most lights one lighting pass sums (the internal lighting program's uniform arrays). Callers refuse
// larger scenes before running (core/render/multipass_render.cpp); the executor asserts it.
inline constexpr int max_lights_per_pass = 8;

struct PassStatistics {
  int pass_index = 0;
  std::string kind;  // "geom", "copy", "copytex", "query", "clear", "prepass"
  pass::SourceOrigin origin;
  long long pixels_touched = 0;  // fragments that passed every test (occlusion query)
  double gpu_milliseconds = 0;   // GL_TIME_ELAPSED
  double wall_milliseconds = 0;  // host clock around the pass, including glFinish
};

struct FrameStatistics {
  std::vector<PassStatistics> passes;
  long long pixels_touched = 0;
  double gpu_milliseconds = 0;
  double wall_milliseconds = 0;
  long long texture_bytes = 0;  // texture variables, lookup tables and the copy scratch texture
};

struct ExecutionOptions {
  Precision precision = Precision::fp32;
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

class PassExecutor {
 public:
  // Requires a current OffscreenContext. Textures are resolved on first use and kept across frames.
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
