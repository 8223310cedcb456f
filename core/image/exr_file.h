// OpenEXR files through the OpenEXR library itself (not OpenImageIO; image_decoding.h says why): writing RGBA
// binary32, values exactly as given, NaN and infinity included; decoding any single-part scanline or tiled file.
//
// Writing is atomic: the file is written under a temporary name in the destination folder and renamed
// over the destination only when complete, so a reader never sees a half-written image.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/image/image.h"
#include "core/image/image_decoding.h"

namespace mpshade::image {

// Writes RGBA binary32 OpenEXR (ZIP-compressed scanlines). Throws ImageFileError (image_io.h) naming the
// file when it cannot be written.
void write_exr(const Image& image, const std::filesystem::path& path);

// True when `bytes` start with OpenEXR's magic number.
bool is_exr(std::string_view bytes);

// Decodes a whole OpenEXR file's bytes: every channel of the data window as float, in the order R, G, B, other
// names, A. Throws ImageFileError naming `path` when the bytes are not a readable OpenEXR file.
DecodedSamples decode_exr(std::string_view bytes, const std::filesystem::path& path,
                          const DecodedSizeCheck& check_size);

}  // namespace mpshade::image
