// Scene model → POV-Ray 3.7 scene description (pov_export.h; the mapping is in refrender/POVRAY.md).
#include "refrender/povray/pov_export.h"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace mpshade::reference::povray {

namespace {

using scene::Matrix4;
using scene::Vec3;

// 17 significant digits: every double is written exactly, so both renderers see the same numbers.
std::string number(double value) {
  if (value == 0) value = 0;  // −0 (from negating a zero) reads as 0 in the scene file
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string vector_text(Vec3 v) { return "<" + number(v.x) + ", " + number(v.y) + ", " + number(v.z) + ">"; }

// POV-Ray's `matrix` keyword takes the same row-vector affine matrix as the scene model (p' = p · M, the
// translation in the last row), as its first three columns; the fourth must be (0, 0, 0, 1).
std::string matrix_text(const Matrix4& m, const std::string& what) {
  if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
    throw PovExportError(what +
                         " is not affine (its last column is not 0, 0, 0, 1): POV-Ray has no projective "
                         "transforms; use translate, rotate and scale only");
  std::string text = "matrix <";
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 3; ++column) text += number(m[row][column]) + (row == 3 && column == 2 ? ">" : ", ");
  return text;
}

// The camera axes in world space, read from the scene model's own view matrix (its upper 3×3 has them
// as columns), so the exporter cannot disagree with the ray caster about them.
struct CameraAxes {
  Vec3 side, up, forward;
};
CameraAxes camera_axes(const scene::Camera& camera) {
  Matrix4 view = scene::view_matrix(camera);
  return {{view[0][0], view[1][0], view[2][0]},
          {view[0][1], view[1][1], view[2][1]},
          {-view[0][2], -view[1][2], -view[2][2]}};
}

// POV-Ray's camera given by explicit vectors (no look_at, which would recompute them with POV-Ray's
// left-handed rule): the ray through the image point (u, v) ∈ [-½, ½]² is direction + u·right + v·up
// (perspective, from location) or starts at location + u·right + v·up along direction (orthographic).
// Our right-handed world is kept as is: `right` points to the image's right in world space.
std::string camera_text(const scene::Scene& scene) {
  const scene::Camera& camera = scene.camera;
  CameraAxes axes = camera_axes(camera);
  double aspect = static_cast<double>(scene.width) / scene.height;
  std::ostringstream out;
  if (camera.projection == scene::Projection::perspective) {
    // The vertical field of view spans 2·tan(fov/2) at unit distance; horizontally that times the aspect.
    double height = 2 * std::tan(camera.field_of_view_degrees * std::numbers::pi / 360.0);
    out << "camera {\n  perspective\n  location " << vector_text(camera.eye) << "\n  direction "
        << vector_text(axes.forward) << "\n  right " << vector_text(axes.side * (height * aspect)) << "\n  up "
        << vector_text(axes.up * height) << "\n}\n";
  } else {
    // The box [left, right] × [bottom, top] is not widened by the aspect (core/scene/camera.h).
    Vec3 centre =
        camera.eye + axes.side * (0.5 * (camera.left + camera.right)) + axes.up * (0.5 * (camera.bottom + camera.top));
    out << "camera {\n  orthographic\n  location " << vector_text(centre) << "\n  direction "
        << vector_text(axes.forward) << "\n  right " << vector_text(axes.side * (camera.right - camera.left))
        << "\n  up " << vector_text(axes.up * (camera.top - camera.bottom)) << "\n}\n";
  }
  return out.str();
}

// Lights are ordinary (shadow-casting) light sources and every object is `no_shadow`: the reference has no
// shadows, and POV-Ray's `shadowless` lights would also drop the specular and phong highlights (measured:
// POV-Ray 3.7.0.10 renders no highlight at all from a shadowless light).
std::string light_text(const scene::Light& light, size_t index) {
  if (light.shader)
    throw PovExportError("light " + std::to_string(index) + " has a light shader (" + light.shader->name +
                         "): POV-Ray lights have a constant colour; give the light a colour and intensity instead");
  std::string colour = "color rgb " + vector_text(light.colour * light.intensity);
  if (light.kind == scene::LightKind::point) {
    const auto& at = light.shadermatrix[3];
    return "light_source { " + vector_text({at[0], at[1], at[2]}) + " " + colour + " }\n";
  }
  // A parallel light shines along location → point_at at every point, wherever the location is (measured:
  // a quad behind the location is lit the same); 1000 units out keeps it outside every shape all the same.
  const auto& toward = light.shadermatrix[2];
  Vec3 direction = scene::normalize({toward[0], toward[1], toward[2]});
  return "light_source { " + vector_text(direction * 1000.0) + " " + colour + " parallel point_at <0, 0, 0> }\n";
}

// Texture space (s, t, w) → object space for the shapes whose (s, t) are an affine function of the
// position (core/scene/README.md); w runs along the normal. POV-Ray's patterns (image_map on the x-y unit
// square, checker on unit cells) are placed with this matrix so they land where our texture coordinates do.
Matrix4 texture_space_to_object(scene::GeometryKind geometry, size_t object_index) {
  Matrix4 m = Matrix4::identity();
  switch (geometry) {
    case scene::GeometryKind::quad:  // s = (x + 1)/2, t = (y + 1)/2
      m[0] = {2, 0, 0, 0};
      m[1] = {0, 2, 0, 0};
      m[2] = {0, 0, 1, 0};
      m[3] = {-1, -1, 0, 1};
      return m;
    case scene::GeometryKind::plane:  // s = (x + 4)/8, t = (4 − z)/8, normal +y
      m[0] = {8, 0, 0, 0};
      m[1] = {0, 0, -8, 0};
      m[2] = {0, 1, 0, 0};
      m[3] = {-4, 0, 4, 1};
      return m;
    default:
      throw PovExportError("object " + std::to_string(object_index) + " (" +
                           std::string(scene::geometry_name(geometry)) +
                           ") has a checker or image-map pigment, which the exporter places only on quad and plane: "
                           "POV-Ray's uv_mapping of the other shapes is not our s, t parameterisation");
  }
}

std::string image_file_type(const std::string& file) {
  auto ends_with = [&](const std::string& suffix) {
    return file.size() >= suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".exr")) return "exr";
  if (ends_with(".png")) return "png";
  throw PovExportError("image map '" + file + "' is neither .exr nor .png; write the texture as OpenEXR");
}

