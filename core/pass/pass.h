// The pass IR: a shader compiled for the multipass machine, as a flat list of rendering passes.
//
// Each pass is one instruction of "OpenGL as a SIMD computer" (Peercy et al. 2000, §2): a GeomPass
// draws the object (or its screen bounding box under its stencil) with a source colour; a CopyPass
// copies the framebuffer onto itself through exactly one pixel operation; a CopyTexturePass saves the
// framebuffer into a texture variable; a QueryPass counts pixels to end a varying loop; a ClearPass
// clears stencil bits; a ShaderPass runs a whole fragment program (target glsl); a CombinerPass draws through a
// chain of texture-environment stages (target combiners). Every pass carries its whole OpenGL
// state and the source line that produced it, so a pass list is self-describing: the GL executor, the CPU pass
// simulator and the text dump (pass_text.h) all read the same structure and nothing else.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/vector_math.h"

namespace mpshade::pass {

using Colour = std::array<double, 4>;

// ---- Fixed-function state ---------------------------------------------------------------------------

// GL_FUNC_ADD: S·s + D·d; subtract: S·s − D·d; reverse_subtract: D·d − S·s; min, max: per channel, factors ignored.
enum class BlendEquation { add, subtract, reverse_subtract, min, max };
enum class BlendFactor {
  zero,
  one,
  source_colour,
  one_minus_source_colour,
  destination_colour,
  one_minus_destination_colour,
  source_alpha,
  one_minus_source_alpha,
  destination_alpha,
  one_minus_destination_alpha,
};

struct Blend {
  bool enabled = false;  // off: the source replaces the destination
  BlendEquation equation = BlendEquation::add;
  BlendFactor source = BlendFactor::one;
  BlendFactor destination = BlendFactor::zero;
  friend bool operator==(const Blend&, const Blend&) = default;
};

struct ChannelMask {
  bool red = true, green = true, blue = true, alpha = true;
  friend bool operator==(const ChannelMask&, const ChannelMask&) = default;
};

enum class Comparison { never, less, less_equal, equal, greater_equal, greater, not_equal, always };
enum class StencilOperation { keep, zero, replace, increment, decrement, invert };

struct Stencil {
  bool enabled = false;
  Comparison comparison = Comparison::always;  // (reference & read_mask) COMPARE (stencil & read_mask)
  unsigned reference = 0;
  unsigned read_mask = 0xff;
  unsigned write_mask = 0;
  StencilOperation on_stencil_fail = StencilOperation::keep;
  StencilOperation on_depth_fail = StencilOperation::keep;
  StencilOperation on_pass = StencilOperation::keep;
  friend bool operator==(const Stencil&, const Stencil&) = default;
};

struct AlphaTest {
  bool enabled = false;
  Comparison comparison = Comparison::always;  // source alpha COMPARE reference
  double reference = 0;
  friend bool operator==(const AlphaTest&, const AlphaTest&) = default;
};

struct DepthTest {
  bool enabled = false;
  Comparison comparison = Comparison::equal;  // geometry passes after the depth pre-pass shade visible pixels only
  bool write = false;
  friend bool operator==(const DepthTest&, const DepthTest&) = default;
};

struct PassState {
  Blend blend;
  ChannelMask mask;
  Stencil stencil;
  AlphaTest alpha_test;
  DepthTest depth;
  friend bool operator==(const PassState&, const PassState&) = default;
};

// ---- Where a pass came from -------------------------------------------------------------------------

struct SourceOrigin {
  std::string file;  // empty for passes the compiler adds itself (pre-pass, clears)
  int line = 0;
  friend bool operator==(const SourceOrigin&, const SourceOrigin&) = default;
};

// ---- Geometry passes: what colour the drawn fragments carry ------------------------------------------

// A colour fixed for the whole pass. `parameter_slot` ≥ 0 names a host-side hidden parameter (seed 002):
// the host recomputes it when a shader parameter changes and the pass draws its current value.
struct ConstantColour {
  Colour value{0, 0, 0, 1};
  int parameter_slot = -1;
  friend bool operator==(const ConstantColour&, const ConstantColour&) = default;
};

// texture(name, matrix): the texture at (s, t, 0, 1) · matrix (row vector, ISL convention), divided by
// its q, times a constant `modulate` colour (GL_MODULATE with the vertex colour: the seed paper's
// example of a texture lookup times a constant in one pass).
struct TextureLookup {
  std::string texture;
  scene::Matrix4 coordinate_matrix = scene::Matrix4::identity();
  Colour modulate{1, 1, 1, 1};
  friend bool operator==(const TextureLookup&, const TextureLookup&) = default;
};

// project(name, matrix): the texture at the world position · matrix, divided by its w.
struct ProjectiveLookup {
  std::string texture;
  scene::Matrix4 projection_matrix = scene::Matrix4::identity();
  friend bool operator==(const ProjectiveLookup&, const ProjectiveLookup&) = default;
};

// environment(name): the sphere map at the reflected view direction.
struct EnvironmentLookup {
  std::string texture;
  friend bool operator==(const EnvironmentLookup&, const EnvironmentLookup&) = default;
};

// ambient(), diffuse(), specular(e): one fragment-lighting pass summing over the scene's lights of that
// kind (formulas in refrender/README.md, shared by the executor and the reference).
enum class LightingTerm { ambient, diffuse, specular };

// Which of the scene's lights a lighting pass sums, and in what colour. Light numbers count the lights of
// the term's kind in scene order (ambient lights for ambient; distant and point lights for the others), as
// ISL's `diffuse(lightnum)` does; a number with no light adds nothing. `colour` replaces each summed light's
// colour · intensity (rgb; alpha is ignored): a light shader's uniform colour folded into the pass, or
// (1, 1, 1) when the light shader's varying colour is multiplied in by a blend (core/ir/README.md).
struct LightSelection {
  std::optional<std::vector<int>> lights;  // nullopt: every light of the term's kind
  std::optional<Colour> colour;            // nullopt: each light's own colour · intensity
  friend bool operator==(const LightSelection&, const LightSelection&) = default;
};

struct Lighting {
  LightingTerm term = LightingTerm::diffuse;
  double specular_exponent = 0;
  LightSelection selection;
  friend bool operator==(const Lighting&, const Lighting&) = default;
};

// The lights `selection` picks from `scene_lights` for `term`, each with the colour the pass uses (colour
// replaced and intensity 1 when the selection overrides it). The executor and the pass simulator both sum
// exactly these.
std::vector<scene::Light> selected_lights(LightingTerm term, const LightSelection& selection,
                                          const std::vector<scene::Light>& scene_lights);

// Draws a saved texture variable back at the pixels it was saved from (window-aligned lookup).
struct RestoreVariable {
  int texture_variable = 0;
  friend bool operator==(const RestoreVariable&, const RestoreVariable&) = default;
};

using FragmentSource =
    std::variant<ConstantColour, TextureLookup, ProjectiveLookup, EnvironmentLookup, Lighting, RestoreVariable>;

enum class Coverage {
  object_geometry,            // draw the object's triangles (depth-tested against the pre-pass)
  bounding_box_under_stencil  // draw the object's screen bounding box; the stencil selects its pixels
};

struct GeomPass {
  FragmentSource source;
  Coverage coverage = Coverage::object_geometry;
  PassState state;
  SourceOrigin origin;
};

// ---- Copy passes: framebuffer → framebuffer through one pixel operation ------------------------------

// out = in · matrix + bias, with the pixel as the row vector (r, g, b, a) (ISL's transform()). With
// `bias_parameter_slot` ≥ 0 the bias is `bias` minus that hidden parameter's current value (gl12's relation
// against a shader parameter p shifts by ½ − p: the host recomputes p when the parameter changes).
struct ColourMatrix {
  scene::Matrix4 matrix = scene::Matrix4::identity();
  Colour bias{0, 0, 0, 0};
  int bias_parameter_slot = -1;
  friend bool operator==(const ColourMatrix&, const ColourMatrix&) = default;
};

// Each channel through its row of lookup table `table` (PassProgram::lookup_tables).
struct ChannelLookup {
  int table = 0;
  friend bool operator==(const ChannelLookup&, const ChannelLookup&) = default;
};

// Pixel texture (isl+): the framebuffer's red and green channels are the (s, t) of a texture read.
struct DependentRead {
  std::string texture;
  friend bool operator==(const DependentRead&, const DependentRead&) = default;
};

// out = in · scale + bias per channel (glPixelTransfer's scale/bias).
struct ScaleBias {
  Colour scale{1, 1, 1, 1};
  Colour bias{0, 0, 0, 0};
  friend bool operator==(const ScaleBias&, const ScaleBias&) = default;
};

using PixelOperation = std::variant<ColourMatrix, ChannelLookup, DependentRead, ScaleBias>;

struct CopyPass {
  PixelOperation operation;
  PassState state;
  SourceOrigin origin;
};

// ---- Saving, counting, clearing ---------------------------------------------------------------------

// Copies the framebuffer (the object's screen bounding box) into texture variable `texture_variable`.
struct CopyTexturePass {
  int texture_variable = 0;
  SourceOrigin origin;
};

// Counts the pixels of the bounding box whose stencil passes `state.stencil`; when the count is not
// zero, execution continues at pass `jump_to` (the start of a varying loop's body), else falls through.
struct QueryPass {
  PassState state;
  int jump_to = 0;
  int max_iterations = 0;  // a bound the executor enforces, so that a shader cannot hang the harness
  SourceOrigin origin;
};

// Clears the stencil bits in `stencil_bits` to zero over the bounding box.
struct ClearPass {
  unsigned stencil_bits = 0;
  SourceOrigin origin;
};

// ---- A whole shader in one pass (target glsl) ----------------------------------------------------------

// The operations of a fragment program: the IR's (core/ir/ir_nodes.def) after isl+ math became tables, with the
// leaves a geometry pass can draw as `source`. Each node's value is an RGBA colour.
enum class FragmentOperation {
  source,          // `source`: a constant, hidden parameter, texture, projective or environment read, lighting
  framebuffer,     // FB as the statement begins (at the first, the framebuffer: the previous shader's result)
  variable,        // register `index`, set by a FragmentSave
  add,             // a + b
  subtract,        // a − b
  multiply,        // a · b per channel
  minimum,         // min(a, b)
  maximum,         // max(a, b)
  blend,           // a·(1 − b) + b
  over,            // b·(1 − a.alpha) + a·a.alpha
  under,           // a·(1 − b.alpha) + b·b.alpha
  masked,          // the channels in `mask` from b, the others from a
  lookup,          // each channel through lookup table `index` (GL colour-table indexing)
  transform,       // a · matrix + bias, a as a row vector
  scale_bias,      // a · colour + bias per channel
  clamp,           // clamp(a, 0, 1)
  dependent_read,  // texture `texture` at (a.r, a.g)
};
// The operands `operation` reads: none for source, framebuffer and variable; one (a) for lookup, transform,
// scale_bias, clamp and dependent_read; two (a, b) for the others.
int operand_count(FragmentOperation operation);

struct FragmentNode {
  FragmentOperation operation = FragmentOperation::source;
  std::array<int, 2> operands{-1, -1};  // earlier nodes of the program (-1: none)
  FragmentSource source;
  Colour colour{1, 1, 1, 1};  // scale_bias's scale
  Colour bias{0, 0, 0, 0};
  scene::Matrix4 matrix = scene::Matrix4::identity();
  std::string texture;
  unsigned mask = 0xf;  // bit 0 red … bit 3 alpha
  int index = 0;
  friend bool operator==(const FragmentNode&, const FragmentNode&) = default;
};

// FB[channel] op value (value: a constant, or the alpha of hidden parameter `parameter_slot` ≥ 0, as
// ir::Relation has it), then the
// `combined` relations folded in left to right with && (all_of true) or ||, as ir::Relation.
struct FragmentComparison {
  int channel = 0;
  Comparison comparison = Comparison::greater;
  double value = 0;
  int parameter_slot = -1;
  friend bool operator==(const FragmentComparison&, const FragmentComparison&) = default;
};
struct FragmentRelation {
  FragmentComparison first;
  std::vector<std::pair<bool, FragmentComparison>> combined;  // (all_of, comparison): true &&, false ||
  friend bool operator==(const FragmentRelation&, const FragmentRelation&) = default;
};

struct FragmentAssign;
struct FragmentSave;
struct FragmentIf;
struct FragmentLoop;
using FragmentStatement = std::variant<FragmentAssign, FragmentSave, FragmentIf, FragmentLoop>;

struct FragmentAssign {  // FB = node
  int node = 0;
  SourceOrigin origin;
  friend bool operator==(const FragmentAssign&, const FragmentAssign&) = default;
};
struct FragmentSave {  // register `variable` = FB
  int variable = 0;
  SourceOrigin origin;
  friend bool operator==(const FragmentSave&, const FragmentSave&) = default;
};
struct FragmentIf {
  FragmentRelation relation;
  std::vector<FragmentStatement> then_branch;
  std::vector<FragmentStatement> else_branch;
  SourceOrigin origin;
  // Defined after FragmentLoop: comparing the branches needs every alternative of FragmentStatement complete
  // (clang instantiates the variant's comparison where the operator is defaulted).
  friend bool operator==(const FragmentIf&, const FragmentIf&);
};
struct FragmentLoop {  // the body runs while the relation holds, at most max_iterations times
  FragmentRelation relation;
  std::vector<FragmentStatement> body;
  int max_iterations = 1000;
  SourceOrigin origin;
  friend bool operator==(const FragmentLoop&, const FragmentLoop&) = default;
};
inline bool operator==(const FragmentIf& a, const FragmentIf& b) {
  return a.relation == b.relation && a.then_branch == b.then_branch && a.else_branch == b.else_branch &&
         a.origin == b.origin;
}

// Varying conditionals and loops nest at most this deep in one fragment program (a limit of ours, far below what
// GLSL compilers take, so that a generated program cannot exhaust one): target glsl compiles to it and the
// pass-list reader holds hand-written programs to it.
inline constexpr int max_fragment_nesting = 64;

// One fragment program: FB starts as the framebuffer's value, the statements run in order, and FB is written
// once, through the pass's state (isl's clamps are explicit `clamp` nodes; the format rounds the one write).
// Values between statements are binary32 registers: no store rounds or clamps them.
struct FragmentProgram {
  std::vector<FragmentNode> nodes;  // a node's operands come before it
  std::vector<FragmentStatement> body;
  int registers = 0;  // variables the program saves into
  friend bool operator==(const FragmentProgram&, const FragmentProgram&) = default;
};

// Every node of `program` with the origin of the statement that uses it (assignments give their trees' nodes
// their line), in statement order: where the render driver reports a texture or a light count over a limit.
std::vector<std::pair<const FragmentNode*, SourceOrigin>> nodes_with_origins(const FragmentProgram& program);

// Draws the object's triangles (depth EQUAL against the pre-pass, as a geometry pass) running `program`.
struct ShaderPass {
  FragmentProgram program;
  PassState state;
  SourceOrigin origin;
};

// ---- A chain of texture-environment stages (target combiners) ------------------------------------------

// ARB_texture_env_combine (OpenGL 1.3 core): each stage computes one function of up to three arguments and
// clamps it to [0, 1]; stage 0's "previous" is the primary colour. RGB and alpha run the same function with
// the same arguments (their alpha operands reading alpha), except dot3_rgb, whose alpha is argument 0's alpha.
enum class CombineFunction {
  replace,      // a0
  modulate,     // a0 · a1
  add,          // a0 + a1
  add_signed,   // a0 + a1 − ½
  interpolate,  // a0 · a2 + a1 · (1 − a2)
  subtract,     // a0 − a1
  dot3_rgb,     // 4 · Σ_rgb (a0 − ½)(a1 − ½) in r, g, b (ARB_texture_env_dot3)
  dot3_rgba,    // the same in every channel
};
enum class CombineSource { texture, constant, primary_colour, previous };
// What an argument reads of its source: the colour (alpha: its alpha), 1 − it, the alpha broadcast, 1 − alpha.
enum class CombineOperand { colour, one_minus_colour, alpha, one_minus_alpha };

struct CombineArgument {
  CombineSource source = CombineSource::previous;
  CombineOperand operand = CombineOperand::colour;
  friend bool operator==(const CombineArgument&, const CombineArgument&) = default;
};

// The texture a stage's unit reads: a lookup through its coordinate matrix (`modulate` must be 1: a stage
// modulates with an argument), a projective lookup, or a saved texture variable at the fragment's own pixel.
using StageTexture = std::variant<std::monostate, TextureLookup, ProjectiveLookup, RestoreVariable>;

struct CombinerStage {
  CombineFunction function = CombineFunction::replace;
  std::array<CombineArgument, 3> arguments{};
  int rgb_scale = 1, alpha_scale = 1;  // GL_RGB_SCALE / GL_ALPHA_SCALE: 1, 2 or 4, applied before the clamp
  ConstantColour constant;             // GL_TEXTURE_ENV_COLOR (GL clamps it to [0, 1])
  StageTexture texture;                // monostate: the stage reads no texture (the unit gets a white texel)
  friend bool operator==(const CombinerStage&, const CombinerStage&) = default;
};

// Draws like a geometry pass, the fragment colour being the last stage's result (the primary colour, clamped
// to [0, 1] as GL clamps vertex colours, when there is no stage).
struct CombinerPass {
  ConstantColour primary_colour;
  std::vector<CombinerStage> stages;
  Coverage coverage = Coverage::object_geometry;
  PassState state;
  SourceOrigin origin;
};

using Pass = std::variant<GeomPass, CopyPass, CopyTexturePass, QueryPass, ClearPass, ShaderPass, CombinerPass>;

// ---- A compiled shader ------------------------------------------------------------------------------

// A per-channel lookup table: entries[c][i] is channel c's value at index i. Indexing follows the GL
// colour-table convention: index = clamp(value, 0, 1) · (size − 1), linearly interpolated.
struct LookupTable {
  std::string function;  // what the table computes, for dumps ("sqrt", "user table greentable", …)
  int size = 0;
  std::array<std::vector<double>, 4> entries;
};

struct PassProgram {
  std::vector<Pass> passes;
  std::vector<LookupTable> lookup_tables;
  int texture_variable_count = 0;  // texture variables the allocator handed out (reused by live range)
  unsigned stencil_bits_used = 0;  // mask of the stencil bits any pass reads or writes
  // isl: every fragment colour is clamped to [0, 1] as it leaves its program (glClampColor
  // GL_CLAMP_FRAGMENT_COLOR), before the alpha test and blending; the compiler adds clamp passes after
  // blends that can leave the range. isl+ leaves values unclamped wherever the format allows.
  bool clamp_fragment_colours = false;
  // Target glsl: lookup tables are binary32 textures whatever the framebuffer's format, as the registers that
  // index them are (gl12's tables have the framebuffer's format: every value they index was stored in it).
  bool tables_in_binary32 = false;
};

// One object's compiled shader with the values its hidden parameters have this frame: what the
// executor and the simulator run.
struct ObjectProgram {
  int object_index = 0;                   // into scene.objects
  const PassProgram* program = nullptr;   // the object's passes
  std::vector<Colour> hidden_parameters;  // values of ConstantColour::parameter_slot
};

}  // namespace mpshade::pass
