// A scene mesh uploaded to OpenGL: one vertex array with position, normal, tangent and s/t attributes.
//
// Attribute locations are fixed (see MeshAttribute) so every internal program and every geometry pass
// can draw any mesh without looking locations up.
#pragma once

#include "core/scene/geometry.h"

namespace mpshade::gl {

enum MeshAttribute : unsigned {
  attribute_position = 0,
  attribute_normal = 1,
  attribute_tangent = 2,
  attribute_texcoord = 3,
};

class MeshBuffer {
 public:
  // Requires a current context. Vertex data are converted to binary32, as OpenGL draws them.
  explicit MeshBuffer(const scene::Mesh& mesh);
  ~MeshBuffer();
  MeshBuffer(const MeshBuffer&) = delete;
  MeshBuffer& operator=(const MeshBuffer&) = delete;

  // Draws every triangle with whatever program and state are current.
  void draw() const;
  int triangle_count() const { return index_count_ / 3; }

 private:
  unsigned vertex_array_ = 0;
  unsigned vertex_buffer_ = 0;
  unsigned index_buffer_ = 0;
  int index_count_ = 0;
};

}  // namespace mpshade::gl
