// Target glsl: a surface shader as one pass, a generated GLSL fragment program (the single-pass baseline a
// user would pick today). The IR's trees and control flow become a pass::FragmentProgram; the executor
// writes it as GLSL (core/gl/fragment_program_glsl.h) and the pass simulator interprets it.
#pragma once

#include "core/select/target.h"

namespace mpshade::select {

// The glsl target (target.h). Unlimited, selection never splits a shader: every surface shader is one ShaderPass.
// glsl_target().with_limits(limits) is target "glsl:instructions=…" (--limits), which partitions a shader whose
// program exceeds a limit. isl+ math goes through the same lookup tables as gl12 (math_tables.h), built for
// binary32 registers.
const Target& glsl_target();

// The one-pass program of `shader` (what glsl_target().select returns); under `limits` (not unlimited) a program
// that exceeds one is partitioned into passes that fit (glsl_partition.h). Throws SelectionError as
// lower_math_through_tables does (a math argument without a bound, a divisor whose range holds 0), and as
// partition_program does.
SelectionResult select_glsl(const ir::Shader& shader, const SelectionOptions& options,
                            const ProgramLimits& limits = {});

// Varying conditionals and loops nest at most this deep in one fragment program (pass.h: the pass-list reader
// holds hand-written programs to the same limit).
inline constexpr int glsl_max_varying_nesting = pass::max_fragment_nesting;

}  // namespace mpshade::select
