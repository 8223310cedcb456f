// The bare-OpenGL reference frames (see bare_gl.h).
#include "perf/bare_gl.h"

#include <string>
#include <vector>

#include "core/gl/gl_api.h"
#include "core/gl/gl_entry_points.h"
#include "core/gl/internal_program.h"
#include "core/gl/mesh_buffer.h"
#include "core/gl/pass_executor.h"
#include "core/gl/render_target.h"
#include "core/gl/texture_object.h"
#include "core/scene/screen_bounds.h"
#include "core/scene/texture.h"

namespace mpshade::perf {

namespace {

const char* header =
    "#version 450 compatibility\nin vec3 v_position;\nin vec3 v_normal;\nin vec2 v_texcoord;\nout vec4 colour;\n";

// Minimal fragment shaders, each doing the kind's arithmetic and no more.
std::string fragment_for(PassKind kind, BareConstant constant = BareConstant::literal) {
  std::string h = header;
  if (constant == BareConstant::uniform && draws_constant_colour(kind))
    return h + "uniform vec4 value;\nvoid main() { colour = value; }\n";
  if (constant == BareConstant::uniform && kind == PassKind::scale_bias)
    return h +
           "uniform sampler2D image;\nuniform vec4 scale;\nuniform vec4 bias;\n"
           "void main() { colour = texelFetch(image, ivec2(gl_FragCoord.xy), 0) * scale + bias; }\n";
  switch (kind) {
    case PassKind::constant:
    case PassKind::constant_blended:
    case PassKind::constant_bounding_box:
    case PassKind::query: return h + "void main() { colour = vec4(0.5, 0.5, 0.5, 1.0); }\n";
    case PassKind::texture:
      return h + "uniform sampler2D image;\nvoid main() { colour = texture(image, v_texcoord); }\n";
    case PassKind::project:
      return h + "uniform sampler2D image;\nvoid main() { colour = texture(image, v_position.xy); }\n";
    case PassKind::environment:
      return h + R"(uniform sampler2D image;
void main() {
  vec3 n = normalize(v_normal);
  vec3 r = reflect(vec3(0.0, 0.0, -1.0), n);
  float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
  colour = texture(image, r.xy / m + 0.5);
}
)";
    case PassKind::diffuse:
    case PassKind::specular:
      // Bare Blinn-Phong: diffuse plus specular of one distant light, fixed in the shader.
      return h + R"(uniform vec3 eye;
const vec3 light = vec3(0.40824829, 0.40824829, 0.81649658);
void main() {
  vec3 n = normalize(v_normal);
  vec3 h = normalize(light + normalize(eye - v_position));
  float d = max(dot(n, light), 0.0);
  colour = vec4(vec3(d + (d > 0.0 ? pow(max(dot(n, h), 0.0), 30.0) : 0.0)), 1.0);
}
)";
    case PassKind::restore:
    case PassKind::restore_bounding_box:
    case PassKind::save:
    case PassKind::clear:
      return h + "uniform sampler2D image;\nvoid main() { colour = texelFetch(image, ivec2(gl_FragCoord.xy), 0); }\n";
    case PassKind::colour_matrix:
      return h +
             "uniform sampler2D image;\nuniform mat4 matrix;\n"
             "void main() { colour = matrix * texelFetch(image, ivec2(gl_FragCoord.xy), 0); }\n";
    case PassKind::lookup:
      return h + R"(uniform sampler2D image;
uniform sampler2D table;
void main() {
  vec4 c = clamp(texelFetch(image, ivec2(gl_FragCoord.xy), 0), 0.0, 1.0) * (255.0 / 256.0) + 0.5 / 256.0;
  colour = vec4(texture(table, vec2(c.r, 0.5)).r, texture(table, vec2(c.g, 0.5)).g, texture(table, vec2(c.b, 0.5)).b, texture(table, vec2(c.a, 0.5)).a);
}
)";
    case PassKind::scale_bias:
      return h +
             "uniform sampler2D image;\n"
             "void main() { colour = texelFetch(image, ivec2(gl_FragCoord.xy), 0) * vec4(0.5, 0.5, 0.5, 1.0) + "
             "vec4(0.25, 0.25, 0.25, 0.0); }\n";
    case PassKind::dependent_read:
      return h +
             "uniform sampler2D image;\nuniform sampler2D lookup_image;\n"
             "void main() { colour = texture(lookup_image, texelFetch(image, ivec2(gl_FragCoord.xy), 0).rg); }\n";
  }
  return h + "void main() { colour = vec4(0.0); }\n";
}

