// The scene options every rendering subcommand shares (ref, render, and later sweep): --shader,
// --light, --geometry, --size, --param, --frame, --texture-dir, --dialect. One declaration, one
// validation, so `mpshade ref` and `mpshade render` always build the same scene from the same flags.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/scene/scene.h"

namespace mpshade::cli {

struct SceneOptions {
  std::vector<std::string> shader_paths;  // surface shaders, applied in turn
  std::vector<std::string> light_specs;   // as written: ambient…, distant:…, point:…, or a light-shader FILE
  std::string geometry = "quad";
  std::string size = "64x64";
  std::vector<std::string> parameters;  // NAME=VALUE
  int frame = 0;
  std::string texture_directory;
  std::string dialect;  // "", "isl" or "isl+" ("": from the file name, as mpshade check)
};

// Declares the options on `command`, storing into `options`.
void add_scene_options(CLI::App& command, SceneOptions& options);

// A light given as a file: an ISL light shader, placed by an optional "@X,Y,Z" (a point light's
// position or a distant light's direction toward the light).
struct LightShaderSpec {
  std::string path;
  std::optional<scene::Vec3> placement;
};

struct SceneRequest {
  scene::Scene scene;
  std::vector<LightShaderSpec> light_shaders;  // to be bound once their kind is known (front end)
};

// Validates the options and builds the scene, or returns an error message naming the option
// ("--size '64': expected WIDTHxHEIGHT such as 64x64, got '64'").
std::variant<SceneRequest, std::string> build_scene(const SceneOptions& options);

}  // namespace mpshade::cli
