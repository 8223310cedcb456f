// The bare-OpenGL reference of fill_rate_benchmark: the frame a one-kind program of pass_programs.h makes
// (clear, depth pre-pass marking the coverage bit, N passes, read-back), drawn the way a hand-written GL
// program would: GL state and uniforms set once, a minimal GLSL program per kind (for lighting a bare
// Blinn-Phong quad, one distant light written into the shader), no queries except the query pass's own.
// What the executor costs beyond this is its overhead (issue 18).
//
// Constant-colour and scale-and-bias passes have two references. `literal` writes the values into the shader as
// constants, the fastest a hand-written program can be: llvmpipe specialises such a shader (at rgba8 a constant
// colour fills about 1.5× faster than the same colour read from a uniform, perf/README.md). `uniform` reads them
// from uniforms, as the executor does (a pass list's values are data, not one program per value): the same work.
#pragma once

#include <memory>

#include "core/support/precision.h"
#include "perf/pass_programs.h"

namespace mpshade::perf {

// How a bare constant-colour or scale-and-bias pass gets its values (other kinds ignore it).
enum class BareConstant { literal, uniform };

bool draws_constant_colour(PassKind kind);
// Whether `kind` has the two references above (constant colours, scale and bias).
bool has_uniform_reference(PassKind kind);

class BareFrame {
 public:
  // Requires benchmark_context(); `scene` is quad_scene(size) (its first object is drawn).
  BareFrame(const scene::Scene& scene, PassKind kind, Precision precision,
            BareConstant constant = BareConstant::literal);
  ~BareFrame();
  BareFrame(const BareFrame&) = delete;
  BareFrame& operator=(const BareFrame&) = delete;

  // Renders one frame of `passes` passes and reads it back; returns the fragments the last pass wrote
  // (occlusion query around it), so that the caller can check both sides fill the same pixels.
  long long run(int passes);
  // Pixels of the object's screen box: what copy, query and clear passes process.
  long long box_pixels() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mpshade::perf
