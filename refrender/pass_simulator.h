// The pass simulator: runs a pass list on CPU images, the second of the three oracles.
//
// It replays exactly what the GL executor does (core/gl/pass_executor.h) — per-object depth pre-pass with
// the coverage stencil bit, then each pass with its blend, mask, stencil and alpha-test state — from the
// same per-object G-buffers, with the reference's texture sampling and lighting formulas:
// - exact mode: fp64 arithmetic, nothing rounded; nothing clamped except what an rgba8 (fixed-point) buffer
//   implies, since the compiler relies on that range: stores and blend sources in [0, 1]. Against the
//   reference interpreter it isolates compiler bugs (wrong lowering).
// - emulate mode: every GPU computation rounded to binary32 and every framebuffer, texture-variable and
//   lookup-table store emulated for the precision (refrender/format_emulation.h). Against the GL executor
//   it isolates executor and driver bugs.
//
// Passes the simulator cannot replay from a G-buffer are refused as internal errors: geometry passes
// must use the depth test EQUAL and keep the stencil on depth failure (hidden fragments leave no trace
// in a G-buffer), and bounding-box and copy passes must not depth-test.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/gl/gbuffer.h"
#include "core/pass/pass.h"
#include "core/scene/scene.h"
#include "core/scene/texture.h"
#include "core/support/precision.h"

namespace mpshade::reference {

enum class SimulationMode { exact, emulate };

struct SimulationOptions {
  SimulationMode mode = SimulationMode::exact;
  Precision precision = Precision::fp32;  // emulate mode: the format; exact mode: rgba8's range only
  pass::Colour background{0, 0, 0, 0};
  // Called after every executed pass (loop bodies once per iteration) with the object's number in `objects`,
  // the pass index and the framebuffer (bottom row first), as the executor's ExecutionOptions::after_pass.
  std::function<void(std::size_t object, int pass_index, const std::vector<std::array<double, 4>>& framebuffer)>
      after_pass;
};

struct SimulatedImage {
  int width = 0;
  int height = 0;
  std::vector<std::array<double, 4>> pixels;  // bottom row first
};

// object_gbuffers[i] is the G-buffer of objects[i]'s object rasterised alone, with position, normal,
// texcoord and depth. Throws UserError for unknown textures and runaway loops, as the executor.
SimulatedImage simulate_passes(const scene::Scene& scene, const std::vector<gl::GBuffer>& object_gbuffers,
                               const std::vector<pass::ObjectProgram>& objects,
                               const scene::TextureResolver& resolve_texture, const SimulationOptions& options);

}  // namespace mpshade::reference
