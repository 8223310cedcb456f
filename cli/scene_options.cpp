// Declares and validates the shared scene options (see scene_options.h).
#include "cli/scene_options.h"

#include <filesystem>

#include "core/scene/scene_settings.h"
#include "core/testfile/test_file.h"

namespace mpshade::cli {

void add_scene_options(CLI::App& command, SceneOptions& options) {
  command.add_option("TESTFILE", options.test_file, "A shader test file (*.shader_test) giving shaders and scene")
      ->type_name("TESTFILE");
  command.add_option("--shader", options.shader_paths, "Surface shader FILE (repeatable: applied in turn)");
  command.add_option("--light", options.light_specs,
                     "Light (repeatable): ambient[:R,G,B], distant:X,Y,Z[:R,G,B] (toward the light), "
                     "point:X,Y,Z[:R,G,B], or an ISL light shader FILE[@X,Y,Z]");
  command.add_option("--geometry", options.geometry, "quad, plane, sphere, torus, cube or cylinder")
      ->capture_default_str();
  command.add_option("--size", options.size, "Image size WIDTHxHEIGHT")->capture_default_str();
  command.add_option("--param", options.parameters, "Shader parameter NAME=VALUE (repeatable)");
  command.add_option("--frame", options.frame, "Frame number (time = frame / 24)")->capture_default_str();
  command.add_option("--texture-dir", options.texture_directory,
                     "Folder searched for NAME.png, NAME.exr, NAME.tif after the built-in textures");
  command.add_option("--dialect", options.dialect, "isl or isl+ (default: isl+ for .islp files, else isl)")
      ->check(CLI::IsMember({"isl", "isl+"}));
}

namespace {
template <typename T>
const std::string* error_of(const scene::Parsed<T>& parsed) {
  return std::get_if<std::string>(&parsed);
}
}  // namespace

std::vector<std::filesystem::path> scene_input_files(const SceneOptions& options) {
  std::vector<std::filesystem::path> files;
  if (!options.test_file.empty()) files.emplace_back(options.test_file);
  for (const std::string& path : options.shader_paths) files.emplace_back(path);
  for (const std::string& text : options.light_specs) files.emplace_back(text.substr(0, text.rfind('@')));
  return files;
}

bool scene_flags_given(const CLI::App& command) {
  for (const char* flag : {"--shader", "--light", "--geometry", "--size", "--param", "--frame"})
    if (command.count(flag) > 0) return true;
  return false;
}

namespace {

// --dialect overrides the dialect of every shader of the request: each object's surface shaders and every
// light shader (a test file's [light-shader] sections and --light FILE alike).
void override_dialect(scene::SceneRequest& request, const std::string& dialect) {
  if (dialect.empty()) return;
  for (scene::SceneObject& object : request.scene.objects)
    for (scene::ShaderSource& source : object.surface_shaders) source.dialect = dialect;
  for (scene::LightShaderSpec& light : request.light_shaders) light.source.dialect = dialect;
  for (scene::Light& light : request.scene.lights)
    if (light.shader) light.shader->dialect = dialect;
}

std::variant<scene::SceneRequest, std::string> build_scene_request(const SceneOptions& options) {
  if (!options.test_file.empty()) {
    auto read = testfile::read_test_file(options.test_file);
    if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
      std::string text = failure->render();
      if (!text.empty() && text.back() == '\n') text.pop_back();
      return text;
    }
    scene::SceneRequest request = testfile::scene_request(std::get<testfile::TestFile>(read));
    if (!options.texture_directory.empty()) {
      std::error_code error;
      if (!std::filesystem::is_directory(options.texture_directory, error))
        return "--texture-dir '" + options.texture_directory + "': not a folder";
      request.scene.texture_directory = options.texture_directory;
    }
    return request;
  }
  scene::SceneRequest request;
  scene::Scene& scene = request.scene;

  auto size = scene::parse_image_size(options.size);
  if (const std::string* error = error_of(size)) return "--size '" + options.size + "': " + *error;
  scene.width = std::get<scene::ImageSize>(size).width;
  scene.height = std::get<scene::ImageSize>(size).height;

  auto geometry = scene::parse_geometry_setting(options.geometry);
  if (const std::string* error = error_of(geometry)) return "--geometry: " + *error;
  scene::GeometryKind kind = std::get<scene::GeometryKind>(geometry);
  scene.camera = scene::default_camera_for(kind);
  scene::SceneObject object;
  object.geometry = kind;
  for (const std::string& path : options.shader_paths)
    object.surface_shaders.push_back(scene::ShaderSource{path, std::nullopt, ""});
  scene.objects.push_back(object);

  for (const std::string& text : options.parameters) {
    auto parameter = scene::parse_parameter_setting(text);
    if (const std::string* error = error_of(parameter)) return "--param '" + text + "': " + *error;
    scene.parameters.push_back(std::get<scene::ParameterSetting>(parameter));
  }

  if (options.frame < 0) return "--frame " + std::to_string(options.frame) + ": frames count from 0";
  scene.frame = options.frame;

  if (!options.texture_directory.empty()) {
    std::error_code error;
    if (!std::filesystem::is_directory(options.texture_directory, error))
      return "--texture-dir '" + options.texture_directory + "': not a folder";
    scene.texture_directory = options.texture_directory;
  }

  for (const std::string& text : options.light_specs) {
    bool looks_like_setting =
        text.rfind("ambient", 0) == 0 || text.rfind("distant:", 0) == 0 || text.rfind("point:", 0) == 0;
    if (looks_like_setting) {
      auto light = scene::parse_light_setting(text);
      if (const std::string* error = error_of(light)) return "--light '" + text + "': " + *error;
      scene.lights.push_back(std::get<scene::Light>(light));
      continue;
    }
    scene::LightShaderSpec shader;
    size_t at = text.rfind('@');
    shader.source = scene::ShaderSource{text.substr(0, at), std::nullopt, ""};
    if (at != std::string::npos) {
      auto numbers = scene::parse_numbers(std::string_view(text).substr(at + 1), 3);
      if (const std::string* error = error_of(numbers)) return "--light '" + text + "': placement after '@': " + *error;
      const auto& v = std::get<std::vector<double>>(numbers);
      shader.placement = scene::Vec3{v[0], v[1], v[2]};
    }
    std::error_code error;
    if (!std::filesystem::is_regular_file(shader.source.name, error))
      return "--light '" + text + "': no light shader file '" + shader.source.name +
             "' (and not ambient[:R,G,B], distant:X,Y,Z[:R,G,B] or point:X,Y,Z[:R,G,B])";
    request.light_shaders.push_back(shader);
  }
  return request;
}

}  // namespace

std::variant<scene::SceneRequest, std::string> build_scene(const SceneOptions& options) {
  std::variant<scene::SceneRequest, std::string> built = build_scene_request(options);
  if (auto* request = std::get_if<scene::SceneRequest>(&built)) override_dialect(*request, options.dialect);
  return built;
}

}  // namespace mpshade::cli
