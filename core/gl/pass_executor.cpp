// The GL executor: applies each pass's state and draws it with the one internal program its kind needs.
#include "core/gl/pass_executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/gl/fragment_program_glsl.h"
#include "core/gl/gl_api.h"
#include "core/gl/gl_entry_points.h"
#include "core/gl/gl_error.h"
#include "core/gl/internal_program.h"
#include "core/gl/mesh_buffer.h"
#include "core/gl/state_mutation.h"
#include "core/gl/texture_object.h"
#include "core/pass/pass_text.h"
#include "core/scene/screen_bounds.h"
#include "core/support/internal_error.h"
#include "core/support/user_error.h"

namespace mpshade::gl {

namespace {

constexpr int max_lights = max_lights_per_pass;

// ---- Internal programs: one per fragment source and one per pixel operation ------------------------

// Every program that draws the mesh uses this vertex shader, with an invariant position, so that the
// shading passes' depth EQUAL test matches the pre-pass exactly.
const char* mesh_vertex_source = R"(#version 450 compatibility
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 3) in vec2 in_texcoord;
uniform mat4 world_to_clip;
invariant gl_Position;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_texcoord;
void main() {
  v_position = in_position;
  v_normal = in_normal;
  v_texcoord = in_texcoord;
  gl_Position = world_to_clip * vec4(in_position, 1.0);
}
)";

// Bounding-box passes draw a screen rectangle given in normalised device coordinates.
const char* rectangle_vertex_source = R"(#version 450 compatibility
uniform vec4 rectangle;
void main() {
  vec2 corner = vec2((gl_VertexID & 1) != 0 ? rectangle.z : rectangle.x, (gl_VertexID & 2) != 0 ? rectangle.w : rectangle.y);
  gl_Position = vec4(corner, 0.0, 1.0);
}
)";

// Combiner passes (target combiners) run the fixed-function fragment stage: these vertex shaders feed it the
// primary colour and one texture coordinate a unit, by the unit's kind (a stage_coordinates value): through a
// texture lookup's coordinate matrix, a projective lookup's matrix on the world position, or the window position
// (a saved variable read at the fragment's own pixel: (clip.xy + clip.w)/2 divided by q = clip.w is the window
// position over the framebuffer's size). The fixed-function lookup divides s and t by q, as texture_read does.
std::string combiner_vertex_source(bool rectangle) {
  std::string source = "#version 450 compatibility\n";
  source += rectangle ? "uniform vec4 rectangle;\n"
                      : "layout(location = 0) in vec3 in_position;\nlayout(location = 3) in vec2 in_texcoord;\n"
                        "uniform mat4 world_to_clip;\ninvariant gl_Position;\n";
  source += "uniform vec4 primary;\nuniform int unit_kind[8];\nuniform mat4 unit_matrix[8];\nvoid main() {\n";
  source += rectangle ? "  vec2 corner = vec2((gl_VertexID & 1) != 0 ? rectangle.z : rectangle.x, (gl_VertexID & 2) != "
                        "0 ? rectangle.w : rectangle.y);\n  gl_Position = vec4(corner, 0.0, 1.0);\n"
                      : "  gl_Position = world_to_clip * vec4(in_position, 1.0);\n";
  source += "  gl_FrontColor = primary;\n  vec4 c;\n";
  // gl_TexCoord is indexed by constants only (GLSL: an unsized built-in array).
  for (int unit = 0; unit < 8; ++unit) {
    const std::string k = std::to_string(unit);
    source += "  c = vec4(0.0, 0.0, 0.0, 1.0);\n";
    if (!rectangle)
      source += "  if (unit_kind[" + k + "] == 1) c = unit_matrix[" + k + "] * vec4(in_texcoord, 0.0, 1.0);\n" +
                "  if (unit_kind[" + k + "] == 2) c = unit_matrix[" + k + "] * vec4(in_position, 1.0);\n";
    source += "  if (unit_kind[" + k +
              "] == 3) c = vec4((gl_Position.xy + gl_Position.w) * 0.5, 0.0, gl_Position.w);\n" + "  gl_TexCoord[" + k +
              "] = c;\n";
  }
  return source + "}\n";
}
enum stage_coordinates {
  no_coordinates = 0,
  lookup_coordinates = 1,
  projective_coordinates = 2,
  window_coordinates = 3
};

const char* fragment_header =
    "#version 450 compatibility\nin vec3 v_position;\nin vec3 v_normal;\nin vec2 v_texcoord;\n"
    "out vec4 colour;\n";

std::string constant_fragment() {
  return std::string(fragment_header) + "uniform vec4 value;\nvoid main() { colour = value; }\n";
}

std::string texture_fragment() {
  return std::string(fragment_header) +
         "uniform sampler2D image;\nuniform mat4 coordinate_matrix;\nuniform vec4 modulate;\n" +
         fragment_source_functions_glsl +
         "void main() { colour = texture_read(image, coordinate_matrix, modulate); }\n";
}

std::string project_fragment() {
  return std::string(fragment_header) + "uniform sampler2D image;\nuniform mat4 projection_matrix;\n" +
         fragment_source_functions_glsl + "void main() { colour = projective_read(image, projection_matrix); }\n";
}

std::string environment_fragment() {
  return std::string(fragment_header) +
         "uniform sampler2D image;\nuniform mat4 world_to_view;\nuniform bool orthographic;\n" +
         fragment_source_functions_glsl +
         "void main() { colour = environment_read(image, world_to_view, orthographic); }\n";
}

std::string lighting_fragment(bool specular, const std::vector<scene::Light>& lights, bool orthographic) {
  return std::string(fragment_header) + lighting_function_glsl("lighting", "", specular, lights, orthographic) +
         "void main() { colour = vec4(lighting(), 1.0); }\n";
}

std::string restore_fragment() {
  return std::string(fragment_header) +
         "uniform sampler2D variable;\nvoid main() { colour = texelFetch(variable, ivec2(gl_FragCoord.xy), 0); }\n";
}

// Pixel operations read the framebuffer through a scratch copy: a framebuffer cannot be sampled while
// it is being drawn into (a feedback loop), so the copy is the modern stand-in for glCopyPixels.
const char* pixel_header =
    "#version 450 compatibility\nuniform sampler2D framebuffer_copy;\nout vec4 colour;\n"
    "vec4 pixel() { return texelFetch(framebuffer_copy, ivec2(gl_FragCoord.xy), 0); }\n";

std::string colour_matrix_fragment() {
  return std::string(pixel_header) +
         "uniform mat4 matrix;\nuniform vec4 bias;\nvoid main() { colour = matrix * pixel() + bias; }\n";
}

