// Synthetic pass programs for the GL benchmarks: a quad scene, and programs of N identical passes of one
// kind — every kind of pass the executor emits — shared by pass_kind_benchmark (the cost model's table)
// and fill_rate_benchmark (executor against bare OpenGL).
#pragma once

#include <string>
#include <vector>

#include "core/gl/offscreen_context.h"
#include "core/pass/pass.h"
#include "core/scene/scene.h"

namespace mpshade::perf {

// The process's one OSMesa context, created on first use.
gl::OffscreenContext& benchmark_context();

// A size × size frame of the unit quad seen head-on under one distant light toward (1, 1, 2).
scene::Scene quad_scene(int size);

enum class PassKind {
  constant,               // GeomPass ConstantColour over the object, depth EQUAL
  constant_blended,       // the same, multiplied in by a blend (DST_COLOR, ZERO)
  constant_bounding_box,  // ConstantColour over the object's screen box, under the coverage stencil bit
  texture,                // TextureLookup of "noise"
  project,                // ProjectiveLookup of "noise"
  environment,            // EnvironmentLookup of "sky"
  diffuse,                // Lighting diffuse (one distant light)
  specular,               // Lighting specular, exponent 30
  restore,                // RestoreVariable over the object
  restore_bounding_box,   // RestoreVariable over the screen box under the coverage bit
  colour_matrix,          // CopyPass ColourMatrix (scratch copy, then a drawn rectangle)
  lookup,                 // CopyPass ChannelLookup of a 256-entry table
  scale_bias,             // CopyPass ScaleBias
  dependent_read,         // CopyPass DependentRead of "noise"
  save,                   // CopyTexturePass into texture variable 0
  query,                  // QueryPass whose stencil test passes nowhere (so its loop is never taken)
  clear                   // ClearPass of stencil bit 0x01
};

inline constexpr PassKind all_pass_kinds[] = {PassKind::constant,
                                              PassKind::constant_blended,
                                              PassKind::constant_bounding_box,
                                              PassKind::texture,
                                              PassKind::project,
                                              PassKind::environment,
                                              PassKind::diffuse,
                                              PassKind::specular,
                                              PassKind::restore,
                                              PassKind::restore_bounding_box,
                                              PassKind::colour_matrix,
                                              PassKind::lookup,
                                              PassKind::scale_bias,
                                              PassKind::dependent_read,
                                              PassKind::save,
                                              PassKind::query,
                                              PassKind::clear};

// "geom_constant", "copy_lookup", … (the names of the benchmarks and of the dashboard's series).
const char* kind_name(PassKind kind);

// The depth-EQUAL state of geometry passes after the pre-pass, optionally multiplied in by a blend.
pass::PassState geometry_state(bool blend);

// A program whose first pass saves the framebuffer into texture variable 0 (so restores read a defined
// texture), then `count` passes of `kind`; it declares one texture variable and one identity lookup table.
pass::PassProgram program_of(PassKind kind, int count);

}  // namespace mpshade::perf
