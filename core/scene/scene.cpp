// Constructors for light placements expressed as ISL shadermatrices.
#include "core/scene/scene.h"

#include "core/support/internal_error.h"

namespace mpshade::scene {

Light distant_light_toward(Vec3 toward_light, Vec3 colour) {
  Vec3 z = normalize(toward_light);
  MPSHADE_ASSERT(length(z) > 0, "distant light with a zero direction");
  // Complete z to a right-handed orthonormal frame (x, y, z) so shadermatrix is a pure rotation.
  Vec3 helper = std::abs(z.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  Vec3 x = normalize(cross(helper, z));
  Vec3 y = cross(z, x);
  Light light;
  light.kind = LightKind::distant;
  light.colour = colour;
  light.shadermatrix[0] = {x.x, x.y, x.z, 0};
  light.shadermatrix[1] = {y.x, y.y, y.z, 0};
  light.shadermatrix[2] = {z.x, z.y, z.z, 0};
  return light;
}

Light point_light_at(Vec3 position, Vec3 colour) {
  Light light;
  light.kind = LightKind::point;
  light.colour = colour;
  light.shadermatrix = Matrix4::translate(position.x, position.y, position.z);
  return light;
}

std::array<double, 4> light_vector_of(const Light& light) {
  if (light.kind == LightKind::ambient) return {0, 0, 0, 0};
  const auto& row = light.shadermatrix[light.kind == LightKind::point ? 3 : 2];
  return {row[0], row[1], row[2], row[3]};
}

Light place_light_shader(const LightShaderSpec& spec, LightKind kind) {
  Light light;
  if (spec.placement && kind == LightKind::point) light = point_light_at(*spec.placement);
  if (spec.placement && kind == LightKind::distant) light = distant_light_toward(*spec.placement);
  light.kind = kind;
  light.shader = spec.source;
  return light;
}

}  // namespace mpshade::scene
