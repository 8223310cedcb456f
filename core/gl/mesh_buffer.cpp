// Uploads scene meshes as interleaved binary32 vertex buffers.
#include "core/gl/mesh_buffer.h"

#include <vector>

#include "core/gl/gl_api.h"
#include "core/gl/gl_error.h"

namespace mpshade::gl {

namespace {
struct PackedVertex {
  float position[3];
  float normal[3];
  float tangent[3];
  float texcoord[2];
};

PackedVertex pack(const scene::Vertex& v) {
  auto f = [](double value) { return static_cast<float>(value); };
  return {{f(v.position.x), f(v.position.y), f(v.position.z)},
          {f(v.normal.x), f(v.normal.y), f(v.normal.z)},
          {f(v.tangent.x), f(v.tangent.y), f(v.tangent.z)},
          {f(v.s), f(v.t)}};
}

void attribute(MeshAttribute location, int components, size_t offset) {
  glEnableVertexAttribArray(location);
  // OpenGL takes a buffer offset in the pointer argument: the integer-to-pointer cast is its API.
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, sizeof(PackedVertex),
                        reinterpret_cast<const void*>(offset));  // NOLINT(performance-no-int-to-ptr)
}
}  // namespace

MeshBuffer::MeshBuffer(const scene::Mesh& mesh) : index_count_(static_cast<int>(mesh.indices.size())) {
  std::vector<PackedVertex> packed;
  packed.reserve(mesh.vertices.size());
  for (const scene::Vertex& vertex : mesh.vertices) packed.push_back(pack(vertex));

  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(packed.size() * sizeof(PackedVertex)), packed.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &index_buffer_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(unsigned)),
               mesh.indices.data(), GL_STATIC_DRAW);
  attribute(attribute_position, 3, offsetof(PackedVertex, position));
  attribute(attribute_normal, 3, offsetof(PackedVertex, normal));
  attribute(attribute_tangent, 3, offsetof(PackedVertex, tangent));
  attribute(attribute_texcoord, 2, offsetof(PackedVertex, texcoord));
  glBindVertexArray(0);
  check_gl_errors("MeshBuffer: uploading a mesh");
}

MeshBuffer::~MeshBuffer() {
  glDeleteBuffers(1, &index_buffer_);
  glDeleteBuffers(1, &vertex_buffer_);
  glDeleteVertexArrays(1, &vertex_array_);
}

void MeshBuffer::draw() const {
  glBindVertexArray(vertex_array_);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace mpshade::gl