std::string lookup_fragment() {
  return std::string(pixel_header) + "uniform sampler2D table;\nuniform float table_size;\n" +
         table_entry_function_glsl +
         "void main() {\n  vec4 c = pixel();\n  colour = vec4(table_entry(table, table_size, c.r, 0), "
         "table_entry(table, table_size, c.g, 1), table_entry(table, table_size, c.b, 2), "
         "table_entry(table, table_size, c.a, 3));\n}\n";
}

std::string dependent_read_fragment() {
  return std::string(pixel_header) + "uniform sampler2D image;\nvoid main() { colour = texture(image, pixel().rg); }\n";
}

std::string scale_bias_fragment() {
  return std::string(pixel_header) +
         "uniform vec4 scale;\nuniform vec4 bias;\nvoid main() { colour = pixel() * scale + bias; }\n";
}

// ---- GL state ---------------------------------------------------------------------------------------

GLenum gl_comparison(pass::Comparison comparison) {
  switch (comparison) {
    case pass::Comparison::never: return GL_NEVER;
    case pass::Comparison::less: return GL_LESS;
    case pass::Comparison::less_equal: return GL_LEQUAL;
    case pass::Comparison::equal: return GL_EQUAL;
    case pass::Comparison::greater_equal: return GL_GEQUAL;
    case pass::Comparison::greater: return GL_GREATER;
    case pass::Comparison::not_equal: return GL_NOTEQUAL;
    case pass::Comparison::always: return GL_ALWAYS;
  }
  MPSHADE_UNREACHABLE("Comparison");
}

GLenum gl_stencil_operation(pass::StencilOperation operation) {
  switch (operation) {
    case pass::StencilOperation::keep: return GL_KEEP;
    case pass::StencilOperation::zero: return GL_ZERO;
    case pass::StencilOperation::replace: return GL_REPLACE;
    case pass::StencilOperation::increment: return GL_INCR;
    case pass::StencilOperation::decrement: return GL_DECR;
    case pass::StencilOperation::invert: return GL_INVERT;
  }
  MPSHADE_UNREACHABLE("StencilOperation");
}

GLenum gl_blend_equation(pass::BlendEquation equation) {
  switch (equation) {
    case pass::BlendEquation::add: return GL_FUNC_ADD;
    case pass::BlendEquation::subtract: return GL_FUNC_SUBTRACT;
    case pass::BlendEquation::reverse_subtract: return GL_FUNC_REVERSE_SUBTRACT;
    case pass::BlendEquation::min: return GL_MIN;
    case pass::BlendEquation::max: return GL_MAX;
  }
  MPSHADE_UNREACHABLE("BlendEquation");
}

GLenum gl_blend_factor(pass::BlendFactor factor) {
  switch (factor) {
    case pass::BlendFactor::zero: return GL_ZERO;
    case pass::BlendFactor::one: return GL_ONE;
    case pass::BlendFactor::source_colour: return GL_SRC_COLOR;
    case pass::BlendFactor::one_minus_source_colour: return GL_ONE_MINUS_SRC_COLOR;
    case pass::BlendFactor::destination_colour: return GL_DST_COLOR;
    case pass::BlendFactor::one_minus_destination_colour: return GL_ONE_MINUS_DST_COLOR;
    case pass::BlendFactor::source_alpha: return GL_SRC_ALPHA;
    case pass::BlendFactor::one_minus_source_alpha: return GL_ONE_MINUS_SRC_ALPHA;
    case pass::BlendFactor::destination_alpha: return GL_DST_ALPHA;
    case pass::BlendFactor::one_minus_destination_alpha: return GL_ONE_MINUS_DST_ALPHA;
  }
  MPSHADE_UNREACHABLE("BlendFactor");
}

void apply_state(const pass::PassState& requested) {
  pass::PassState rewritten;
  const pass::PassState& state = state_sent_to_gl(requested, rewritten);  // state_mutation.h
  if (state.blend.enabled) {
    glEnable(GL_BLEND);
    glBlendEquation(gl_blend_equation(state.blend.equation));
    glBlendFunc(gl_blend_factor(state.blend.source), gl_blend_factor(state.blend.destination));
  } else {
    glDisable(GL_BLEND);
  }
  glColorMask(state.mask.red, state.mask.green, state.mask.blue, state.mask.alpha);
  if (state.stencil.enabled) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(gl_comparison(state.stencil.comparison), static_cast<GLint>(state.stencil.reference),
                  state.stencil.read_mask);
    glStencilMask(state.stencil.write_mask);
    glStencilOp(gl_stencil_operation(state.stencil.on_stencil_fail), gl_stencil_operation(state.stencil.on_depth_fail),
                gl_stencil_operation(state.stencil.on_pass));
  } else {
    glDisable(GL_STENCIL_TEST);
    glStencilMask(0);
  }
  if (state.alpha_test.enabled) {
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(gl_comparison(state.alpha_test.comparison), static_cast<GLfloat>(state.alpha_test.reference));
  } else {
    glDisable(GL_ALPHA_TEST);
  }
  if (state.depth.enabled) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(gl_comparison(state.depth.comparison));
    glDepthMask(state.depth.write);
  } else {
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
  }
}

