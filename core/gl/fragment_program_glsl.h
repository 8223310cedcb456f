// The GLSL text of the executor's shading: the lighting formulas as a function (shared by the lighting passes and
// the fragment programs of target glsl), and a whole pass::FragmentProgram written as one fragment shader.
#pragma once

#include <string>
#include <vector>

#include "core/pass/pass.h"
#include "core/scene/scene.h"

namespace mpshade::gl {

// `vec3 NAME()`: the diffuse or specular sum over `lights` (the formulas of refrender/lighting.h), reading the
// uniforms PREFIXlight_colour[n], PREFIXlight_vector[n] and, for specular, PREFIXexponent and PREFIXeye or
// PREFIXto_viewer_orthographic, and the inputs v_position and v_normal. The lights' number and kinds are written
// into the source, so the loop is unrolled and nothing is tested per fragment that the scene fixes.
std::string lighting_function_glsl(const std::string& name, const std::string& prefix, bool specular,
                                   const std::vector<scene::Light>& lights, bool orthographic);

// GLSL functions of the fragment sources and the table lookup, each written once for the single-operation programs
// and the generated ones. The first three read the mesh vertex shader's outputs v_position, v_normal, v_texcoord:
//   vec4 texture_read(sampler2D image, mat4 coordinate_matrix, vec4 modulate)   texture(name, matrix) · modulate
//   vec4 projective_read(sampler2D image, mat4 projection_matrix)               project(name, matrix)
//   vec4 environment_read(sampler2D image, mat4 world_to_view, bool orthographic)  GL's sphere map
extern const char* const fragment_source_functions_glsl;
//   float table_entry(sampler2D table, float table_size, float c, int channel)  GL colour-table indexing
extern const char* const table_entry_function_glsl;

// What a generated fragment program reads, in the order of its sampler uniforms.
struct GeneratedFragmentProgram {
  std::string source;                    // the fragment shader (the mesh vertex shader's outputs as inputs)
  std::vector<std::string> textures;     // sampler "image_K" reads textures[K]
  std::vector<int> tables;               // sampler "table_K" reads the program's lookup table tables[K]
  std::vector<int> variables;            // sampler "variable_K" is texture variable variables[K] (a partition's)
  std::vector<pass::Lighting> lighting;  // lighting_K() sums lighting[K] (uniform prefix "lighting_K_")
  int hidden_parameters = 0;             // uniform vec4 hidden[N]: the hidden parameters' values this frame
};

// `program` as GLSL: FB starts as the framebuffer copy (sampler framebuffer_copy at gl_FragCoord), every
// statement runs in order with binary32 registers, and FB is the output. Constants, matrices, table sizes and
// the ambient sums are written into the source as exact binary32 literals; what a frame can change (hidden
// parameters) and the lights are uniforms.
GeneratedFragmentProgram fragment_program_glsl(const pass::FragmentProgram& program,
                                               const std::vector<pass::LookupTable>& tables,
                                               const std::vector<scene::Light>& scene_lights,
                                               const scene::Matrix4& world_to_view, bool orthographic);

}  // namespace mpshade::gl
