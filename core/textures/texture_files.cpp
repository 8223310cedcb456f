// Built-in textures first, then image files in the texture folder.
#include "core/textures/texture_files.h"

#include <filesystem>

#include "core/image/image_io.h"

namespace mpshade::textures {

scene::TextureImage load_texture_file(const std::string& path, const std::string& name) {
  image::ImageFile file = image::read_image(path);
  const image::Image& picture = file.image;
  scene::TextureImage texture{
      name, picture.width(), picture.height(), {}, scene::TextureWrap::repeat, scene::TextureFilter::linear};
  texture.texels.reserve(picture.pixel_count());
  // Image files list the top row first; textures start at t = 0, the bottom.
  for (int row = 0; row < picture.height(); ++row) {
    int y = picture.height() - 1 - row;
    for (int x = 0; x < picture.width(); ++x) {
      const image::Rgba& p = picture.at(x, y);
      texture.texels.push_back({p.r, p.g, p.b, p.a});
    }
  }
  return texture;
}

scene::TextureResolver texture_resolver(const std::string& texture_directory) {
  return [texture_directory](const std::string& name) -> std::optional<scene::TextureImage> {
    if (std::optional<scene::TextureImage> builtin = scene::builtin_texture(name)) return builtin;
    if (texture_directory.empty() || name.empty() || name.find('/') != std::string::npos) return std::nullopt;
    for (const char* extension : {".png", ".exr", ".tif"}) {
      std::filesystem::path path = std::filesystem::path(texture_directory) / (name + extension);
      std::error_code error;
      if (std::filesystem::is_regular_file(path, error)) return load_texture_file(path.string(), name);
    }
    return std::nullopt;
  };
}

}  // namespace mpshade::textures