// The texture environment of the active unit: GL_COMBINE with the stage's function, arguments, scales and colour
// (ARB_texture_env_combine, ARB_texture_env_dot3; OpenGL 4.5 compatibility profile, 16.1). Alpha runs the same
// function with alpha operands, except dot3_rgb, whose alpha replaces with argument 0's.
void set_texture_environment(const pass::CombinerStage& stage, const pass::Colour& constant) {
  auto function = [](pass::CombineFunction f) -> GLint {
    switch (f) {
      case pass::CombineFunction::replace: return GL_REPLACE;
      case pass::CombineFunction::modulate: return GL_MODULATE;
      case pass::CombineFunction::add: return GL_ADD;
      case pass::CombineFunction::add_signed: return GL_ADD_SIGNED;
      case pass::CombineFunction::interpolate: return GL_INTERPOLATE;
      case pass::CombineFunction::subtract: return GL_SUBTRACT;
      case pass::CombineFunction::dot3_rgb: return GL_DOT3_RGB;
      case pass::CombineFunction::dot3_rgba: return GL_DOT3_RGBA;
    }
    MPSHADE_UNREACHABLE("CombineFunction");
  };
  auto source = [](pass::CombineSource from) -> GLint {
    switch (from) {
      case pass::CombineSource::texture: return GL_TEXTURE;
      case pass::CombineSource::constant: return GL_CONSTANT;
      case pass::CombineSource::primary_colour: return GL_PRIMARY_COLOR;
      case pass::CombineSource::previous: return GL_PREVIOUS;
    }
    MPSHADE_UNREACHABLE("CombineSource");
  };
  auto rgb_operand = [](pass::CombineOperand operand) -> GLint {
    switch (operand) {
      case pass::CombineOperand::colour: return GL_SRC_COLOR;
      case pass::CombineOperand::one_minus_colour: return GL_ONE_MINUS_SRC_COLOR;
      case pass::CombineOperand::alpha: return GL_SRC_ALPHA;
      case pass::CombineOperand::one_minus_alpha: return GL_ONE_MINUS_SRC_ALPHA;
    }
    MPSHADE_UNREACHABLE("CombineOperand");
  };
  auto alpha_operand = [](pass::CombineOperand operand) -> GLint {
    const bool inverted =
        operand == pass::CombineOperand::one_minus_colour || operand == pass::CombineOperand::one_minus_alpha;
    return inverted ? GL_ONE_MINUS_SRC_ALPHA : GL_SRC_ALPHA;
  };
  static constexpr GLenum source_names[3][2] = {
      {GL_SOURCE0_RGB, GL_SOURCE0_ALPHA}, {GL_SOURCE1_RGB, GL_SOURCE1_ALPHA}, {GL_SOURCE2_RGB, GL_SOURCE2_ALPHA}};
  static constexpr GLenum operand_names[3][2] = {
      {GL_OPERAND0_RGB, GL_OPERAND0_ALPHA}, {GL_OPERAND1_RGB, GL_OPERAND1_ALPHA}, {GL_OPERAND2_RGB, GL_OPERAND2_ALPHA}};
  glEnable(GL_TEXTURE_2D);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
  glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, function(stage.function));
  const bool alpha_replaces = stage.function == pass::CombineFunction::dot3_rgb;
  glTexEnvi(
      GL_TEXTURE_ENV, GL_COMBINE_ALPHA,
      alpha_replaces || stage.function == pass::CombineFunction::dot3_rgba ? GL_REPLACE : function(stage.function));
  for (std::size_t k = 0; k < 3; ++k) {
    const pass::CombineArgument& argument = stage.arguments[k];
    glTexEnvi(GL_TEXTURE_ENV, source_names[k][0], source(argument.source));
    glTexEnvi(GL_TEXTURE_ENV, source_names[k][1], source(argument.source));
    glTexEnvi(GL_TEXTURE_ENV, operand_names[k][0], rgb_operand(argument.operand));
    glTexEnvi(GL_TEXTURE_ENV, operand_names[k][1], alpha_operand(argument.operand));
  }
  glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, static_cast<float>(stage.rgb_scale));
  glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, static_cast<float>(stage.alpha_scale));
  const float colour[4] = {static_cast<float>(constant[0]), static_cast<float>(constant[1]),
                           static_cast<float>(constant[2]), static_cast<float>(constant[3])};
  glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, colour);
}

void upload_matrix(const InternalProgram& program, const char* name, const scene::Matrix4& m) {
  // Row-major, row-vector matrices read column-major are GL's column-vector matrices (vector_math.h).
  float values[16];
  for (int i = 0; i < 16; ++i) values[i] = static_cast<float>(m[i / 4][i % 4]);
  program.set_matrix(name, values);
}

void upload_colour(const InternalProgram& program, const char* name, const pass::Colour& c) {
  const float values[4] = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                           static_cast<float>(c[3])};
  program.set_vectors(name, 4, 1, values);
}

const char* pass_kind(const pass::Pass& pass) {
  switch (pass.index()) {
    case 0: return "geom";
    case 1: return "copy";
    case 2: return "copytex";
    case 3: return "query";
    case 4: return "clear";
    case 5: return "shader";
    default: return "stages";
  }
}

unsigned new_texture(Precision precision, int width, int height, GLint filter) {
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(precision_gl_internal_format(precision)), width, height, 0, GL_RGBA,
               GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

// Refuses a program whose texture variables and tables would exceed the budget, naming the first save
// into a variable beyond it.
void check_texture_budget(const pass::PassProgram& program, const ExecutionOptions& options, int width, int height) {
  const long long texel = bytes_per_texel(options.precision);
  long long fixed = texel * width * height;  // the copy scratch
  for (const pass::LookupTable& table : program.lookup_tables) fixed += texel * table.size;
  const long long per_variable = texel * width * height;
  long long total = fixed + per_variable * program.texture_variable_count;
  if (total <= options.max_texture_bytes) return;
  auto megabytes = [](long long bytes) { return std::to_string((bytes + (1 << 20) - 1) >> 20); };
  long long affordable = (options.max_texture_bytes - fixed) / per_variable;
  pass::SourceOrigin where;
  for (const pass::Pass& p : program.passes)
    if (const auto* save = std::get_if<pass::CopyTexturePass>(&p); save && save->texture_variable >= affordable) {
      where = save->origin;
      break;
    }
  std::string location = where.file.empty() ? "" : where.file + ":" + std::to_string(where.line) + ": ";
  throw UserError(location + "the shader needs " + std::to_string(program.texture_variable_count) +
                  " texture variables of " + std::to_string(width) + "x" + std::to_string(height) + " at " +
                  std::string(precision_name(options.precision)) + " (" + megabytes(total) +
                  " MB with tables and the copy buffer), over the limit of " + megabytes(options.max_texture_bytes) +
                  " MB (--max-texture-mb); raise the limit, lower "
                  "the image size or the precision, or save fewer varying variables at once");
}

// Owns GL textures, so that an error thrown mid-frame (an unknown texture, a loop past its bound) releases them
// instead of leaving them to the context's destruction.
class TextureList {
 public:
  TextureList() = default;
  ~TextureList() { clear(); }
  TextureList(const TextureList&) = delete;
  TextureList& operator=(const TextureList&) = delete;
  GLuint keep(GLuint texture) {
    textures_.push_back(texture);
    return texture;
  }
  void clear() {
    glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
    textures_.clear();
  }
  std::size_t size() const { return textures_.size(); }
  GLuint operator[](std::size_t index) const { return textures_[index]; }

 private:
  std::vector<GLuint> textures_;
};

// Query objects reused frame after frame: a frame takes a fresh one for each pass it counts, so that no query is
// reused before its result has been read (llvmpipe would have to finish the frame first).
class QueryPool {
 public:
  QueryPool() = default;
  ~QueryPool() {
    if (!queries_.empty()) glDeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
  }
  QueryPool(const QueryPool&) = delete;
  QueryPool& operator=(const QueryPool&) = delete;
  void restart() { used_ = 0; }
  GLuint next() {
    if (used_ == queries_.size()) {
      const std::size_t grown = std::max<std::size_t>(64, queries_.size() * 2);
      queries_.resize(grown);
      glGenQueries(static_cast<GLsizei>(grown - used_), queries_.data() + used_);
    }
    return queries_[used_++];
  }

 private:
  std::vector<GLuint> queries_;
  std::size_t used_ = 0;
};

}  // namespace

