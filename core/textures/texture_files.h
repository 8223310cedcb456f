// Resolves a shader's texture names: a built-in texture first (core/scene/texture.h), then NAME.png,
// NAME.exr, NAME.tif (in that order) in the scene's texture folder, read through OpenImageIO.
//
// Files are linear unless stored as integers without a linear tag, which are sRGB-decoded (core/image).
// A file that exists but cannot be read is an error naming the file, not "unknown texture".
#pragma once

#include <string>

#include "core/scene/texture.h"

namespace mpshade::textures {

// A resolver for `texture_directory` ("" = built-ins only). The returned function throws
// image::ImageFileError for unreadable files and returns nullopt for names nothing provides.
scene::TextureResolver texture_resolver(const std::string& texture_directory);

// The texels of an image file, bottom row first (OpenGL order), named `name`, bilinear and repeating.
scene::TextureImage load_texture_file(const std::string& path, const std::string& name);

}  // namespace mpshade::textures
