// The bare-OpenGL reference of fill_rate_benchmark: the frame a one-kind program of pass_programs.h makes
// (clear, depth pre-pass marking the coverage bit, N passes, read-back), drawn the way a hand-written GL
// program would: GL state and uniforms set once, a minimal GLSL program per kind (for lighting a bare
// Blinn-Phong quad, one distant light written into the shader), no queries except the query pass's own.
// What the executor costs beyond this is its overhead (issue 18).
#pragma once

#include <memory>

#include "core/support/precision.h"
#include "perf/pass_programs.h"

namespace mpshade::perf {

class BareFrame {
 public:
  // Requires benchmark_context(); `scene` is quad_scene(size) (its first object is drawn).
  BareFrame(const scene::Scene& scene, PassKind kind, Precision precision);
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
