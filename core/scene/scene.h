// A scene: what one rendering of one test needs besides the shaders' source — image size, camera,
// objects with their transforms and surface shaders, lights, parameter settings, frame and time.
//
// Every rendering command (ref, render, conform) builds one of these from the same scene options or
// test file, so the reference and the executor always see the same scene.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/camera.h"
#include "core/scene/geometry.h"
#include "core/scene/vector_math.h"

namespace mpshade::scene {

// An ISL source: a file (`text` unset: `name` is its path) or text in memory named `name` (a test file's
// sections, the corpus generator). Line numbers in diagnostics are the text's own.
struct ShaderSource {
  std::string name;
  std::optional<std::string> text;
  std::string dialect;  // "isl", "isl+", or "" for the name's (isl+ for *.islp, else isl)
};

struct SceneObject {
  GeometryKind geometry = GeometryKind::quad;
  Matrix4 object_to_world = Matrix4::identity();
  Tessellation tessellation;
  // Surface shaders applied in turn (ISL: each starts with FB holding the previous result).
  std::vector<ShaderSource> surface_shaders;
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
  std::optional<ShaderSource> shader;
};

struct ParameterSetting {
  std::string name;
  std::string value;  // as written by the user; typed against the shader's declaration when bound
};

struct Scene {
  int width = 64;
  int height = 64;
  Camera camera = default_camera_for(GeometryKind::quad);
  std::vector<SceneObject> objects;
  std::vector<Light> lights;
  std::vector<ParameterSetting> parameters;
  int frame = 0;
  double frames_per_second = 24;  // time = frame / frames_per_second
  std::string texture_directory;

  double time() const { return frame / frames_per_second; }
};

// A light given as an ISL light shader, placed by an optional point: a point light's position or a
// distant light's direction toward the light. Its kind is the shader's (ambientlight, distantlight,
// pointlight), known once the front end has read it; `place_light_shader` then makes it a Light.
struct LightShaderSpec {
  ShaderSource source;
  std::optional<Vec3> placement;
};

// A scene as a command line or a test file describes it: the scene and the light shaders still to be
// placed (each becomes a light after the scene's own lights, in order).
struct SceneRequest {
  Scene scene;
  std::vector<LightShaderSpec> light_shaders;
};

// The light a light shader of `kind` placed by `spec` becomes (its shader set to spec.source).
Light place_light_shader(const LightShaderSpec& spec, LightKind kind);

// A distant light whose direction toward the light is `toward_light` (need not be unit length):
// its shadermatrix has that direction, normalised, as row 2.
Light distant_light_toward(Vec3 toward_light, Vec3 colour = {1, 1, 1});
// A point light at `position`: its shadermatrix is translate(position).
Light point_light_at(Vec3 position, Vec3 colour = {1, 1, 1});

// ISL's lightVector of a light (spec XI): shadermatrix[2] for a distant light, shadermatrix[3] for a point
// light, (0, 0, 0, 0) for an ambient light.
std::array<double, 4> light_vector_of(const Light& light);

}  // namespace mpshade::scene