struct PassExecutor::State {
  const scene::Scene& scene;
  scene::TextureResolver resolve_texture;
  scene::Matrix4 world_to_view;
  scene::Matrix4 world_to_clip;
  std::vector<std::unique_ptr<MeshBuffer>> meshes;
  std::vector<scene::ScreenRectangle> rectangles;
  std::map<std::string, std::unique_ptr<TextureObject>> textures;

  LazyProgram constant{"constant", mesh_vertex_source, constant_fragment()};
  LazyProgram constant_rectangle{"constant (bounding box)", rectangle_vertex_source, constant_fragment()};
  LazyProgram texture{"texture", mesh_vertex_source, texture_fragment()};
  LazyProgram project{"project", mesh_vertex_source, project_fragment()};
  LazyProgram environment{"environment", mesh_vertex_source, environment_fragment()};
  LazyProgram restore{"restore", mesh_vertex_source, restore_fragment()};
  LazyProgram restore_rectangle{"restore (bounding box)", rectangle_vertex_source, restore_fragment()};
  LazyProgram colour_matrix{"colour matrix", rectangle_vertex_source, colour_matrix_fragment()};
  LazyProgram lookup{"lookup table", rectangle_vertex_source, lookup_fragment()};
  LazyProgram dependent_read{"dependent read", rectangle_vertex_source, dependent_read_fragment()};
  LazyProgram scale_bias{"scale and bias", rectangle_vertex_source, scale_bias_fragment()};
  LazyProgram combiner{"texture-environment stages", combiner_vertex_source(false), ""};
  LazyProgram combiner_rectangle{"texture-environment stages (bounding box)", combiner_vertex_source(true), ""};
  GLuint empty_vertex_array = 0;
  GLuint white_texel = 0;  // what a stage that reads no texture has on its unit: a disabled unit skips its stage

  // Kept across frames (a frame allocates nothing the previous one had): the framebuffer, the copy scratch and the
  // texture variables at the last frame's precision, and the query objects.
  std::unique_ptr<RenderTarget> target;
  TextureList frame_textures;              // [0] the copy scratch, then the texture variables
  QueryPool count_queries, timer_queries;  // a query object keeps the target it was first used with
  GLuint frame_timer = 0;

  // What the GL holds now, so that a pass sets only what differs from the pass before it.
  std::optional<pass::PassState> applied_state;
  const InternalProgram* current_program = nullptr;

  State(const scene::Scene& scene_in, scene::TextureResolver resolver)
      : scene(scene_in), resolve_texture(std::move(resolver)) {
    double aspect = static_cast<double>(scene.width) / scene.height;
    world_to_view = scene::view_matrix(scene.camera);
    world_to_clip = world_to_view * scene::projection_matrix(scene.camera, aspect);
    for (const scene::SceneObject& object : scene.objects) {
      scene::Mesh mesh =
          scene::transform_mesh(scene::tessellate(object.geometry, object.tessellation), object.object_to_world);
      rectangles.push_back(scene::screen_bounds(mesh, world_to_clip, scene.width, scene.height));
      meshes.push_back(std::make_unique<MeshBuffer>(mesh));
    }
    glGenVertexArrays(1, &empty_vertex_array);
    glGenQueries(1, &frame_timer);
    const float white[4] = {1, 1, 1, 1};
    glGenTextures(1, &white_texel);
    glBindTexture(GL_TEXTURE_2D, white_texel);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 1, 1, 0, GL_RGBA, GL_FLOAT, white);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  ~State() {
    glDeleteTextures(1, &white_texel);
    glDeleteVertexArrays(1, &empty_vertex_array);
    glDeleteQueries(1, &frame_timer);
  }

  // The framebuffer and `variables` texture variables at `precision`, made on first need.
  void prepare_frame_storage(Precision precision, int variables) {
    if (!target || target->precision() != precision) {
      target = std::make_unique<RenderTarget>(precision, scene.width, scene.height);
      frame_textures.clear();
    }
    while (frame_textures.size() < static_cast<std::size_t>(variables) + 1)
      frame_textures.keep(new_texture(precision, scene.width, scene.height, GL_NEAREST));
  }
  GLuint scratch() const { return frame_textures[0]; }
  GLuint variable(int index) const { return frame_textures[static_cast<std::size_t>(index) + 1]; }

  // The GLSL of each fragment program (target glsl) and its compiled program, kept across frames: the timed
  // frames run what the first one compiled. Bounded, since a conformance worker runs thousands of programs.
  struct Generated {
    pass::FragmentProgram source_program;  // what `text` was written from (a pass may be a new one at an old address)
    GeneratedFragmentProgram text;
    std::unique_ptr<InternalProgram> program;
  };
  std::map<const pass::ShaderPass*, Generated> generated_programs;
  const Generated& generated_for(const pass::ShaderPass& shader, const std::vector<pass::LookupTable>& tables) {
    auto found = generated_programs.find(&shader);
    if (found != generated_programs.end() && found->second.source_program == shader.program) return found->second;
    if (generated_programs.size() >= 64) generated_programs.clear();
    Generated generated{shader.program,
                        fragment_program_glsl(shader.program, tables, scene.lights, world_to_view,
                                              scene.camera.projection == scene::Projection::orthographic),
                        nullptr};
    generated.program =
        std::make_unique<InternalProgram>("fragment program", mesh_vertex_source, generated.text.source);
    return generated_programs.insert_or_assign(&shader, std::move(generated)).first->second;
  }

  void apply(const pass::PassState& state) {
    if (applied_state && *applied_state == state) return;
    apply_state(state);
    applied_state = state;
  }
  void use(const InternalProgram& program) {
    if (current_program == &program) return;
    program.use();
    current_program = &program;
  }

  const TextureObject& texture_named(const std::string& name, int pass_index) {
    auto found = textures.find(name);
    if (found != textures.end()) return *found->second;
    std::optional<scene::TextureImage> image = resolve_texture(name);
    if (!image)
      throw UserError("pass " + std::to_string(pass_index) + ": unknown texture \"" + name +
                      "\" (neither a built-in texture nor a file in the texture directory)");
    return *textures.emplace(name, std::make_unique<TextureObject>(*image)).first->second;
  }

