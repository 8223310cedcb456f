// PNG through libpng itself (not OpenImageIO; image_decoding.h says why): decoding any PNG (palette, grey,
// 1 to 16 bits, transparency chunks) to float samples, and encoding 8-bit RGBA. Both work in memory; the
// bytes come from and go to the checked, bounded file functions of core/support.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/image/image.h"
#include "core/image/image_decoding.h"

namespace mpshade::image {

// True when `bytes` start with the PNG signature.
bool is_png(std::string_view bytes);

// Decodes a whole PNG file's bytes. Palette images become RGB, transparency chunks an alpha channel, grey
// below 8 bits 8-bit grey; 16-bit samples are divided by 65535 and 8-bit ones by 255, as stored (no gamma
// applied). A gAMA chunk of exactly 1.0 without an sRGB or iCCP chunk is the declaration of linear values.
// Throws ImageFileError naming `path` when the bytes are not a readable PNG.
DecodedSamples decode_png(std::string_view bytes, const std::filesystem::path& path,
                          const DecodedSizeCheck& check_size);

// Encodes RGBA samples in [0,1] (values already display-encoded and quantised to k/255 by the caller) as an
// 8-bit RGBA PNG that declares sRGB. Throws ImageFileError naming `path` (used only in messages).
std::string encode_png_rgba8(const Image& display_values, const std::filesystem::path& path);

}  // namespace mpshade::image