bool draws_mesh(PassKind kind) {
  switch (kind) {
    case PassKind::constant:
    case PassKind::constant_blended:
    case PassKind::texture:
    case PassKind::project:
    case PassKind::environment:
    case PassKind::diffuse:
    case PassKind::specular:
    case PassKind::restore: return true;
    default: return false;
  }
}

bool copies_framebuffer(PassKind kind) {
  return kind == PassKind::colour_matrix || kind == PassKind::lookup || kind == PassKind::scale_bias ||
         kind == PassKind::dependent_read;
}

GLuint texture_at(Precision precision, int width, int height, GLint filter) {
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

}  // namespace

struct BareFrame::State {
  PassKind kind;
  scene::Matrix4 world_to_clip;
  scene::ScreenRectangle box;
  int width, height;
  float eye[3];
  gl::RenderTarget target;
  gl::MeshBuffer mesh;
  gl::InternalProgram prepass{"bare pre-pass", gl::mesh_pass_vertex_source(), fragment_for(PassKind::constant)};
  gl::InternalProgram program;
  gl::TextureObject noise{*scene::builtin_texture("noise")};
  gl::TextureObject sky{*scene::builtin_texture("sky")};
  GLuint scratch = 0, table = 0, query = 0, empty_vertex_array = 0;

  State(const scene::Scene& scene, PassKind kind_in, Precision precision, const scene::Mesh& world_mesh,
        BareConstant constant)
      : kind(kind_in),
        world_to_clip(scene::view_matrix(scene.camera) *
                      scene::projection_matrix(scene.camera, static_cast<double>(scene.width) / scene.height)),
        box(scene::screen_bounds(world_mesh, world_to_clip, scene.width, scene.height)),
        width(scene.width),
        height(scene.height),
        eye{static_cast<float>(scene.camera.eye.x), static_cast<float>(scene.camera.eye.y),
            static_cast<float>(scene.camera.eye.z)},
        target(precision, scene.width, scene.height),
        mesh(world_mesh),
        program("bare " + std::string(kind_name(kind_in)),
                draws_mesh(kind_in) ? gl::mesh_pass_vertex_source() : gl::rectangle_pass_vertex_source(),
                fragment_for(kind_in, constant)) {
    scratch = texture_at(precision, width, height, GL_NEAREST);
    table = texture_at(precision, 256, 1, GL_LINEAR);
    std::vector<float> identity(256 * 4);
    for (int i = 0; i < 256 * 4; ++i) identity[static_cast<size_t>(i)] = static_cast<float>(i / 4) / 255.0f;
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 256, 1, GL_RGBA, GL_FLOAT, identity.data());
    glGenQueries(1, &query);
    glGenVertexArrays(1, &empty_vertex_array);
  }
  ~State() {
    glDeleteTextures(1, &scratch);
    glDeleteTextures(1, &table);
    glDeleteQueries(1, &query);
    glDeleteVertexArrays(1, &empty_vertex_array);
  }

  void upload_world_to_clip(const gl::InternalProgram& p) const {
    float values[16];
    for (int i = 0; i < 16; ++i) values[i] = static_cast<float>(world_to_clip[i / 4][i % 4]);
    glUniformMatrix4fv(p.uniform("world_to_clip"), 1, GL_FALSE, values);
  }

  void draw_box() const {
    glBindVertexArray(empty_vertex_array);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
  }

  void copy_box(GLuint into) const {
    glBindTexture(GL_TEXTURE_2D, into);
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, box.x0, box.y0, box.x0, box.y0, box.width(), box.height());
  }
};

bool draws_constant_colour(PassKind kind) {
  return kind == PassKind::constant || kind == PassKind::constant_blended || kind == PassKind::constant_bounding_box;
}

bool has_uniform_reference(PassKind kind) { return draws_constant_colour(kind) || kind == PassKind::scale_bias; }

BareFrame::BareFrame(const scene::Scene& scene, PassKind kind, Precision precision, BareConstant constant) {
  const scene::SceneObject& object = scene.objects.front();
  scene::Mesh mesh =
      scene::transform_mesh(scene::tessellate(object.geometry, object.tessellation), object.object_to_world);
  state_ = std::make_unique<State>(scene, kind, precision, mesh, constant);
}

BareFrame::~BareFrame() = default;

long long BareFrame::box_pixels() const { return static_cast<long long>(state_->box.width()) * state_->box.height(); }