  void draw_rectangle(const InternalProgram& program, const scene::ScreenRectangle& r) const {
    double w = scene.width, h = scene.height;
    const float corners[4] = {static_cast<float>(2 * r.x0 / w - 1), static_cast<float>(2 * r.y0 / h - 1),
                              static_cast<float>(2 * r.x1 / w - 1), static_cast<float>(2 * r.y1 / h - 1)};
    program.set_vectors("rectangle", 4, 1, corners);
    glBindVertexArray(empty_vertex_array);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
  }

  void use_mesh_program(const InternalProgram& program) {
    use(program);
    upload_matrix(program, "world_to_clip", world_to_clip);
  }

  // The lighting program specialised to the lights `term` sums, current, with their uniforms set.
  void use_lighting(const pass::Lighting& term) {
    const std::vector<scene::Light> lights = pass::selected_lights(term.term, term.selection, scene.lights);
    MPSHADE_ASSERT(lights.size() <= static_cast<std::size_t>(max_lights),
                   "more than 8 direct lights reached the executor");
    const bool specular = term.term == pass::LightingTerm::specular;
    const bool orthographic = scene.camera.projection == scene::Projection::orthographic;
    const InternalProgram& program =
        shared_program(specular ? "lighting (specular)" : "lighting (diffuse)", mesh_vertex_source,
                       lighting_fragment(specular, lights, orthographic));
    use_mesh_program(program);
    upload_lights(program, term, lights);
  }

  // The uniforms of lighting_function_glsl(…, prefix, …) for `term` summing `lights`.
  void upload_lights(const InternalProgram& program, const pass::Lighting& term,
                     const std::vector<scene::Light>& lights, const std::string& prefix = "") const {
    float colours[max_lights * 3] = {};
    float vectors[max_lights * 4] = {};
    int count = 0;
    for (const scene::Light& light : lights) {
      MPSHADE_ASSERT(count < max_lights, "more than 8 direct lights reached the executor");
      colours[count * 3 + 0] = static_cast<float>(light.colour.x * light.intensity);
      colours[count * 3 + 1] = static_cast<float>(light.colour.y * light.intensity);
      colours[count * 3 + 2] = static_cast<float>(light.colour.z * light.intensity);
      const auto& row = light.shadermatrix[light.kind == scene::LightKind::distant ? 2 : 3];
      vectors[count * 4 + 0] = static_cast<float>(row[0]);
      vectors[count * 4 + 1] = static_cast<float>(row[1]);
      vectors[count * 4 + 2] = static_cast<float>(row[2]);
      vectors[count * 4 + 3] = light.kind == scene::LightKind::distant ? 0.0f : 1.0f;
      ++count;
    }
    if (count > 0) {
      program.set_vectors((prefix + "light_colour").c_str(), 3, count, colours);
      program.set_vectors((prefix + "light_vector").c_str(), 4, count, vectors);
    }
    if (term.term != pass::LightingTerm::specular) return;
    const scene::Camera& camera = scene.camera;
    const float eye[3] = {static_cast<float>(camera.eye.x), static_cast<float>(camera.eye.y),
                          static_cast<float>(camera.eye.z)};
    program.set_vectors((prefix + "eye").c_str(), 3, 1, eye);
    scene::Vec3 to_viewer = scene::normalize(camera.eye - camera.target);
    const float viewer[3] = {static_cast<float>(to_viewer.x), static_cast<float>(to_viewer.y),
                             static_cast<float>(to_viewer.z)};
    program.set_vectors((prefix + "to_viewer_orthographic").c_str(), 3, 1, viewer);
    program.set_float((prefix + "exponent").c_str(), static_cast<float>(term.specular_exponent));
  }

  // A constant colour's value this frame: its hidden parameter's when it names one.
  static pass::Colour constant_value(const pass::ConstantColour& constant,
                                     const std::vector<pass::Colour>& hidden_parameters) {
    if (constant.parameter_slot < 0) return constant.value;
    MPSHADE_ASSERT(static_cast<size_t>(constant.parameter_slot) < hidden_parameters.size(),
                   "hidden parameter slot without a value");
    return hidden_parameters[static_cast<size_t>(constant.parameter_slot)];
  }

  pass::Colour ambient_sum(const pass::Lighting& term) const {
    pass::Colour sum{0, 0, 0, 1};
    for (const scene::Light& light : pass::selected_lights(term.term, term.selection, scene.lights)) {
      sum[0] += light.colour.x * light.intensity;
      sum[1] += light.colour.y * light.intensity;
      sum[2] += light.colour.z * light.intensity;
    }
    return sum;
  }
};

const char* mesh_pass_vertex_source() { return mesh_vertex_source; }
const char* rectangle_pass_vertex_source() { return rectangle_vertex_source; }

PassExecutor::PassExecutor(const scene::Scene& scene, scene::TextureResolver resolve_texture)
    : state_(std::make_unique<State>(scene, std::move(resolve_texture))) {
  check_gl_errors("PassExecutor: creating internal programs and meshes");
}

PassExecutor::~PassExecutor() = default;