std::string pigment_text(const PovPigment& pigment, scene::GeometryKind geometry, size_t object_index) {
  switch (pigment.kind) {
    case PovPigment::Kind::constant: return "pigment { color rgb " + vector_text(pigment.colour) + " }";
    case PovPigment::Kind::checker: {
      if (pigment.cells_per_unit <= 0)
        throw PovExportError("object " + std::to_string(object_index) + ": checker cells_per_unit must be positive");
      // POV-Ray's checker alternates on ⌊x⌋ + ⌊y⌋ + ⌊z⌋; the pattern's z is put at ½ on the surface (w = 0)
      // so that ⌊z⌋ = 0 there, never a rounding of ±0.
      double cell = 1.0 / pigment.cells_per_unit;
      Matrix4 placement = Matrix4::translate(0, 0, -0.5) * Matrix4::scale(cell, cell, 1) *
                          texture_space_to_object(geometry, object_index);
      return "pigment { checker color rgb " + vector_text(pigment.even_colour) + ", color rgb " +
             vector_text(pigment.odd_colour) + " " + matrix_text(placement, "the checker placement") + " }";
    }
    case PovPigment::Kind::image_map: {
      if (pigment.image_file.empty() || pigment.image_file.find_first_of("\"\\/") != std::string::npos)
        throw PovExportError("object " + std::to_string(object_index) + ": image map file '" + pigment.image_file +
                             "' must be a bare file name (no folder, quote or backslash): the runner copies it "
                             "next to the scene");
      return "pigment { image_map { " + image_file_type(pigment.image_file) + " \"" + pigment.image_file + "\"" +
             (pigment.bilinear ? " interpolate 2" : "") + " } " +
             matrix_text(texture_space_to_object(geometry, object_index), "the image-map placement") + " }";
    }
  }
  return {};
}

std::string finish_text(const PovFinish& finish) {
  // brilliance 1 makes diffuse exactly max(0, N·L); POV-Ray's `diffuse` has no backside term by default.
  std::string text =
      "finish { ambient " + number(finish.ambient) + " diffuse " + number(finish.diffuse) + " brilliance 1 emission 0";
  if (finish.specular != 0) {
    if (!(finish.roughness > 0)) throw PovExportError("finish roughness must be positive when specular is used");
    text += " specular " + number(finish.specular) + " roughness " + number(finish.roughness);
  }
  if (finish.phong != 0) text += " phong " + number(finish.phong) + " phong_size " + number(finish.phong_size);
  return text + " }";
}

std::string shape_text(scene::GeometryKind geometry) {
  switch (geometry) {
    case scene::GeometryKind::quad: return "polygon { 4, <-1, -1, 0>, <1, -1, 0>, <1, 1, 0>, <-1, 1, 0>";
    case scene::GeometryKind::plane: return "polygon { 4, <-4, 0, -4>, <4, 0, -4>, <4, 0, 4>, <-4, 0, 4>";
    case scene::GeometryKind::sphere: return "sphere { <0, 0, 0>, 1";
    case scene::GeometryKind::torus: return "torus { 0.7, 0.3";  // around y, as ours
    case scene::GeometryKind::cube: return "box { <-1, -1, -1>, <1, 1, 1>";
    case scene::GeometryKind::cylinder: return "cylinder { <0, -1, 0>, <0, 1, 0>, 1";  // capped, as ours
  }
  return {};
}

}  // namespace

std::string export_pov_scene(const scene::Scene& scene, const std::vector<PovMaterial>& materials) {
  if (materials.size() != scene.objects.size())
    throw PovExportError("the scene has " + std::to_string(scene.objects.size()) + " objects but " +
                         std::to_string(materials.size()) + " materials were given; give one material per object");
  Vec3 ambient;
  std::string lights;
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const scene::Light& light = scene.lights[i];
    if (light.kind == scene::LightKind::ambient) {
      if (light.shader)
        throw PovExportError("ambient light " + std::to_string(i) + " has a light shader (" + light.shader->name +
                             "); give it a colour and intensity instead");
      ambient = ambient + light.colour * light.intensity;
    } else {
      lights += light_text(light, i);
    }
  }
  std::ostringstream out;
  out << "// Written by mpshade's POV-Ray exporter (refrender/povray/pov_export.cpp).\n#version 3.7;\n"
      << "global_settings { assumed_gamma 1.0 ambient_light color rgb " << vector_text(ambient) << " }\n"
      << "background { color rgbt <0, 0, 0, 1> }\n"
      << camera_text(scene) << lights;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const scene::SceneObject& object = scene.objects[i];
    out << shape_text(object.geometry) << "\n  texture { " << pigment_text(materials[i].pigment, object.geometry, i)
        << "\n            " << finish_text(materials[i].finish) << " }\n  no_shadow\n";
    if (!(object.object_to_world == Matrix4::identity()))
      out << "  " << matrix_text(object.object_to_world, "object " + std::to_string(i) + "'s transform") << "\n";
    out << "}\n";
  }
  return out.str();
}

}  // namespace mpshade::reference::povray
