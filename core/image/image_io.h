// Reading and writing image files.
//
// Reading: PNG (libpng), OpenEXR (the OpenEXR library), and TIFF, JPEG, HDR and anything else OpenImageIO
// reads (through a module loaded on first use; image_decoding.h says why). The file's first bytes decide. Files stored
// as integers (8- or 16-bit) are sRGB-encoded unless they say they are linear (a PNG gAMA of 1.0; OpenImageIO's
// "oiio:ColorSpace" = "Linear"), and are decoded to linear; files stored as floats (half or float EXR, float TIFF) are
// scene-linear already. One channel is grey (copied to R, G, B), two are grey + alpha (other pairs are refused), three
// are RGB (alpha 1), four RGBA; any other count is refused.
//
// Writing is atomic: the file is written under a temporary name in the destination folder and renamed
// over the destination only when complete, so a reader never sees a half-written image.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/image/exr_file.h"
#include "core/image/image.h"
#include "core/image/image_decoding.h"
#include "core/support/user_error.h"

namespace mpshade::image {

// A problem with an image file the user gave or asked for (unreadable, unsupported, unwritable).
// The message names the file; callers report it as a user error (exit 1), never as an internal error.
class ImageFileError : public UserError {
 public:
  using UserError::UserError;
};

struct ImageFile {
  Image image;  // linear RGBA, top row first
  SampleStorage storage = SampleStorage::other;
  int channel_count = 0;      // as stored in the file (1 to 4)
  bool scene_linear = false;  // float samples: scene-linear; integer samples: display-referred (sRGB-decoded)
};

// Reads any image mpshade or OpenImageIO can decode. Throws ImageFileError naming the file on any failure.
ImageFile read_image(const std::filesystem::path& path);

// write_exr (RGBA binary32 OpenEXR) is in exr_file.h, written with the OpenEXR library itself.

// Writes an 8-bit RGBA PNG of a scene-linear image through the OpenColorIO display transform
// (display_transform.h); alpha is clamped to [0,1] and written linearly. Every PNG mpshade writes goes here.
void write_png(const Image& image, const std::filesystem::path& path);

}  // namespace mpshade::image