FrameResult PassExecutor::run(const std::vector<pass::ObjectProgram>& objects, const ExecutionOptions& options) {
  State& s = *state_;
  const auto frame_start = std::chrono::steady_clock::now();
  const int width = s.scene.width, height = s.scene.height;
  FrameResult result;

  // Texture variables and lookup tables live at the framebuffer's precision (DESIGN.md). Every texture a program
  // names is resolved before any pass runs: an unknown one is reported before the frame has changed any GL state.
  int variables_needed = 0;
  for (const pass::ObjectProgram& object : objects) {
    MPSHADE_ASSERT(object.program != nullptr, "object without a pass program");
    variables_needed = std::max(variables_needed, object.program->texture_variable_count);
    for (size_t index = 0; index < object.program->passes.size(); ++index) {
      const pass::Pass& current = object.program->passes[index];
      std::string name;
      if (const auto* geom = std::get_if<pass::GeomPass>(&current)) {
        if (const auto* t = std::get_if<pass::TextureLookup>(&geom->source)) name = t->texture;
        if (const auto* p = std::get_if<pass::ProjectiveLookup>(&geom->source)) name = p->texture;
        if (const auto* e = std::get_if<pass::EnvironmentLookup>(&geom->source)) name = e->texture;
      } else if (const auto* copy = std::get_if<pass::CopyPass>(&current)) {
        if (const auto* d = std::get_if<pass::DependentRead>(&copy->operation)) name = d->texture;
      } else if (const auto* combiner = std::get_if<pass::CombinerPass>(&current)) {
        for (const pass::CombinerStage& stage : combiner->stages) {
          if (const auto* t = std::get_if<pass::TextureLookup>(&stage.texture)) s.texture_named(t->texture, int(index));
          if (const auto* p = std::get_if<pass::ProjectiveLookup>(&stage.texture))
            s.texture_named(p->texture, int(index));
        }
      }
      if (!name.empty()) s.texture_named(name, static_cast<int>(index));
    }
  }
  if (options.max_texture_bytes > 0) {
    for (const pass::ObjectProgram& object : objects) check_texture_budget(*object.program, options, width, height);
  }

  s.prepare_frame_storage(options.precision, variables_needed);
  const RenderTarget& target = *s.target;
  target.bind();
  const GLuint scratch = s.scratch();
  const long long texel_bytes = bytes_per_texel(options.precision);
  result.statistics.texture_bytes = texel_bytes * width * height * (1 + static_cast<long long>(variables_needed));
  TextureList tables_of_frame;

  glDisable(GL_SCISSOR_TEST);
  glClearColor(static_cast<float>(options.background[0]), static_cast<float>(options.background[1]),
               static_cast<float>(options.background[2]), static_cast<float>(options.background[3]));
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  // Whatever ran before this frame (another executor, the G-buffer) may have changed state and program.
  s.applied_state.reset();
  s.current_program = nullptr;

  const bool count_fragments = options.statistics != StatisticsLevel::none;
  const bool time_each_pass = options.statistics == StatisticsLevel::per_pass;
  s.count_queries.restart();
  s.timer_queries.restart();
  // Occlusion counts are read after the frame (pass statistics index, query), never while it runs.
  std::vector<std::pair<std::size_t, GLuint>> pending_counts;
  if (options.statistics == StatisticsLevel::frame) glBeginQuery(GL_TIME_ELAPSED, s.frame_timer);

  int previous_object_index = -1;
  for (const pass::ObjectProgram& object : objects) {
    // Surface shaders applied in turn to one object are consecutive programs of the same object: only the first draws
    // the pre-pass. (A second pre-pass would fail its LESS depth test against the first one's depth everywhere, leave
    // the coverage bit clear, and mask out every pass of the later shader.)
    const bool same_object_as_before = object.object_index == previous_object_index;
    previous_object_index = object.object_index;
    MPSHADE_ASSERT(object.object_index >= 0 && static_cast<size_t>(object.object_index) < s.meshes.size(),
                   "object index out of range");
    const pass::PassProgram& program = *object.program;
    glClampColor(GL_CLAMP_FRAGMENT_COLOR,
                 fragment_clamp_sent_to_gl(program.clamp_fragment_colours) ? GL_TRUE : GL_FALSE);
    const MeshBuffer& mesh = *s.meshes[static_cast<size_t>(object.object_index)];
    const scene::ScreenRectangle& box = s.rectangles[static_cast<size_t>(object.object_index)];

    std::vector<GLuint> tables;
    for (const pass::LookupTable& table : program.lookup_tables) {
      MPSHADE_ASSERT(table.size >= 2, "lookup table '" + table.function + "' has fewer than two entries");
      std::vector<float> texels;
      for (int i = 0; i < table.size; ++i)
        for (size_t c = 0; c < 4; ++c) texels.push_back(static_cast<float>(table.entries[c][static_cast<size_t>(i)]));
      const Precision table_precision = program.tables_in_binary32 ? Precision::fp32 : options.precision;
      GLuint texture = tables_of_frame.keep(new_texture(table_precision, table.size, 1, GL_LINEAR));
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, table.size, 1, GL_RGBA, GL_FLOAT, texels.data());
      tables.push_back(texture);
      result.statistics.texture_bytes += (program.tables_in_binary32 ? 16 : texel_bytes) * table.size;
    }
    auto variable = [&](int index) {
      MPSHADE_ASSERT(index >= 0 && index < program.texture_variable_count, "use of an unallocated texture variable");
      return s.variable(index);
    };

    // Pre-pass: nearest depth of this object, and its visible pixels marked in the coverage bit.
    if (!same_object_as_before) {
      glStencilMask(coverage_stencil_bit);
      glClear(GL_STENCIL_BUFFER_BIT);
      pass::PassState prepass;
      prepass.mask = {false, false, false, false};
      prepass.depth = {true, pass::Comparison::less, true};
      prepass.stencil = {true,
                         pass::Comparison::always,
                         coverage_stencil_bit,
                         0xff,
                         coverage_stencil_bit,
                         pass::StencilOperation::keep,
                         pass::StencilOperation::keep,
                         pass::StencilOperation::replace};
      s.applied_state.reset();  // the clear above set the stencil write mask behind apply()'s back
      s.apply(prepass);
      s.use_mesh_program(*s.constant);
      mesh.draw();
    }

    // The framebuffer's bounding box into the copy scratch (unit 0): a pass that reads FB reads this copy, since a
    // framebuffer cannot be sampled while it is drawn into.
    auto copy_framebuffer_to_scratch = [&] {
      if (box.width() <= 0) return;
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, scratch);
      glCopyTexSubImage2D(GL_TEXTURE_2D, 0, box.x0, box.y0, box.x0, box.y0, box.width(), box.height());
    };

    int iterations_left = 0;
    int loop_start = -1;
    for (int index = 0; index < static_cast<int>(program.passes.size()); ++index) {
      const pass::Pass& current = program.passes[static_cast<size_t>(index)];
      const bool is_query = std::holds_alternative<pass::QueryPass>(current);
      auto pass_start = std::chrono::steady_clock::now();
      const GLuint count_query = count_fragments || is_query ? s.count_queries.next() : 0;
      const GLuint timer = time_each_pass ? s.timer_queries.next() : 0;
      if (count_query != 0) glBeginQuery(GL_SAMPLES_PASSED, count_query);
      if (timer != 0) glBeginQuery(GL_TIME_ELAPSED, timer);
      int next = index + 1;
      pass::SourceOrigin origin;

      if (const auto* geom = std::get_if<pass::GeomPass>(&current)) {
        origin = geom->origin;
        s.apply(geom->state);
        bool rectangle = geom->coverage == pass::Coverage::bounding_box_under_stencil;
        if (const auto* constant = std::get_if<pass::ConstantColour>(&geom->source)) {
          const InternalProgram& p = rectangle ? *s.constant_rectangle : *s.constant;
          rectangle ? s.use(p) : s.use_mesh_program(p);
          upload_colour(p, "value", s.constant_value(*constant, object.hidden_parameters));
          rectangle ? s.draw_rectangle(p, box) : mesh.draw();
        } else if (const auto* restore = std::get_if<pass::RestoreVariable>(&geom->source)) {
          const InternalProgram& p = rectangle ? *s.restore_rectangle : *s.restore;
          rectangle ? s.use(p) : s.use_mesh_program(p);
          glActiveTexture(GL_TEXTURE0);
          glBindTexture(GL_TEXTURE_2D, variable(restore->texture_variable));
          p.set_int("variable", 0);
          rectangle ? s.draw_rectangle(p, box) : mesh.draw();
        } else {
          MPSHADE_ASSERT(!rectangle, "a bounding-box pass needs a source without geometric attributes");
          if (const auto* lookup = std::get_if<pass::TextureLookup>(&geom->source)) {
            s.use_mesh_program(*s.texture);
            s.texture_named(lookup->texture, index).bind(0);
            s.texture->set_int("image", 0);
            upload_matrix(*s.texture, "coordinate_matrix", lookup->coordinate_matrix);
            upload_colour(*s.texture, "modulate", lookup->modulate);
            mesh.draw();
          } else if (const auto* projective = std::get_if<pass::ProjectiveLookup>(&geom->source)) {
            s.use_mesh_program(*s.project);
            s.texture_named(projective->texture, index).bind(0);
            s.project->set_int("image", 0);
            upload_matrix(*s.project, "projection_matrix", projective->projection_matrix);
            mesh.draw();
          } else if (const auto* environment = std::get_if<pass::EnvironmentLookup>(&geom->source)) {
            s.use_mesh_program(*s.environment);
            s.texture_named(environment->texture, index).bind(0);
            s.environment->set_int("image", 0);
            upload_matrix(*s.environment, "world_to_view", s.world_to_view);
            s.environment->set_int("orthographic", s.scene.camera.projection == scene::Projection::orthographic);
            mesh.draw();
          } else if (const auto* lighting = std::get_if<pass::Lighting>(&geom->source)) {
            if (lighting->term == pass::LightingTerm::ambient) {
              // Ambient light does not vary over the surface: its sum is a constant colour.
              s.use_mesh_program(*s.constant);
              upload_colour(*s.constant, "value", s.ambient_sum(*lighting));
            } else {
              s.use_lighting(*lighting);
            }
            mesh.draw();
          }
        }
      } else if (const auto* copy = std::get_if<pass::CopyPass>(&current)) {
        origin = copy->origin;
        copy_framebuffer_to_scratch();
        s.apply(copy->state);
        const InternalProgram* p = nullptr;
        if (const auto* m = std::get_if<pass::ColourMatrix>(&copy->operation)) {
          p = &*s.colour_matrix;
          s.use(*p);
          upload_matrix(*p, "matrix", m->matrix);
          if (m->bias_parameter_slot >= 0) {
            MPSHADE_ASSERT(static_cast<size_t>(m->bias_parameter_slot) < object.hidden_parameters.size(),
                           "hidden parameter slot without a value");
            const pass::Colour& parameter = object.hidden_parameters[static_cast<size_t>(m->bias_parameter_slot)];
            upload_colour(*p, "bias",
                          {m->bias[0] - parameter[0], m->bias[1] - parameter[1], m->bias[2] - parameter[2],
                           m->bias[3] - parameter[3]});
          } else {
            upload_colour(*p, "bias", m->bias);
          }
        } else if (const auto* l = std::get_if<pass::ChannelLookup>(&copy->operation)) {
          MPSHADE_ASSERT(l->table >= 0 && static_cast<size_t>(l->table) < tables.size(), "lookup of an unknown table");
          p = &*s.lookup;
          s.use(*p);
          glActiveTexture(GL_TEXTURE1);
          glBindTexture(GL_TEXTURE_2D, tables[static_cast<size_t>(l->table)]);
          p->set_int("table", 1);
          p->set_float("table_size", static_cast<float>(program.lookup_tables[static_cast<size_t>(l->table)].size));
        } else if (const auto* d = std::get_if<pass::DependentRead>(&copy->operation)) {
          p = &*s.dependent_read;
          s.use(*p);
          s.texture_named(d->texture, index).bind(1);
          p->set_int("image", 1);
        } else if (const auto* sb = std::get_if<pass::ScaleBias>(&copy->operation)) {
          p = &*s.scale_bias;
          s.use(*p);
          upload_colour(*p, "scale", sb->scale);
          upload_colour(*p, "bias", sb->bias);
        }
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, scratch);
        p->set_int("framebuffer_copy", 0);
        s.draw_rectangle(*p, box);
      } else if (const auto* save = std::get_if<pass::CopyTexturePass>(&current)) {
        origin = save->origin;
        const GLuint into = variable(save->texture_variable);
        if (box.width() > 0) {
          glBindTexture(GL_TEXTURE_2D, into);
          glCopyTexSubImage2D(GL_TEXTURE_2D, 0, box.x0, box.y0, box.x0, box.y0, box.width(), box.height());
        }
      } else if (const auto* query = std::get_if<pass::QueryPass>(&current)) {
        origin = query->origin;
        // Only the stencil decides what a query counts: no colour is written, no alpha test applies.
        pass::PassState counting = query->state;
        counting.mask = {false, false, false, false};
        counting.blend.enabled = false;
        counting.alpha_test.enabled = false;
        counting.depth.enabled = false;
        s.apply(counting);
        s.use(*s.constant_rectangle);
        s.draw_rectangle(*s.constant_rectangle, box);
      } else if (const auto* clear = std::get_if<pass::ClearPass>(&current)) {
        origin = clear->origin;
        glEnable(GL_SCISSOR_TEST);
        glScissor(box.x0, box.y0, box.width(), box.height());
        glStencilMask(clear->stencil_bits);
        glClearStencil(0);
        glClear(GL_STENCIL_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
        s.applied_state.reset();  // the stencil write mask changed behind apply()'s back
      } else if (const auto* combiner = std::get_if<pass::CombinerPass>(&current)) {
        origin = combiner->origin;
        s.apply(combiner->state);
        const bool rectangle = combiner->coverage == pass::Coverage::bounding_box_under_stencil;
        const InternalProgram& p = rectangle ? *s.combiner_rectangle : *s.combiner;
        rectangle ? s.use(p) : s.use_mesh_program(p);
        upload_colour(p, "primary", s.constant_value(combiner->primary_colour, object.hidden_parameters));
        MPSHADE_ASSERT(combiner->stages.size() <= 8, "more than 8 texture-environment stages reached the executor");
        for (std::size_t unit = 0; unit < combiner->stages.size(); ++unit) {
          const pass::CombinerStage& stage = combiner->stages[unit];
          const std::string kind = "unit_kind[" + std::to_string(unit) + "]";
          const std::string matrix = "unit_matrix[" + std::to_string(unit) + "]";
          int coordinates = no_coordinates;
          if (const auto* lookup = std::get_if<pass::TextureLookup>(&stage.texture)) {
            MPSHADE_ASSERT(!rectangle && lookup->modulate == pass::Colour({1, 1, 1, 1}),
                           "a stage's texture lookup with a GL_MODULATE colour or without geometry");
            s.texture_named(lookup->texture, index).bind(static_cast<int>(unit));
            upload_matrix(p, matrix.c_str(), lookup->coordinate_matrix);
            coordinates = lookup_coordinates;
          } else if (const auto* projective = std::get_if<pass::ProjectiveLookup>(&stage.texture)) {
            MPSHADE_ASSERT(!rectangle, "a bounding-box stage with a projective lookup");
            s.texture_named(projective->texture, index).bind(static_cast<int>(unit));
            upload_matrix(p, matrix.c_str(), projective->projection_matrix);
            coordinates = projective_coordinates;
          } else {
            glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
            const auto* restore = std::get_if<pass::RestoreVariable>(&stage.texture);
            glBindTexture(GL_TEXTURE_2D, restore ? variable(restore->texture_variable) : s.white_texel);
            if (restore) coordinates = window_coordinates;
          }
          p.set_int(kind.c_str(), coordinates);
          set_texture_environment(stage, s.constant_value(stage.constant, object.hidden_parameters));
        }
        rectangle ? s.draw_rectangle(p, box) : mesh.draw();
        for (std::size_t unit = 0; unit < combiner->stages.size(); ++unit) {
          glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
          glDisable(GL_TEXTURE_2D);
        }
        glActiveTexture(GL_TEXTURE0);
      } else if (const auto* shader = std::get_if<pass::ShaderPass>(&current)) {
        origin = shader->origin;
        copy_framebuffer_to_scratch();
        s.apply(shader->state);
        const State::Generated& generated = s.generated_for(*shader, program.lookup_tables);
        // Every texture is made before any is bound: making one binds it (and then 0) on the active unit.
        for (const std::string& name : generated.text.textures) s.texture_named(name, index);
        const InternalProgram& p = *generated.program;
        p.use();
        s.current_program = nullptr;  // the generated program may be released before the next pass asks
        upload_matrix(p, "world_to_clip", s.world_to_clip);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, scratch);
        p.set_int("framebuffer_copy", 0);
        int unit = 1;
        for (std::size_t k = 0; k < generated.text.textures.size(); ++k) {
          s.texture_named(generated.text.textures[k], index).bind(unit);
          p.set_int(("image_" + std::to_string(k)).c_str(), unit++);
        }
        for (std::size_t k = 0; k < generated.text.tables.size(); ++k) {
          const int table = generated.text.tables[k];
          MPSHADE_ASSERT(table >= 0 && static_cast<size_t>(table) < tables.size(), "lookup of an unknown table");
          glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
          glBindTexture(GL_TEXTURE_2D, tables[static_cast<size_t>(table)]);
          p.set_int(("table_" + std::to_string(k)).c_str(), unit++);
        }
        for (std::size_t k = 0; k < generated.text.variables.size(); ++k) {
          glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
          glBindTexture(GL_TEXTURE_2D, variable(generated.text.variables[k]));
          p.set_int(("variable_" + std::to_string(k)).c_str(), unit++);
        }
        if (generated.text.hidden_parameters > 0) {
          std::vector<float> values;
          for (int slot = 0; slot < generated.text.hidden_parameters; ++slot) {
            MPSHADE_ASSERT(static_cast<size_t>(slot) < object.hidden_parameters.size(),
                           "hidden parameter slot without a value");
            for (double c : object.hidden_parameters[static_cast<size_t>(slot)])
              values.push_back(static_cast<float>(c));
          }
          p.set_vectors("hidden", 4, generated.text.hidden_parameters, values.data());
        }
        for (std::size_t k = 0; k < generated.text.lighting.size(); ++k) {
          const pass::Lighting& term = generated.text.lighting[k];
          s.upload_lights(p, term, pass::selected_lights(term.term, term.selection, s.scene.lights),
                          "lighting_" + std::to_string(k) + "_");
        }
        mesh.draw();
        glActiveTexture(GL_TEXTURE0);
      }

      if (timer != 0) glEndQuery(GL_TIME_ELAPSED);
      if (count_query != 0) glEndQuery(GL_SAMPLES_PASSED);
      PassStatistics statistics{index, pass_kind(current), origin, 0, 0, 0};
      // A query pass needs its count now (it decides the next pass); other counts wait for the frame's end.
      std::uint64_t samples = 0;
      if (is_query) {
        samples = query_result(count_query);
        statistics.pixels_touched = static_cast<long long>(samples);
      } else if (count_query != 0) {
        pending_counts.emplace_back(result.statistics.passes.size(), count_query);
      }
      if (timer != 0) {
        statistics.gpu_milliseconds = static_cast<double>(query_result(timer)) * 1e-6;
        statistics.wall_milliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pass_start).count();
        result.statistics.gpu_milliseconds += statistics.gpu_milliseconds;
      }
      result.statistics.passes.push_back(statistics);

      if (const auto* query = std::get_if<pass::QueryPass>(&current)) {
        if (loop_start != query->jump_to) {
          loop_start = query->jump_to;
          iterations_left = query->max_iterations;
        }
        if (samples > 0) {
          if (--iterations_left < 0)
            throw UserError("pass " + std::to_string(index) + " (" + pass::format_pass(current) +
                            "): varying loop still running after " + std::to_string(query->max_iterations) +
                            " iterations");
          MPSHADE_ASSERT(query->jump_to >= 0 && query->jump_to <= index, "query jumps forward");
          next = query->jump_to;
        } else {
          loop_start = -1;
        }
      }
      if (options.check_gl_after_every_pass)
        check_gl_errors("pass " + std::to_string(index) + " (" + pass::format_pass(current) + ")");
      if (options.after_pass) options.after_pass(index, origin, target);
      index = next - 1;
    }
  }

  if (options.statistics == StatisticsLevel::frame) glEndQuery(GL_TIME_ELAPSED);
  glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
  apply_state({});
  glUseProgram(0);
  s.applied_state.reset();
  s.current_program = nullptr;
  result.pixels = target.read_pixels();
  for (const auto& [pass_index, query] : pending_counts) {
    const auto samples = static_cast<long long>(query_result(query));
    result.statistics.passes[pass_index].pixels_touched = samples;
  }
  for (const PassStatistics& p : result.statistics.passes) result.statistics.pixels_touched += p.pixels_touched;
  if (options.statistics == StatisticsLevel::frame)
    result.statistics.gpu_milliseconds = static_cast<double>(query_result(s.frame_timer)) * 1e-6;
  result.statistics.wall_milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
  check_gl_errors("PassExecutor::run");
  return result;
}

}  // namespace mpshade::gl
