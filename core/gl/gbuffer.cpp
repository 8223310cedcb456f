// Rasterises the G-buffer with a generated internal program that writes only the requested attributes.
#include "core/gl/gbuffer.h"

#include <memory>
#include <string>

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"
#include "core/gl/internal_program.h"
#include "core/gl/mesh_buffer.h"

namespace mpshade::gl {

namespace {

struct AttachmentPlan {
  const char* name;  // GLSL output and varying name
  bool wanted;
  int components;
};

std::string vertex_source() {
  return R"(#version 450 compatibility
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_tangent;
layout(location = 3) in vec2 in_texcoord;
uniform mat4 world_to_clip;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_tangent;
out vec2 v_texcoord;
void main() {
  v_position = in_position;
  v_normal = in_normal;
  v_tangent = in_tangent;
  v_texcoord = in_texcoord;
  gl_Position = world_to_clip * vec4(in_position, 1.0);
}
)";
}

std::string fragment_source(const std::vector<AttachmentPlan>& plan) {
  std::string source =
      "#version 450 compatibility\nin vec3 v_position;\nin vec3 v_normal;\nin vec3 v_tangent;\n"
      "in vec2 v_texcoord;\nuniform float object_code;\n";
  std::string body;
  int location = 0;
  for (const AttachmentPlan& attachment : plan) {
    if (!attachment.wanted) continue;
    std::string type = attachment.components == 1 ? "float" : "vec" + std::to_string(attachment.components);
    source += "layout(location = " + std::to_string(location++) + ") out " + type + " out_" + attachment.name + ";\n";
    std::string name = attachment.name;
    if (name == "object") body += "  out_object = object_code;\n";
    if (name == "position") body += "  out_position = v_position;\n";
    if (name == "normal") body += "  out_normal = normalize(v_normal);\n";
    if (name == "tangent") body += "  out_tangent = normalize(v_tangent);\n";
    if (name == "texcoord") body += "  out_texcoord = v_texcoord;\n";
  }
  return source + "void main() {\n" + body + "}\n";
}

GLenum float_format(int components) {
  switch (components) {
    case 1: return GL_R32F;
    case 2: return GL_RG32F;
    default: return GL_RGBA32F;
  }
}

}  // namespace

GBuffer rasterize_gbuffer(const scene::Scene& scene, const AttributeSet& wanted, int only_object) {
  GBuffer result;
  result.width = scene.width;
  result.height = scene.height;
  result.attributes = wanted;
  const std::vector<AttachmentPlan> plan = {{"object", true, 1},
                                            {"position", wanted.position, 3},
                                            {"normal", wanted.normal, 3},
                                            {"tangent", wanted.tangent, 3},
                                            {"texcoord", wanted.texcoord, 2}};

  GLuint framebuffer = 0, depth_stencil = 0;
  std::vector<GLuint> textures;
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  std::vector<GLenum> draw_buffers;
  for (const AttachmentPlan& attachment : plan) {
    if (!attachment.wanted) continue;
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    // Three-component attachments use RGBA32F: RGB32F is not colour-renderable everywhere.
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(float_format(attachment.components)), scene.width, scene.height,
                 0, GL_RGBA, GL_FLOAT, nullptr);
    GLenum slot = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(textures.size());
    glFramebufferTexture2D(GL_FRAMEBUFFER, slot, GL_TEXTURE_2D, texture, 0);
    draw_buffers.push_back(slot);
    textures.push_back(texture);
  }
  glGenRenderbuffers(1, &depth_stencil);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_stencil);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, scene.width, scene.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_stencil);
  glDrawBuffers(static_cast<GLsizei>(draw_buffers.size()), draw_buffers.data());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlError("rasterize_gbuffer: G-buffer framebuffer is incomplete");

  glViewport(0, 0, scene.width, scene.height);
  // Set every piece of state the clears and draws depend on: whoever drew before may have left masks
  // off (a depth mask of false would silently keep the depth buffer from being cleared).
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_ALPHA_TEST);
  // Object code 0 means "no surface"; objects are 1-based in the target and 0-based in the result.
  float zero[4] = {0, 0, 0, 0};
  for (size_t index = 0; index < textures.size(); ++index) glClearBufferfv(GL_COLOR, static_cast<GLint>(index), zero);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  InternalProgram program("gbuffer", vertex_source(), fragment_source(plan));
  program.use();
  double aspect = static_cast<double>(scene.width) / scene.height;
  scene::Matrix4 world_to_clip = scene::view_matrix(scene.camera) * scene::projection_matrix(scene.camera, aspect);
  float matrix[16];
  for (int i = 0; i < 16; ++i) matrix[i] = static_cast<float>(world_to_clip[i / 4][i % 4]);
  glUniformMatrix4fv(program.uniform("world_to_clip"), 1, GL_FALSE, matrix);
  for (size_t index = 0; index < scene.objects.size(); ++index) {
    if (only_object >= 0 && static_cast<size_t>(only_object) != index) continue;
    const scene::SceneObject& object = scene.objects[index];
    MeshBuffer mesh(
        scene::transform_mesh(scene::tessellate(object.geometry, object.tessellation), object.object_to_world));
    glUniform1f(program.uniform("object_code"), static_cast<float>(index + 1));
    mesh.draw();
  }
  glUseProgram(0);
  check_gl_errors("rasterize_gbuffer: drawing");

  size_t pixels = static_cast<size_t>(scene.width) * static_cast<size_t>(scene.height);
  std::vector<float> rgba(pixels * 4);
  int attachment_index = 0;
  for (const AttachmentPlan& attachment : plan) {
    if (!attachment.wanted) continue;
    glReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(attachment_index++));
    glReadPixels(0, 0, scene.width, scene.height, GL_RGBA, GL_FLOAT, rgba.data());
    std::string name = attachment.name;
    for (size_t p = 0; p < pixels; ++p) {
      const float* v = &rgba[p * 4];
      if (name == "object") result.object_index.push_back(static_cast<int>(v[0]) - 1);
      if (name == "position") result.position.push_back({v[0], v[1], v[2]});
      if (name == "normal") result.normal.push_back({v[0], v[1], v[2]});
      if (name == "tangent") result.tangent.push_back({v[0], v[1], v[2]});
      if (name == "texcoord") result.texcoord.push_back({v[0], v[1]});
    }
  }
  if (wanted.depth) {
    result.depth.resize(pixels);
    glReadPixels(0, 0, scene.width, scene.height, GL_DEPTH_COMPONENT, GL_FLOAT, result.depth.data());
  }
  check_gl_errors("rasterize_gbuffer: reading back");

  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteRenderbuffers(1, &depth_stencil);
  glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
  glDeleteFramebuffers(1, &framebuffer);
  return result;
}

}  // namespace mpshade::gl