long long BareFrame::run(int passes) {
  State& s = *state_;
  s.target.bind();
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glClearColor(0, 0, 0, 0);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  // Pre-pass: depth LESS with writes, colour off, coverage bit set where the object is visible.
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, static_cast<GLint>(gl::coverage_stencil_bit), 0xff);
  glStencilMask(gl::coverage_stencil_bit);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  s.prepass.use();
  s.upload_world_to_clip(s.prepass);
  s.mesh.draw();

  // The kind's state, once.
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glStencilMask(0);
  glDepthMask(GL_FALSE);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_DEPTH_TEST);
  if (draws_mesh(s.kind)) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_EQUAL);
  }
  if (s.kind == PassKind::constant_blended) {
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_DST_COLOR, GL_ZERO);
  }
  if (s.kind == PassKind::constant_bounding_box || s.kind == PassKind::restore_bounding_box) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, static_cast<GLint>(gl::coverage_stencil_bit), gl::coverage_stencil_bit);
  }
  if (s.kind == PassKind::query) {
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0x01, 0x01);
  }
  s.program.use();
  if (draws_mesh(s.kind)) {
    s.upload_world_to_clip(s.program);
  } else {
    const double w = s.width, h = s.height;
    glUniform4f(s.program.uniform("rectangle"), static_cast<float>(2 * s.box.x0 / w - 1),
                static_cast<float>(2 * s.box.y0 / h - 1), static_cast<float>(2 * s.box.x1 / w - 1),
                static_cast<float>(2 * s.box.y1 / h - 1));
  }
  glUniform3f(s.program.uniform("eye"), s.eye[0], s.eye[1], s.eye[2]);
  // The uniform references' values: the literals of the other reference.
  glUniform4f(s.program.uniform("value"), 0.5f, 0.5f, 0.5f, 1.0f);
  glUniform4f(s.program.uniform("scale"), 0.5f, 0.5f, 0.5f, 1.0f);
  glUniform4f(s.program.uniform("bias"), 0.25f, 0.25f, 0.25f, 0.0f);
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  glUniformMatrix4fv(s.program.uniform("matrix"), 1, GL_FALSE, identity);
  glActiveTexture(GL_TEXTURE1);
  if (s.kind == PassKind::lookup) glBindTexture(GL_TEXTURE_2D, s.table);
  if (s.kind == PassKind::dependent_read || s.kind == PassKind::texture || s.kind == PassKind::project) s.noise.bind(1);
  if (s.kind == PassKind::environment) s.sky.bind(1);
  glUniform1i(s.program.uniform("table"), 1);
  glUniform1i(s.program.uniform("lookup_image"), 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, s.scratch);
  glUniform1i(s.program.uniform("image"),
              s.kind == PassKind::texture || s.kind == PassKind::project || s.kind == PassKind::environment ? 1 : 0);
  s.copy_box(s.scratch);  // what restores read

  // The last pass is counted by an occlusion query (a query pass counts itself, and counts nothing here).
  long long last_pass_pixels = 0;
  for (int pass = 0; pass < passes; ++pass) {
    const bool last = pass + 1 == passes && s.kind != PassKind::query;
    if (last) glBeginQuery(GL_SAMPLES_PASSED, s.query);
    switch (s.kind) {
      case PassKind::save: s.copy_box(s.scratch); break;
      case PassKind::clear:
        glEnable(GL_SCISSOR_TEST);
        glScissor(s.box.x0, s.box.y0, s.box.width(), s.box.height());
        glStencilMask(0x01);
        glClear(GL_STENCIL_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
        break;
      case PassKind::query: {
        glBeginQuery(GL_SAMPLES_PASSED, s.query);
        s.draw_box();
        glEndQuery(GL_SAMPLES_PASSED);
        static_cast<void>(gl::query_result(s.query));  // a query pass waits for its count: it decides the next pass
        break;
      }
      default:
        if (copies_framebuffer(s.kind)) s.copy_box(s.scratch);
        draws_mesh(s.kind) ? s.mesh.draw() : s.draw_box();
    }
    if (last) {
      glEndQuery(GL_SAMPLES_PASSED);
      last_pass_pixels = static_cast<long long>(gl::query_result(s.query));
    }
  }
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_DEPTH_TEST);
  std::vector<gl::Rgba> pixels = s.target.read_pixels();  // the executor's frame ends with a read-back too
  return last_pass_pixels;
}

}  // namespace mpshade::perf
