// The scene options every rendering subcommand shares (ref, render, and later sweep): a test file
// (TESTFILE, *.shader_test, read by core/testfile) or --shader, --light, --geometry, --size, --param,
// --frame, --texture-dir, --dialect. One declaration, one validation, so `mpshade ref` and
// `mpshade render` always build the same scene from the same flags or the same test file.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/scene/scene.h"

namespace mpshade::cli {

struct SceneOptions {
  std::string test_file;                  // a *.shader_test file instead of the scene flags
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

// Validates the options and builds the scene, or returns an error message naming the option
// ("--size '64': expected WIDTHxHEIGHT such as 64x64, got '64'") or, for a test file, the reader's
// file:line:col errors. A light given as a file is an ISL light shader placed by an optional "@X,Y,Z".
std::variant<scene::SceneRequest, std::string> build_scene(const SceneOptions& options);

// The files the options name as inputs (the test file, every --shader, every light-shader --light), which no
// output may overwrite (core/support/output_file.h check_outputs).
std::vector<std::filesystem::path> scene_input_files(const SceneOptions& options);

// Whether any scene flag besides --texture-dir and --dialect was given (they conflict with a test file).
bool scene_flags_given(const CLI::App& command);

}  // namespace mpshade::cli
