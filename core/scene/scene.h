// A scene: what one rendering of one test needs besides the shaders' source — image size, camera,
// objects with their transforms and surface shaders, lights, parameter settings, frame and time.
//
// Every rendering command (ref, render, conform) builds one of these from the same scene options or
// test file, so the reference and the executor always see the same scene.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scene/camera.h"
#include "core/scene/geometry.h"
#include "core/scene/vector_math.h"

namespace mpshade::scene {

struct SceneObject {
  GeometryKind geometry = GeometryKind::quad;
  Matrix4 object_to_world = Matrix4::identity();
  Tessellation tessellation;
  // Surface shaders applied in turn (ISL: each starts with FB holding the previous result).
  std::vector<std::string> surface_shader_paths;
};

enum class LightKind { ambient, distant, point };

struct Light {
  LightKind kind = LightKind::distant;
  // Placement, as ISL's `shadermatrix` of the light: a distant light's direction toward the light is
  // shadermatrix[2] (the transformed z axis), a point light sits at shadermatrix[3] (the transformed
  // origin). Identity: a distant light shining from +z toward the origin, a point light at the origin.
  Matrix4 shadermatrix = Matrix4::identity();
  // Colour and intensity when no light shader is given (the shader, if any, computes its own).
  Vec3 colour{1, 1, 1};
  double intensity = 1;
  std::optional<std::string> shader_path;
};

struct ParameterSetting {
  std::string name;
  std::string value;  // as written by the user; typed against the shader's declaration when bound
};

struct Scene {
  int width = 64;
  int height = 64;
  Camera camera = default_camera_for(true);
  std::vector<SceneObject> objects;
  std::vector<Light> lights;
  std::vector<ParameterSetting> parameters;
  int frame = 0;
  double frames_per_second = 24;  // time = frame / frames_per_second
  std::string texture_directory;
  std::optional<std::string> atmosphere_shader_path;

  double time() const { return frame / frames_per_second; }
};

// A distant light whose direction toward the light is `toward_light` (need not be unit length):
// its shadermatrix has that direction, normalised, as row 2.
Light distant_light_toward(Vec3 toward_light, Vec3 colour = {1, 1, 1});
// A point light at `position`: its shadermatrix is translate(position).
Light point_light_at(Vec3 position, Vec3 colour = {1, 1, 1});

}  // namespace mpshade::scene
