// Target combiners: gl12's passes with runs of blends folded into chains of texture-environment stages
// (ARB_texture_env_combine, after McCool and Heidrich's texture shaders). A run of geometry passes that each
// combine one texture or constant with the framebuffer becomes one pass whose stages combine them before the
// framebuffer is touched, so a shader never takes more passes than on gl12 (core/select/README.md, "combiners").
#pragma once

#include "core/select/target.h"

namespace mpshade::select {

const Target& combiners_target();

// Stages one combiner pass may chain: the texture units of fixed-function texturing. Mesa's llvmpipe exposes 8
// (GL_MAX_TEXTURE_UNITS); the render driver checks the context's own count before GL runs.
inline constexpr int combiners_max_stages = 8;

// gl12's program with every foldable run of passes folded (what combiners_target().select returns). A run is
// folded only where the stages' clamps to [0, 1] are the clamps gl12 applies anyway: isl (every fragment
// colour is clamped), or a fixed-point framebuffer (rgba8, whose stores and blend inputs clamp).
SelectionResult select_combiners(const ir::Shader& shader, const SelectionOptions& options);

// The folding alone, on a gl12 program selected with `options` (exposed for the tests): runs of passes become
// combiner passes with at most `max_stages` stages; every other pass is kept, and loops' jumps are renumbered.
// A texture is folded only when options.texture_ranges knows its texels lie in [0, 1]. `explanation` gets one
// line per folded run.
pass::PassProgram fold_into_stages(const pass::PassProgram& gl12_program, const SelectionOptions& options,
                                   int max_stages, std::string& explanation);

}  // namespace mpshade::select
